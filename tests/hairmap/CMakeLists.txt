furbake_test(test_hairmap SOURCES test_hairmap.c LIBS furbake::bake)
