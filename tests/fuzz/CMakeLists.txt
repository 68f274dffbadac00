# libFuzzer targets (clang, preset asan) for plan_block, predict_landing, the quartic solvers and the IK. The bytes
# are decoded into the documented input space (fuzz_input.hpp); a generated seed corpus of §IV throws and poses
# starts each run. ctest runs each target for a fixed number of inputs from a fixed seed (reproducible, ~15 s);
# docs/fuzzing.md has the long runs and the coverage report.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PAVISE_BUILD_FUZZERS needs clang (libFuzzer): use the asan preset")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the imported target the runtime's link interface names
option(PAVISE_FUZZ_COVERAGE "Also build llvm-cov replay copies of the fuzzers (target fuzz_coverage_report)" OFF)

# pavise_runtime_clone(<name> <extra compile flags...>): a static library from the runtime's own sources with the
# runtime's own include paths, definitions and options (copied from pavise_runtime, so it follows src/CMakeLists.txt)
# plus the extra flags. The fuzzers need the runtime itself instrumented: with only the fuzz target's file
# instrumented, libFuzzer gets no feedback from the code under test.
function(pavise_runtime_clone name)
  get_target_property(_sources pavise_runtime SOURCES)
  add_library(${name} STATIC ${_sources})
  foreach(_p INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS COMPILE_FEATURES LINK_LIBRARIES
             INTERFACE_INCLUDE_DIRECTORIES INTERFACE_COMPILE_DEFINITIONS INTERFACE_COMPILE_OPTIONS
             INTERFACE_COMPILE_FEATURES INTERFACE_LINK_LIBRARIES)
    get_target_property(_v pavise_runtime ${_p})
    if(_v)
      set_property(TARGET ${name} PROPERTY ${_p} "${_v}")
    endif()
  endforeach()
  target_compile_options(${name} PRIVATE ${ARGN})
endfunction()

# Coverage-guided fuzzing: libFuzzer's edge counters in the runtime, ASan + UBSan (copied from the runtime's flags).
pavise_runtime_clone(pavise_runtime_fuzz -fsanitize=fuzzer-no-link)

# The seed corpus, written at build time.
add_executable(fuzz_seed_corpus seed_corpus.cpp)
# fuzz_input.hpp takes the §IV law from the runtime tests' support headers (header-only).
target_include_directories(fuzz_seed_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(fuzz_seed_corpus PRIVATE ${PAVISE_TOOL_RUNTIME} pavise::tables)  # tests/CMakeLists.txt
pavise_sanitize(fuzz_seed_corpus)
set(PAVISE_FUZZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(OUTPUT ${PAVISE_FUZZ_SEEDS}/stamp
                   COMMAND ${CMAKE_COMMAND} -E remove_directory ${PAVISE_FUZZ_SEEDS}
                   COMMAND fuzz_seed_corpus ${PAVISE_FUZZ_SEEDS}
                   COMMAND ${CMAKE_COMMAND} -E touch ${PAVISE_FUZZ_SEEDS}/stamp
                   DEPENDS fuzz_seed_corpus
                   COMMENT "Writing the fuzzers' seed corpus")
add_custom_target(fuzz_seeds ALL DEPENDS ${PAVISE_FUZZ_SEEDS}/stamp)

# <target>: <inputs per ctest run> (about 15-25 s each on one core of the project's machine; the estimator's and the
# blocker's inputs are streams of many updates each: 20,000 and 3,000 of them took 40-50 s).
set(_fuzzers plan:10000 landing:250000 quartic:1000000 ik:200000 replan:2000 estimator:8000 blocker:1500)
set(_fuzz_names)
foreach(_entry ${_fuzzers})
  string(REPLACE ":" ";" _parts ${_entry})
  list(GET _parts 0 _f)
  list(APPEND _fuzz_names ${_f})
  list(GET _parts 1 _runs)
  add_executable(fuzz_${_f} fuzz_${_f}.cpp)
  target_include_directories(fuzz_${_f} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(fuzz_${_f} PRIVATE pavise_runtime_fuzz pavise::tables)
  target_compile_options(fuzz_${_f} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(fuzz_${_f} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(fuzz_${_f} fuzz_seeds)
  add_test(NAME fuzz_${_f}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_${_f}> -DSEEDS=${PAVISE_FUZZ_SEEDS}/${_f}
                   -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${_f} -DRUNS=${_runs}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz_${_f} PROPERTIES LABELS "fuzz" COST 20)  # before the short runtime tests (ctest -j)

  if(PAVISE_FUZZ_COVERAGE)
    # Replay copies: same fuzz target, runtime with llvm-cov instrumentation; `fuzz_<f>_cov -runs=0 DIR...` runs
    # each input once and writes a .profraw.
    if(NOT TARGET pavise_runtime_cov)
      pavise_runtime_clone(pavise_runtime_cov -fprofile-instr-generate -fcoverage-mapping)
    endif()
    add_executable(fuzz_${_f}_cov fuzz_${_f}.cpp)
    target_include_directories(fuzz_${_f}_cov PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_link_libraries(fuzz_${_f}_cov PRIVATE pavise_runtime_cov pavise::tables)
    target_compile_options(fuzz_${_f}_cov PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${_f}_cov PRIVATE -fsanitize=fuzzer,address,undefined -fprofile-instr-generate)
  endif()
endforeach()

if(PAVISE_FUZZ_COVERAGE)
  string(REPLACE ";" "," _fuzz_list "${_fuzz_names}")
  list(TRANSFORM _fuzz_names REPLACE "^(.+)$" "fuzz_\\1_cov" OUTPUT_VARIABLE _cov_targets)
  find_program(PAVISE_LLVM_PROFDATA NAMES llvm-profdata-14 llvm-profdata REQUIRED)
  find_program(PAVISE_LLVM_COV NAMES llvm-cov-14 llvm-cov REQUIRED)
  # Corpus directories to replay: the seeds, plus PAVISE_FUZZ_CORPUS_ROOT/<target> if given (a long run's corpus).
  set(PAVISE_FUZZ_CORPUS_ROOT "" CACHE PATH "Directory with one corpus folder per fuzz target (plan, landing, ...)")
  add_custom_target(fuzz_coverage_report
    COMMAND ${CMAKE_COMMAND} -DBIN=${CMAKE_CURRENT_BINARY_DIR} -DSEEDS=${PAVISE_FUZZ_SEEDS}
            -DCORPUS_ROOT=${PAVISE_FUZZ_CORPUS_ROOT} -DPROFDATA=${PAVISE_LLVM_PROFDATA} -DCOV=${PAVISE_LLVM_COV}
            -DSRC=${PROJECT_SOURCE_DIR}/src -DFUZZERS=${_fuzz_list}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/coverage_report.cmake
    DEPENDS ${_cov_targets} fuzz_seeds
    USES_TERMINAL VERBATIM
    COMMENT "Replaying the corpora through the llvm-cov copies of the fuzzers")
endif()
