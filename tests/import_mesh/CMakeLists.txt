# Importers for OBJ, PLY, OFF, STL (OpenMesh) and raw Draco .drc.
# import_mesh_files reads ../shared/data/mesh (skips without it);
# import_mesh_synthetic writes its own files and always runs.
furbake_test(import_mesh_files SOURCES test_mesh_files.c LIBS furbake::bake)
furbake_test(import_mesh_synthetic SOURCES test_mesh_synthetic.c LIBS furbake::bake)
furbake_test(import_untrusted SOURCES test_untrusted.c LIBS furbake::bake)
furbake_test(import_memory SOURCES test_import_memory.c LIBS furbake::bake)
