furbake_test(test_cli SOURCES test_cli.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work)
target_include_directories(test_cli SYSTEM PRIVATE /usr/include/cjson)
