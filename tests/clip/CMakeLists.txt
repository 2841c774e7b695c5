# The clip sampler (runtime/src/clip.c): CPU only, no GL context needed.
furbake_test(test_clip SOURCES test_clip.c LIBS furbake::runtime furbake::formats ARGS ${CMAKE_CURRENT_BINARY_DIR})
