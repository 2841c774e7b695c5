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

# libFuzzer needs clang; the plain build runs it for a bounded time as a smoke test.
find_program(FURBAKE_CLANG clang)
if(FURBAKE_CLANG AND NOT FURBAKE_SANITIZE)
  add_test(NAME fuzz_fur_reader_libfuzzer
    COMMAND ${CMAKE_COMMAND} -DCLANG=${FURBAKE_CLANG} -DSRC=${PROJECT_SOURCE_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/libfuzzer -DSEEDS=${fur_seeds}
            -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/fur
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_libfuzzer.cmake)
  set_tests_properties(fuzz_fur_reader_libfuzzer PROPERTIES FIXTURES_REQUIRED fur_seeds TIMEOUT 300)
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
  # With a clang build (-DFURBAKE_FUZZ=ON, CC=clang CXX=clang++; all code is
  # then instrumented for coverage, see the top CMakeLists.txt): real libFuzzer
  # binaries, each run for a fixed short time over its seeds (label libfuzzer;
  # ./dev test runs them).
  if(FURBAKE_FUZZ AND CMAKE_C_COMPILER_ID STREQUAL "Clang")
    add_executable(fuzz_import_${kind} fuzz_import.c)
    target_compile_definitions(fuzz_import_${kind} PRIVATE FUZZ_EXT=".${kind}")
    target_compile_options(fuzz_import_${kind} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_import_${kind} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_import_${kind} PRIVATE furbake::bake)
    # libbake's C++ under UBSan needs clang's C++ UBSan runtime: link as C++
    set_target_properties(fuzz_import_${kind} PROPERTIES LINKER_LANGUAGE CXX)
    list(APPEND fuzz_import_targets fuzz_import_${kind})
    # A fixed number of inputs from seed 1 (about 12 s each on a 2-core machine): every
    # fresh clone tries the same sequence, the one last seen passing; FURBAKE_FUZZ_SECONDS
    # caps the time on a slow machine (a prefix of the same sequence).
    set(runs_glb 140000)
    set(runs_gltf 120000)
    set(runs_obj 120000)
    set(runs_ply 45000)
    set(runs_off 240000)
    set(runs_stl 120000)
    set(runs_drc 45000)
    add_test(NAME fuzz_import_${kind}_libfuzzer
      COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_import_${kind}>
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/libfuzzer-${kind} -DSEEDS=${seed_dir}
              -DSECONDS=${FURBAKE_FUZZ_SECONDS} -DRUNS=${runs_${kind}}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_libfuzzer_import.cmake)
    set_tests_properties(fuzz_import_${kind}_libfuzzer PROPERTIES LABELS libfuzzer TIMEOUT 120)
  endif()
endforeach()
if(fuzz_import_targets)
  add_custom_target(fuzz_importers DEPENDS ${fuzz_import_targets})
endif()
