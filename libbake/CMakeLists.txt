# libbake: the bake library (C API in include/bake/). C sources in src/, by stage:
#   src/core/      the mesh model, errors, allocation, welding and edge adjacency
#   src/io/        mesh files in (the importers' C side) and out (GLB), built-in meshes
#   src/validate/  the fur checks, the report (JSON) and its overlay picture
#   src/layout/    the fur UV layout: charts, their flattening and packing, which the bake
#                  makes when a mesh's own UVs cannot carry fur
#   src/bake/      the bake's stages (layout, normals, tangents, fins, hair, base colour)
#                  and the driver that runs them into a .fur
#   src/blocks/    the public building blocks (include/bake/blocks.h) the stages call, and
#                  the algorithms behind them (hair-map drawing and mips, MikkTSpace)
# and the thin C++17 bridges to tinygltf, Draco, OpenMesh and OpenImageIO in import/.
#
# Each folder is an object library that sees its own headers and those of the folders below
# it, no others (bake_layer below): a header included the wrong way does not compile. The
# layers, bottom up:
#   core                                 (every folder builds on it)
#   import  on core                      (the C++ bridges; their headers are io's to call)
#   io      on import, core
#   validate, layout  on core
#   blocks  on validate, layout, core    (with the algorithms behind them: hair map, MikkTSpace)
#   bake    on blocks, validate, layout, core   (the stages and the driver: the top)
# The public headers (include/) are everyone's. The shared library is made of all their
# objects and exports only what the public headers declare with BAKE_API (hidden
# visibility, and a version script for what the C++ libraries would add). Tests and
# benchmarks of internals link bake_objects (every object, no internal header) and
# bake_headers_FOLDER: the headers the layer they test sees.
file(GLOB bake_bridge_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp)
list(REMOVE_ITEM bake_bridge_sources ${CMAKE_CURRENT_SOURCE_DIR}/import/image_bridge.cpp)

find_package(draco REQUIRED CONFIG)
find_package(OpenMesh REQUIRED CONFIG)
find_package(cJSON REQUIRED CONFIG)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# PNG is decoded and encoded in C (src/io/image_png.c): a PNG never loads the OpenImageIO module
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET GLOBAL libpng)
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

# bake_layer(FOLDER SOURCES... BELOW folders...): the object library bake_FOLDER, seeing
# src/FOLDER (import/ for import) and the folders BELOW; bake_headers_FOLDER gives the same
# include directories to a test of that layer.
set(bake_layer_targets)
function(bake_layer folder)
  cmake_parse_arguments(L "" "" "SOURCES;BELOW" ${ARGN})
  set(dirs)
  foreach(f ${folder} ${L_BELOW})
    if(f STREQUAL "import")
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/import)
    else()
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/src/${f})
    endif()
  endforeach()
  add_library(bake_${folder} OBJECT ${L_SOURCES})
  furbake_target(bake_${folder})
  set_target_properties(bake_${folder} PROPERTIES
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(bake_${folder} PRIVATE FURBAKE_VERSION="${PROJECT_VERSION}"
    BAKE_IMAGE_MODULE="$<TARGET_FILE_NAME:bake_image>")
  target_include_directories(bake_${folder}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${dirs})
  target_include_directories(bake_${folder} SYSTEM PRIVATE /usr/include/cjson)
  # Debian's libdraco.so exports its own copy of tinygltf's symbols: link the
  # static archive so our tinygltf (built with Draco in gltf_bridge.cpp) is the one used.
  target_link_libraries(bake_${folder} PUBLIC
    furbake::formats draco::draco_static OpenMeshCore nlohmann_json::nlohmann_json
    xxhash cjson Threads::Threads ${CMAKE_DL_LIBS} m)
  add_library(bake_headers_${folder} INTERFACE)
  target_include_directories(bake_headers_${folder} INTERFACE ${dirs})
  set(bake_layer_targets ${bake_layer_targets} bake_${folder} PARENT_SCOPE)
  # for the library_layers test (tests/install): which folders each may call into
  set_property(GLOBAL APPEND PROPERTY bake_layer_folders ${folder})
  set_property(GLOBAL PROPERTY bake_layer_below_${folder} ${L_BELOW})
endfunction()

file(GLOB bake_core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.c)
file(GLOB bake_io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.c)
file(GLOB bake_validate_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/validate/*.c)
file(GLOB bake_layout_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/layout/*.c)
file(GLOB bake_blocks_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/blocks/*.c)
file(GLOB bake_bake_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/bake/*.c)
bake_layer(core SOURCES ${bake_core_sources})
bake_layer(import SOURCES ${bake_bridge_sources} BELOW core)
bake_layer(io SOURCES ${bake_io_sources} BELOW import core)
# what the import fuzzers reach (tests/fuzz), instrumented for coverage in a libFuzzer build
foreach(folder core import io)
  target_compile_options(bake_${folder} PRIVATE ${FURBAKE_COVERAGE_FLAGS})
endforeach()
target_compile_options(bake_image PRIVATE ${FURBAKE_COVERAGE_FLAGS}) # images inside a glTF
bake_layer(validate SOURCES ${bake_validate_sources} BELOW core)
bake_layer(layout SOURCES ${bake_layout_sources} BELOW core)
bake_layer(blocks SOURCES ${bake_blocks_sources} BELOW validate layout core)
bake_layer(bake SOURCES ${bake_bake_sources} BELOW blocks validate layout core)
add_dependencies(bake_io bake_image)
target_link_libraries(bake_io PUBLIC PkgConfig::PNG)
# tinygltf's implementation (with nlohmann/json's templates) is the costliest file of every
# build, and most of that is full debug info for those templates: line tables are enough for
# a stack trace through it (about a third less compile time per build, three builds in ./dev test).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/import/gltf_bridge.cpp PROPERTIES COMPILE_OPTIONS -g1)

# Every object of the library, for tests and benchmarks of internals (with the public
# headers and what the objects link; the internal headers come from bake_headers_FOLDER).
set(bake_all_objects)
foreach(t ${bake_layer_targets})
  list(APPEND bake_all_objects $<TARGET_OBJECTS:${t}>)
endforeach()
add_library(bake_objects INTERFACE)
target_sources(bake_objects INTERFACE ${bake_all_objects})
target_link_libraries(bake_objects INTERFACE ${bake_layer_targets})

add_library(bake SHARED ${bake_all_objects})
add_library(furbake::bake ALIAS bake)
set_target_properties(bake PROPERTIES OUTPUT_NAME furbake_bake
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME bake)
target_include_directories(bake
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bake PRIVATE
  furbake::formats draco::draco_static OpenMeshCore xxhash cjson Threads::Threads ${CMAKE_DL_LIBS} m
  PkgConfig::PNG)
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
