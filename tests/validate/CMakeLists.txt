# Validation: synthetic meshes with known defects, generated in code.
furbake_test(test_validate SOURCES test_validate.c meshgen.c LIBS furbake::bake)
furbake_test(test_validate_topology SOURCES test_validate_topology.c meshgen.c LIBS furbake::bake)
# The weld / edge layer is internal (libbake/src/core/topology.h, hidden in the
# shared library); the later bake stages build on it, so it is tested directly,
# linked from libbake's objects.
furbake_test(test_topology_internal SOURCES test_topology_internal.c LIBS bake_objects bake_headers_core)
furbake_test(test_validate_bounds SOURCES test_validate_bounds.c meshgen.c LIBS furbake::bake)
