# libbake: the bake library (C API in include/bake/). C sources in src/, by stage:
#   src/core/      the mesh model, errors, allocation, welding and edge adjacency
#   src/io/        mesh files in (the importers' C side) and out (GLB), built-in meshes
#   src/validate/  the fur checks, the report (JSON) and its overlay picture
#   src/layout/    the fur UV layout: charts, their flattening and packing, which the bake
#                  makes when a mesh's own UVs cannot carry fur
#   src/bake/      the bake's stages (layout, normals, tangents, fins, hair, base colour)
#                  and the driver that runs them into a .fur
#   src/blocks/    the public building blocks (include/bake/blocks.h) the stages call
# and the thin C++17 bridges to tinygltf, Draco, OpenMesh and OpenImageIO in import/.
#
# Everything is compiled once into an object library (bake_objects); the shared
# library exports only what the public headers declare with BAKE_API (hidden
# visibility, and a version script for what the C++ libraries would add).
# Tests and benchmarks of internals link bake_objects.
file(GLOB bake_c_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.c)
file(GLOB bake_bridge_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp)
list(REMOVE_ITEM bake_bridge_sources ${CMAKE_CURRENT_SOURCE_DIR}/import/image_bridge.cpp)

find_package(draco REQUIRED CONFIG)
find_package(OpenMesh REQUIRED CONFIG)
find_package(cJSON REQUIRED CONFIG)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(nlohmann_json REQUIRED CONFIG)

# OpenImageIO, with the hundreds of libraries it loads (over a second and 130 MB before main
# on a 2-core VM), is a module of its own beside the library, loaded on the first image call
# (src/io/image_module.c): programs that read no image do not pay for it. It gets the
# library's error and allocation functions when it is loaded (they are hidden).
add_library(bake_image MODULE ${CMAKE_CURRENT_SOURCE_DIR}/import/image_bridge.cpp)
set_target_properties(bake_image PROPERTIES OUTPUT_NAME furbake_image
  SUFFIX ".so.${PROJECT_VERSION}" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
furbake_target(bake_image)
target_include_directories(bake_image PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              ${CMAKE_CURRENT_SOURCE_DIR}/src/core)
target_link_libraries(bake_image PRIVATE PkgConfig::OIIO)

add_library(bake_objects OBJECT ${bake_c_sources} ${bake_bridge_sources})
furbake_target(bake_objects)
set_target_properties(bake_objects PROPERTIES
  C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(bake_objects PRIVATE FURBAKE_VERSION="${PROJECT_VERSION}"
  BAKE_IMAGE_MODULE="$<TARGET_FILE_NAME:bake_image>")
add_dependencies(bake_objects bake_image)
# tinygltf's implementation (with nlohmann/json's templates) is the costliest file of every
# build, and most of that is full debug info for those templates: line tables are enough for
# a stack trace through it (about a third less compile time per build, three builds in ./dev test).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/import/gltf_bridge.cpp PROPERTIES COMPILE_OPTIONS -g1)
target_include_directories(bake_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/core>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/io>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/validate>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/bake>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/layout>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/blocks>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/import)
target_include_directories(bake_objects SYSTEM PRIVATE /usr/include/cjson)
# Debian's libdraco.so exports its own copy of tinygltf's symbols: link the
# static archive so our tinygltf (built with Draco in gltf_bridge.cpp) is the one used.
target_link_libraries(bake_objects PUBLIC
  furbake::formats draco::draco_static OpenMeshCore nlohmann_json::nlohmann_json
  xxhash cjson Threads::Threads ${CMAKE_DL_LIBS} m)

add_library(bake SHARED $<TARGET_OBJECTS:bake_objects>)
add_library(furbake::bake ALIAS bake)
set_target_properties(bake PROPERTIES OUTPUT_NAME furbake_bake
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME bake)
target_include_directories(bake
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bake PRIVATE
  furbake::formats draco::draco_static OpenMeshCore xxhash cjson Threads::Threads ${CMAKE_DL_LIBS} m)
# Only the BAKE_API functions leave the library: the version script hides what
# hidden visibility cannot reach (libstdc++ template instances, the Draco archive).
target_link_options(bake PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/libfurbake_bake.map -Wl,--exclude-libs,ALL)
set_property(TARGET bake APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libfurbake_bake.map)

install(TARGETS bake EXPORT furbakeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bake_image LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/bake DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Relocatable: the prefix is found from the .pc file's own place.
file(RELATIVE_PATH pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(furbake-bake.pc.in ${CMAKE_CURRENT_BINARY_DIR}/furbake-bake.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/furbake-bake.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
