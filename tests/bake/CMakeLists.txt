pkg_check_modules(STB_B REQUIRED IMPORTED_TARGET stb)
furbake_test(test_bake SOURCES test_bake.c LIBS furbake::bake furbake::formats PkgConfig::STB_B ARGS ${CMAKE_CURRENT_BINARY_DIR}/work)
furbake_test(test_adjacency SOURCES test_adjacency.c LIBS bake_objects bake_headers_bake furbake::openmesh_baseline)
furbake_test(test_groom SOURCES test_groom.c LIBS furbake::bake furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work-groom)
furbake_test(test_bake_frames SOURCES test_bake_frames.c LIBS furbake::bake furbake::formats
             ARGS ${CMAKE_CURRENT_BINARY_DIR}/work-frames)
furbake_test(test_bake_skin SOURCES test_bake_skin.c LIBS furbake::bake furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work_skin)
furbake_test(test_blocks SOURCES test_blocks.c LIBS furbake::bake)
# The groom and base colour over the cuts of a repacked layout (the shared Duck; skips without it).
furbake_test(test_seam_maps SOURCES test_seam_maps.c LIBS furbake::bake furbake::formats
             ARGS ${CMAKE_CURRENT_BINARY_DIR}/work_seam_maps)
