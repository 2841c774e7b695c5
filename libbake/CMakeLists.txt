# libbake: the bake library (C API). C sources in src/, thin C++17 bridges to
# tinygltf, Draco, OpenMesh and OpenImageIO in import/.
file(GLOB bake_c_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
file(GLOB bake_bridge_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/import/*.cpp)
list(REMOVE_ITEM bake_bridge_sources ${CMAKE_CURRENT_SOURCE_DIR}/import/image_bridge.cpp)

find_package(draco REQUIRED CONFIG)
find_package(OpenMesh REQUIRED CONFIG)
find_package(cJSON REQUIRED CONFIG)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(nlohmann_json REQUIRED CONFIG)

# OpenImageIO, with the hundreds of libraries it loads (over a second and 130 MB before main
# on a 2-core VM), is a module of its own beside the library, loaded on the first image call
# (src/image_module.c): programs that read no image do not pay for it.
add_library(bake_image MODULE ${CMAKE_CURRENT_SOURCE_DIR}/import/image_bridge.cpp)
set_target_properties(bake_image PROPERTIES OUTPUT_NAME furbake_image
  SUFFIX ".so.${PROJECT_VERSION}")
furbake_target(bake_image)
target_include_directories(bake_image PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# bake_error_set and bake_malloc come from libbake, already loaded when the module is.
target_link_libraries(bake_image PRIVATE PkgConfig::OIIO)

add_library(bake SHARED ${bake_c_sources} ${bake_bridge_sources})
add_library(furbake::bake ALIAS bake)
add_dependencies(bake bake_image)
target_compile_definitions(bake PRIVATE BAKE_IMAGE_MODULE="$<TARGET_FILE_NAME:bake_image>")
set_target_properties(bake PROPERTIES OUTPUT_NAME furbake_bake
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME bake)
furbake_target(bake)
target_include_directories(bake
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/import)
# Debian's libdraco.so exports its own copy of tinygltf's symbols: link the
# static archive so our tinygltf (built with Draco in gltf_bridge.cpp) is the one used.
target_link_libraries(bake PRIVATE
  furbake::formats draco::draco_static OpenMeshCore nlohmann_json::nlohmann_json xxhash
  cjson Threads::Threads ${CMAKE_DL_LIBS} m)
target_include_directories(bake SYSTEM PRIVATE /usr/include/cjson)
target_compile_definitions(bake PRIVATE FURBAKE_VERSION="${PROJECT_VERSION}")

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
