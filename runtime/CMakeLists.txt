# runtime/: the lean GL runtime (furrt_). Depends on formats, OpenGL through libepoxy and
# cglm (header-only use) — never on libbake or any C++ library.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)

file(GLOB runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(runtime STATIC ${runtime_sources})
add_library(furbake::runtime ALIAS runtime)
set_target_properties(runtime PROPERTIES OUTPUT_NAME furbake_runtime EXPORT_NAME runtime)
furbake_target(runtime)
target_include_directories(runtime
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# cglm is used through its inline headers only: no library symbol is referenced.
target_include_directories(runtime SYSTEM PRIVATE ${CGLM_INCLUDE_DIRS})
target_link_libraries(runtime PUBLIC furbake::formats PkgConfig::EPOXY PRIVATE m)
install(TARGETS runtime EXPORT furbakeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/furrt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Relocatable: the prefix is found from the .pc file's own place.
file(RELATIVE_PATH pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(furbake-runtime.pc.in ${CMAKE_CURRENT_BINARY_DIR}/furbake-runtime.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/furbake-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
