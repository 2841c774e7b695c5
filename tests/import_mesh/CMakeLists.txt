# Importers for OBJ, PLY, OFF, STL (OpenMesh) and raw Draco .drc.
# import_mesh_files reads ../shared/data/mesh (skips without it);
# import_mesh_synthetic writes its own files and always runs.
furbake_test(import_mesh_files SOURCES test_mesh_files.c LIBS furbake::bake)
furbake_test(import_mesh_synthetic SOURCES test_mesh_synthetic.c LIBS furbake::bake)
furbake_test(import_untrusted SOURCES test_untrusted.c LIBS furbake::bake)
furbake_test(import_memory SOURCES test_import_memory.c LIBS furbake::bake)
# PNG in C against the OpenImageIO module it replaced for PNGs: the same pixels, every kind
furbake_test(import_png SOURCES test_png.c LIBS bake_objects bake_headers_core)
target_compile_definitions(import_png PRIVATE IMAGE_MODULE_PATH="$<TARGET_FILE:bake_image>")
target_link_libraries(import_png PRIVATE PkgConfig::PNG ${CMAKE_DL_LIBS})
add_dependencies(import_png bake_image)
