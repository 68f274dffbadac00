# One bounded, reproducible fuzzer run for ctest: a fresh scratch corpus (libFuzzer writes new inputs into its
# first corpus directory, so the seed directory stays untouched), then the seeds, a fixed seed and a fixed number
# of inputs.
#   cmake -DFUZZER=<exe> -DSEEDS=<dir> -DSCRATCH=<dir> -DRUNS=<n> -P run_fuzzer.cmake
cmake_minimum_required(VERSION 3.20)
file(REMOVE_RECURSE "${SCRATCH}")
file(MAKE_DIRECTORY "${SCRATCH}")
execute_process(COMMAND "${FUZZER}" -runs=${RUNS} -seed=1 -max_len=256 -print_final_stats=1 "${SCRATCH}" "${SEEDS}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (${rc}): the crashing input is in the working directory (crash-*)")
endif()
