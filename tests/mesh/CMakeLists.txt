furbake_test(test_mesh SOURCES test_mesh.c LIBS bake_objects bake_headers_core)
