# Fuzz targets: replayed over their corpus in every build (any compiler, under the
# build's sanitizers); with clang, also fuzzed for a short while by libFuzzer.
add_executable(make_fur_seeds make_fur_seeds.c)
furbake_target(make_fur_seeds)
target_include_directories(make_fur_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(make_fur_seeds PRIVATE furbake::formats)

add_executable(replay_fur_reader fuzz_fur_reader.c replay.c)
furbake_target(replay_fur_reader)
target_link_libraries(replay_fur_reader PRIVATE furbake::formats)

set(fur_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds-fur)
add_test(NAME fuzz_seeds_fur COMMAND ${CMAKE_COMMAND} -E make_directory ${fur_seeds})
add_test(NAME fuzz_seeds_fur_write COMMAND make_fur_seeds ${fur_seeds})
set_tests_properties(fuzz_seeds_fur PROPERTIES FIXTURES_SETUP fur_seeds_dir)
set_tests_properties(fuzz_seeds_fur_write PROPERTIES FIXTURES_SETUP fur_seeds FIXTURES_REQUIRED fur_seeds_dir)
add_test(NAME fuzz_replay_fur_reader
         COMMAND replay_fur_reader ${CMAKE_CURRENT_SOURCE_DIR}/corpus/fur ${fur_seeds})
set_tests_properties(fuzz_replay_fur_reader PROPERTIES FIXTURES_REQUIRED fur_seeds)
foreach(t fuzz_seeds_fur fuzz_seeds_fur_write fuzz_replay_fur_reader)
  furbake_test_labels(${t})
endforeach()

# furbake_libfuzzer(NAME RUNS SEEDS LIBS... ): with a clang build (-DFURBAKE_FUZZ=ON,
# CC=clang CXX=clang++; all code is then instrumented for coverage, see the top
# CMakeLists.txt), a real libFuzzer binary NAME from NAME's sources, run by the test
# NAME_libfuzzer (label libfuzzer; ./dev test runs them) for a fixed number of inputs
# from seed 1 over SEEDS: every fresh clone tries the same sequence, the one last seen
# passing; FURBAKE_FUZZ_SECONDS caps the time on a slow machine (a prefix of the same
# sequence). One rule for every fuzz target.
set(furbake_fuzzers)
function(furbake_libfuzzer name runs seeds)
  if(NOT (FURBAKE_FUZZ AND CMAKE_C_COMPILER_ID STREQUAL "Clang"))
    return()
  endif()
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;DEFINES;FIXTURES" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  # libbake's C++ under UBSan needs clang's C++ UBSan runtime: link as C++
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
  string(REPLACE ";" "|" seeds "${seeds}") # one argument; the script splits it
  add_test(NAME ${name}_libfuzzer
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/libfuzzer-${name} "-DSEEDS=${seeds}"
            -DSECONDS=${FURBAKE_FUZZ_SECONDS} -DRUNS=${runs}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_libfuzzer.cmake)
  set_tests_properties(${name}_libfuzzer PROPERTIES LABELS "libfuzzer;slow" TIMEOUT 120)
  if(F_FIXTURES)
    set_tests_properties(${name}_libfuzzer PROPERTIES FIXTURES_REQUIRED "${F_FIXTURES}")
  endif()
  set(furbake_fuzzers ${furbake_fuzzers} ${name} PARENT_SCOPE)
endfunction()

# The .fur reader, over the committed corpus and the generated seeds: its own copy of the
# reader, built to ignore checksum mismatches (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
# so that mutated inputs reach the layout checks behind them.
file(GLOB fur_reader_sources ${PROJECT_SOURCE_DIR}/formats/src/*.c)
furbake_libfuzzer(fuzz_fur_reader 200000 "${CMAKE_CURRENT_SOURCE_DIR}/corpus/fur;${fur_seeds}"
                  SOURCES fuzz_fur_reader.c ${fur_reader_sources} LIBS Threads::Threads m
                  DEFINES FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION FIXTURES fur_seeds)
if(TARGET fuzz_fur_reader)
  target_include_directories(fuzz_fur_reader PRIVATE ${PROJECT_SOURCE_DIR}/formats/include
                             ${PROJECT_SOURCE_DIR}/formats/src)
  set_target_properties(fuzz_fur_reader PROPERTIES LINKER_LANGUAGE C)
endif()

# The importers: one target per file kind (the extension picks the reader),
# replayed over the committed seeds and, when present, the shared test data.
set(fuzz_data ${FURBAKE_DATA_DIR})
foreach(kind glb gltf obj ply off stl drc)
  add_executable(replay_import_${kind} fuzz_import.c replay.c)
  furbake_target(replay_import_${kind})
  target_compile_definitions(replay_import_${kind} PRIVATE FUZZ_EXT=".${kind}")
  target_link_libraries(replay_import_${kind} PRIVATE furbake::bake)
  set(seed_dir ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${kind})
  set(data_dirs)
  if(kind STREQUAL "glb" OR kind STREQUAL "gltf")
    list(APPEND data_dirs --optional ${fuzz_data}/gltf --optional ${fuzz_data}/invalid-gltf)
  else()
    list(APPEND data_dirs --optional ${fuzz_data}/mesh)
  endif()
  add_test(NAME fuzz_replay_import_${kind}
           COMMAND replay_import_${kind} --ext .${kind} ${seed_dir} ${data_dirs})
  furbake_test_labels(fuzz_replay_import_${kind})
  # About 6 s each on a 2-core machine.
  set(runs_glb 70000)
  set(runs_gltf 60000)
  set(runs_obj 60000)
  set(runs_ply 22000)
  set(runs_off 120000)
  set(runs_stl 60000)
  set(runs_drc 22000)
  furbake_libfuzzer(fuzz_import_${kind} ${runs_${kind}} ${seed_dir}
                    SOURCES fuzz_import.c DEFINES FUZZ_EXT=".${kind}" LIBS furbake::bake)
endforeach()
if(furbake_fuzzers)
  add_custom_target(fuzzers DEPENDS ${furbake_fuzzers} make_fur_seeds)
endif()
