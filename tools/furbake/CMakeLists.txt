file(GLOB furbake_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(furbake ${furbake_sources})
furbake_target(furbake)
target_link_libraries(furbake PRIVATE tool_common furbake::bake furbake::formats cjson m)
target_include_directories(furbake SYSTEM PRIVATE /usr/include/cjson)
# An installed furbake finds the bake library beside it, wherever the prefix is.
set_target_properties(furbake PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# Exported as furbake::furbake (furbake_add_asset() runs it); the same name in this build.
add_executable(furbake::furbake ALIAS furbake)
install(TARGETS furbake EXPORT furbakeTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
