# The fur UV layout is internal (libbake/src/layout/layout.h, hidden in the
# shared library): tested directly, linked from libbake's objects.
furbake_test(test_layout SOURCES test_layout.c layout_check.c LIBS bake_objects bake_headers_layout)
furbake_test(test_layout_merge SOURCES test_layout_merge.c layout_check.c LIBS bake_objects bake_headers_layout)
