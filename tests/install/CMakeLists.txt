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
# the installed package: ./dev test runs it in the plain stage only (label install)
set_property(TEST install_consumer APPEND PROPERTY LABELS install)

# What the shared library exports: the public headers' names only (no bake__ internal).
add_test(NAME library_exports
  COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:furbake::bake>
    -DHEADERS=${PROJECT_SOURCE_DIR}/libbake/include/bake -DNM=${CMAKE_NM}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.cmake)
furbake_test_labels(library_exports)

# The layers of libbake's folders: no include with a path steps around their include directories,
# no folder's objects call a function defined only in a folder above it, and no two call each other.
get_property(layer_folders GLOBAL PROPERTY bake_layer_folders)
set(layer_objects "set(folders ${layer_folders})\n")
foreach(f ${layer_folders})
  get_property(below GLOBAL PROPERTY bake_layer_below_${f})
  string(APPEND layer_objects "set(below_${f} ${below})\nset(objects_${f} \"$<TARGET_OBJECTS:bake_${f}>\")\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layer_objects.cmake CONTENT "${layer_objects}")
add_test(NAME library_layers
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/libbake -DNM=${CMAKE_NM}
    -DOBJECTS=${CMAKE_CURRENT_BINARY_DIR}/layer_objects.cmake -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.cmake)
furbake_test_labels(library_layers)
