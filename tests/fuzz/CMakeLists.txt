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
