furbake_test(test_formats SOURCES test_formats.c LIBS furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR}/work)
