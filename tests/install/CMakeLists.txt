# Installs the project into a scratch prefix, then builds a consumer against it
# twice: with find_package(furbake) and with pkg-config.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DSANITIZE=${FURBAKE_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_consumer PROPERTIES RUN_SERIAL TRUE)
furbake_test_labels(install_consumer)

# What the shared library exports: the public headers' names only (no bake__ internal).
add_test(NAME library_exports
  COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:furbake::bake>
    -DHEADERS=${PROJECT_SOURCE_DIR}/libbake/include/bake -DNM=${CMAKE_NM}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.cmake)
furbake_test_labels(library_exports)

# The layers of libbake's folders: no include with a path steps around their include directories.
add_test(NAME library_layers
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/libbake -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.cmake)
furbake_test_labels(library_layers)
