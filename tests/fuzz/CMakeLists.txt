# libFuzzer targets (clang, preset asan): arbitrary bytes into the public runtime API. ctest runs each for a fixed
# number of inputs from a fixed seed, so the run is reproducible and bounded; run them by hand for longer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PAVISE_BUILD_FUZZERS needs clang (libFuzzer): use the asan preset")
endif()
add_executable(fuzz_plan fuzz_plan.cpp)
target_link_libraries(fuzz_plan PRIVATE pavise::runtime pavise::tables)
target_compile_options(fuzz_plan PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(fuzz_plan PRIVATE -fsanitize=fuzzer,address,undefined)
add_test(NAME fuzz_plan COMMAND fuzz_plan -runs=200000 -seed=1 -max_len=128)
set_tests_properties(fuzz_plan PROPERTIES LABELS "fuzz")
