# Installs the project into a scratch prefix, then builds a consumer against it
# twice: with find_package(furbake) and with pkg-config, with this build's C compiler and
# sanitizers (the libraries' sanitizer runtime must be the consumer's).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCOMPILER=${CMAKE_C_COMPILER}
    "-DSANITIZE_LINK=${FURBAKE_SANITIZE_EXE_LINK_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
furbake_test_labels(install_consumer)
