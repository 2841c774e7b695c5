# Builds the .fur reader's fuzz target with clang + libFuzzer + ASan/UBSan and
# runs it for a bounded time over the committed corpus and the generated seeds.
file(MAKE_DIRECTORY ${OUT}/corpus)
file(GLOB fur_sources ${SRC}/formats/src/*.c)
execute_process(COMMAND ${CLANG} -std=c11 -O1 -g -fsanitize=fuzzer,address,undefined
                  -fno-sanitize-recover=undefined -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION -I${SRC}/formats/include -I${SRC}/formats/src
                  ${fur_sources} ${SRC}/tests/fuzz/fuzz_fur_reader.c -lm -o ${OUT}/fuzz_fur_reader
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the fuzzer with clang failed")
endif()
execute_process(COMMAND ${OUT}/fuzz_fur_reader -seed=1 -max_total_time=20 -rss_limit_mb=2048
                  -print_final_stats=1 ${OUT}/corpus ${CORPUS} ${SEEDS}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the fuzzer found a crash (see above)")
endif()
