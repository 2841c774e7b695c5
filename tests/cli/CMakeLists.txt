furbake_test(test_cli SOURCES test_cli.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work)
target_include_directories(test_cli SYSTEM PRIVATE /usr/include/cjson)
# The fur UV layout the bake makes (--fur-uv): bakes, validates and measures real meshes.
furbake_test(test_fur_uv SOURCES test_fur_uv.c LIBS furbake::bake furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_fur_uv)
target_include_directories(test_fur_uv SYSTEM PRIVATE /usr/include/cjson)
# The groom and strand-shape options of furbake bake.
furbake_test(test_cli_groom SOURCES test_cli_groom.c LIBS furbake::formats cjson
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_groom)
target_include_directories(test_cli_groom SYSTEM PRIVATE /usr/include/cjson)
