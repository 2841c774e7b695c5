# Tests: CTest runs them all; unit tests use cmocka.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# Tests that read ../shared/data get its path in FURBAKE_DATA_DIR and skip
# (exit 77, reported as skipped with a message) when it is absent. With
# FURBAKE_REQUIRE_DATA (./dev sets it under CI=true) a skip is a failure: a CI run
# that checked nothing must not pass.
option(FURBAKE_REQUIRE_DATA "A test that skips for want of the shared data fails" OFF)
set(FURBAKE_TEST_ENV "FURBAKE_DATA_DIR=${FURBAKE_DATA_DIR}")
if(FURBAKE_REQUIRE_DATA)
  set(FURBAKE_SKIP_CODE "")
else()
  set(FURBAKE_SKIP_CODE SKIP_RETURN_CODE 77)
endif()

# Labels, for choosing a subset (ctest -L / -LE): every test is `quick` or `slow`
# (`./dev test --quick` runs the quick ones of the plain build), the GL tests (tests/runtime)
# are also `render`, the libFuzzer runs `libfuzzer`. Slow: over about 10 s in the plain build.
set(FURBAKE_SLOW_TESTS test_cli test_fur_uv test_furview test_motion install_consumer)
# The costliest under the sanitizers, costliest first (the order of their times there).
set(FURBAKE_COSTLY_TESTS test_fur_uv test_cli test_furview test_depfile test_groom_render test_outputs
    install_consumer test_furview_limits test_motion)
# furbake_test_labels(NAME): sets NAME's labels by the rule above.
function(furbake_test_labels name)
  if(name IN_LIST FURBAKE_SLOW_TESTS)
    set(labels slow)
  else()
    set(labels quick)
  endif()
  get_filename_component(area ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(area STREQUAL "runtime")
    list(APPEND labels render)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${labels}")
  # A fresh clone has no timings yet (ctest keeps them in Testing/Temporary): the costliest
  # start first, so that -j does not end on one long test with the other core idle.
  list(FIND FURBAKE_COSTLY_TESTS ${name} rank)
  if(rank GREATER -1)
    list(LENGTH FURBAKE_COSTLY_TESTS n)
    math(EXPR cost "100 * (${n} - ${rank})")
    set_tests_properties(${name} PROPERTIES COST ${cost})
  endif()
endfunction()

# furbake_test(NAME SOURCES... [LIBS ...] [ARGS ...]): a cmocka test program.
function(furbake_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  furbake_target(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA ${T_LIBS} m)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${FURBAKE_TEST_ENV}" ${FURBAKE_SKIP_CODE})
  furbake_test_labels(${name})
endfunction()

# One folder per area; each has its own CMakeLists.txt.
set(furbake_test_areas mesh formats import_gltf import_mesh validate tangents hairmap bake layout cli install
    fuzz runtime clip)
foreach(area ${furbake_test_areas})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
