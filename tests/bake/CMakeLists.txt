pkg_check_modules(STB_B REQUIRED IMPORTED_TARGET stb)
furbake_test(test_bake SOURCES test_bake.c LIBS furbake::bake furbake::formats PkgConfig::STB_B ARGS ${CMAKE_CURRENT_BINARY_DIR}/work)
furbake_test(test_adjacency SOURCES test_adjacency.c LIBS bake_objects furbake::openmesh_baseline)
furbake_test(test_groom SOURCES test_groom.c LIBS furbake::bake furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work-groom)
