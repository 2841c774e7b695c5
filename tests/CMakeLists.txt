# Tests: CTest runs them all; unit tests use cmocka.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# Tests that read ../shared/data get its path in FURBAKE_DATA_DIR and skip
# (exit 77, reported as skipped with a message) when it is absent.
set(FURBAKE_TEST_ENV "FURBAKE_DATA_DIR=${FURBAKE_DATA_DIR}")

# furbake_test(NAME SOURCES... [LIBS ...] [ARGS ...]): a cmocka test program.
function(furbake_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  furbake_target(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA ${T_LIBS} m)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${FURBAKE_TEST_ENV}" SKIP_RETURN_CODE 77)
endfunction()

# One folder per area; each has its own CMakeLists.txt.
foreach(area mesh formats import_gltf import_mesh validate tangents hairmap bake layout cli install fuzz runtime clip)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
