# Line coverage of the runtime (src/*.cpp) reached by the fuzzers' corpora: replays every corpus input once through
# the llvm-cov copies of the fuzz targets, merges the profiles and prints llvm-cov's per-file report and total.
#   cmake -DBIN=<fuzz build dir> -DSEEDS=<seed root> [-DCORPUS_ROOT=<dir with one corpus per target>]
#         -DPROFDATA=llvm-profdata -DCOV=llvm-cov -DSRC=<repo>/src -DFUZZERS=plan,landing,... -P coverage_report.cmake
cmake_minimum_required(VERSION 3.20)
string(REPLACE "," ";" FUZZERS "${FUZZERS}")
set(_out ${BIN}/coverage)
file(REMOVE_RECURSE ${_out})
file(MAKE_DIRECTORY ${_out})
set(_objects)
foreach(_f ${FUZZERS})
  set(_dirs ${SEEDS}/${_f})
  if(CORPUS_ROOT AND IS_DIRECTORY ${CORPUS_ROOT}/${_f})
    list(APPEND _dirs ${CORPUS_ROOT}/${_f})
  endif()
  set(ENV{LLVM_PROFILE_FILE} ${_out}/${_f}-%p.profraw)
  # -runs=0: execute the corpus once, no mutation.
  execute_process(COMMAND ${BIN}/fuzz_${_f}_cov -runs=0 ${_dirs} RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "fuzz_${_f}_cov failed on its corpus (${_rc}):\n${_err}")
  endif()
  string(REGEX MATCH "INITED[^\n]*" _inited "${_err}")
  message(STATUS "fuzz_${_f}: replayed ${_dirs}: ${_inited}")
  list(APPEND _objects -object ${BIN}/fuzz_${_f}_cov)
endforeach()
file(GLOB _raw ${_out}/*.profraw)
execute_process(COMMAND ${PROFDATA} merge -sparse ${_raw} -o ${_out}/merged.profdata COMMAND_ERROR_IS_FATAL ANY)
file(GLOB _sources ${SRC}/*.cpp)
list(POP_FRONT _objects _first_flag _first)
execute_process(COMMAND ${COV} report ${_first} ${_objects} -instr-profile=${_out}/merged.profdata ${_sources}
                OUTPUT_VARIABLE _report COMMAND_ERROR_IS_FATAL ANY)
message("${_report}")
file(WRITE ${_out}/report.txt "${_report}")
execute_process(COMMAND ${COV} show ${_first} ${_objects} -instr-profile=${_out}/merged.profdata -format=text
                        -show-line-counts-or-regions ${_sources}
                OUTPUT_FILE ${_out}/lines.txt COMMAND_ERROR_IS_FATAL ANY)
message(STATUS "per-line counts: ${_out}/lines.txt")
