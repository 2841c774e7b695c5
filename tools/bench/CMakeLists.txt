# Benchmarks: programs that print figures as rows of one table (bench_util.h;
# ./dev bench collects them); never run as tests.

# The baselines the figures are measured against, kept out of libbake: OpenMesh's
# half-edge build (also tests/bake/test_adjacency's reference for our counts) and
# meshoptimizer's adjacency index buffer.
find_package(OpenMesh REQUIRED CONFIG)
find_package(meshoptimizer REQUIRED CONFIG)
add_library(openmesh_baseline STATIC baseline/openmesh_baseline.cpp)
add_library(furbake::openmesh_baseline ALIAS openmesh_baseline)
furbake_target(openmesh_baseline)
target_include_directories(openmesh_baseline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/baseline
                                                  ${PROJECT_SOURCE_DIR}/libbake/include)
target_link_libraries(openmesh_baseline PRIVATE OpenMeshCore)

# The programs themselves (not the baseline library, which a test uses): ./dev leaves them
# out of the sanitizer build, where nothing runs them.
if(NOT FURBAKE_BENCH)
  return()
endif()

# A mesh none of our generators made: a UV torus GLB, by its own writer (no libbake).
add_executable(gen_torus gen_torus.c)
furbake_target(gen_torus)
target_link_libraries(gen_torus PRIVATE m)

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  furbake_target(${name})
  # Benchmarks time internal stages too: they link the library's objects.
  target_link_libraries(${name} PRIVATE bake_objects m)
endforeach()
# The internal headers of the layer each one times (libbake/CMakeLists.txt).
target_link_libraries(bench_layout PRIVATE bake_headers_layout)
target_link_libraries(bench_tangents PRIVATE bake_headers_core)
target_link_libraries(bench_bake PRIVATE furbake::openmesh_baseline meshoptimizer::meshoptimizer)
target_link_libraries(bench_tangents PRIVATE meshoptimizer::meshoptimizer)
# The clip sampler is the runtime's (furrt/clip.h: no GL).
target_link_libraries(bench_clip PRIVATE furbake::runtime)
# The layout bench reads the bake's --json report.
target_link_libraries(bench_layout_cli PRIVATE cjson)
target_include_directories(bench_layout_cli SYSTEM PRIVATE /usr/include/cjson)
