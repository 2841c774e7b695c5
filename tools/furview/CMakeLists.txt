# furview: look at .fur assets in a window (GLFW) or render them headless (EGL) to PNG;
# --bench measures shells and fins. Uses only the runtime and formats (never libbake).
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(CGLM_VIEW REQUIRED IMPORTED_TARGET cglm)

add_executable(furview main.c camera.c framing.c headless.c window.c bench.c offscreen.c motion_script.c
                       player.c scene.c)
furbake_target(furview)
target_include_directories(furview SYSTEM PRIVATE ${CGLM_VIEW_INCLUDE_DIRS})
# --bench prints rows in the format of the benchmarks (tools/bench/bench_util.h, header only)
target_include_directories(furview PRIVATE ${PROJECT_SOURCE_DIR}/tools/bench)
target_link_libraries(furview PRIVATE tool_common furbake::runtime furbake::formats
                      PkgConfig::GLFW PkgConfig::EGL PkgConfig::STB m)
install(TARGETS furview RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
