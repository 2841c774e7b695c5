# The fur UV layout is internal (libbake/src/layout/layout.h, hidden in the
# shared library): tested directly, linked from libbake's objects.
furbake_test(test_layout SOURCES test_layout.c LIBS bake_objects)
