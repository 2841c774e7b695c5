# Runs one libFuzzer binary for a fixed number of inputs over its committed
# seeds (new inputs go to a scratch corpus in the build folder, which later
# runs start from; a fresh clone starts from the seeds alone). A crash, a leak, a timeout (-timeout, one input) or more
# than 2 GB of memory fails the test; libFuzzer leaves the input as crash-*.
file(MAKE_DIRECTORY ${WORK}/corpus)
string(REPLACE "|" ";" SEEDS "${SEEDS}") # seed folders, |-separated
if(NOT SECONDS)
  set(SECONDS 60)
endif()
# A fixed seed: every run tries the same sequence of inputs (cut short on a slower machine),
# so a red run is a finding to fix, not bad luck.
# Draco reserves memory from the counts a stream declares before it reads the data (4.6 GB
# of address space for a 100-byte .drc): a reservation that is never touched, or fails as
# bad_alloc and is reported. Its target allows single allocations up to 8 GB; what is really
# used stays bounded by -rss_limit_mb.
set(malloc_limit "")
if(FUZZER MATCHES "_drc$")
  set(malloc_limit -malloc_limit_mb=8192)
endif()
if(NOT RUNS)
  set(RUNS 100000)
endif()
execute_process(COMMAND ${FUZZER} -seed=1 -runs=${RUNS} ${malloc_limit} -max_total_time=${SECONDS}
                  -timeout=10 -rss_limit_mb=2048
                  -print_final_stats=1 -artifact_prefix=${WORK}/ ${WORK}/corpus ${SEEDS}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the fuzzer found a crash, hang or leak (see above; input in ${WORK})")
endif()
