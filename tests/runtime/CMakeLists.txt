# Runtime tests: rendered on Mesa's llvmpipe through EGL's surfaceless platform (no display).
# They share furview's offscreen context and, until the bake runs end to end, its sphere
# generator (see harness.h).
set(furview_dir ${PROJECT_SOURCE_DIR}/tools/furview)
pkg_check_modules(EGL_T REQUIRED IMPORTED_TARGET egl)
foreach(t test_render test_runtime_api)
  furbake_test(${t} SOURCES ${t}.c ${furview_dir}/offscreen.c ${furview_dir}/synth.c
               LIBS furbake::runtime furbake::formats PkgConfig::EGL_T
               ARGS ${CMAKE_CURRENT_BINARY_DIR}/work_${t})
  target_include_directories(${t} PRIVATE ${furview_dir})
endforeach()

# furview --headless end to end (PNG output, sequences, exit codes, corrupt assets).
pkg_check_modules(STB_T REQUIRED IMPORTED_TARGET stb)
furbake_test(test_furview SOURCES test_furview.c ${furview_dir}/synth.c
             LIBS furbake::formats PkgConfig::STB_T
             ARGS $<TARGET_FILE:furview> ${CMAKE_CURRENT_BINARY_DIR}/work_test_furview)
target_include_directories(test_furview PRIVATE ${furview_dir})
