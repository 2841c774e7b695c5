# Runtime tests: rendered on Mesa's llvmpipe through EGL's surfaceless platform (no display),
# on spheres baked by furbake. They share furview's offscreen context code.
set(furview_dir ${PROJECT_SOURCE_DIR}/tools/furview)
pkg_check_modules(EGL_T REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(STB_T REQUIRED IMPORTED_TARGET stb)
foreach(t test_render test_runtime_api test_motion test_fur_uv_render test_groom_render test_seam_render)
  furbake_test(${t} SOURCES ${t}.c ${furview_dir}/offscreen.c
               LIBS furbake::runtime furbake::formats PkgConfig::EGL_T PkgConfig::STB_T
               ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_${t})
  target_include_directories(${t} PRIVATE ${furview_dir})
endforeach()
# test_runtime_api reads back the fin records the runtime derives (furrt_internal.h).
target_include_directories(test_runtime_api PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# furview --headless end to end (PNG output, sequences, exit codes, corrupt assets).
furbake_test(test_furview SOURCES test_furview.c LIBS PkgConfig::STB_T
             ARGS $<TARGET_FILE:furview> $<TARGET_FILE:furbake>
                  ${CMAKE_CURRENT_BINARY_DIR}/work_test_furview ${FURBAKE_DATA_DIR})
# furview's up-front refusals: the motion's work, option ranges, numbers below float range.
furbake_test(test_furview_limits SOURCES test_furview_limits.c
             ARGS $<TARGET_FILE:furview> $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_test_furview_limits)

# furview's outputs: never the asset or a FIFO (exit 2), failed writes exit 3 (RLIMIT_FSIZE).
furbake_test(test_furview_outputs SOURCES test_furview_outputs.c
             ARGS $<TARGET_FILE:furview> $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_test_furview_outputs)

# GPU skinning on the shared Fox (skips without ../shared/data).
furbake_test(test_skin SOURCES test_skin.c ${furview_dir}/offscreen.c
             LIBS furbake::runtime furbake::formats PkgConfig::EGL_T PkgConfig::STB_T
             ARGS $<TARGET_FILE:furbake> ${CMAKE_CURRENT_BINARY_DIR}/work_test_skin
                  ${FURBAKE_DATA_DIR})
target_include_directories(test_skin PRIVATE ${furview_dir})
target_include_directories(test_skin SYSTEM PRIVATE ${CGLM_INCLUDE_DIRS})
