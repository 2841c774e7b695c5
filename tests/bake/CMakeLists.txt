pkg_check_modules(STB_B REQUIRED IMPORTED_TARGET stb)
furbake_test(test_bake SOURCES test_bake.c LIBS furbake::bake furbake::formats PkgConfig::STB_B ARGS ${CMAKE_CURRENT_BINARY_DIR}/work)
furbake_test(test_adjacency SOURCES test_adjacency.c LIBS furbake::bake furbake::formats)
target_include_directories(test_adjacency PRIVATE ${PROJECT_SOURCE_DIR}/libbake/src)
