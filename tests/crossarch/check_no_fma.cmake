# Fails if an object or archive contains a fused multiply-add instruction (aarch64 fmadd/fmsub/fnmadd/fnmsub, vector
# fmla/fmls). The runtime is compiled with -ffp-contract=off, so the compiler never fuses, but a library can still
# ask for it through intrinsics (Eigen's NEON pmadd is vfmaq_f64): a fused result differs from x86-64 in the last bit.
#   cmake -DOBJDUMP=<objdump> -DINPUT=<file.a|file.o> -P check_no_fma.cmake
cmake_minimum_required(VERSION 3.20)
if(NOT EXISTS "${INPUT}")
  message(FATAL_ERROR "check_no_fma: input not found: '${INPUT}'")
endif()
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn "${INPUT}" OUTPUT_VARIABLE _asm RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "check_no_fma: ${OBJDUMP} failed (${_rc})")
endif()
string(REGEX MATCHALL "[\n][^\n]*\t(fmadd|fmsub|fnmadd|fnmsub|fmla|fmls)[ \t][^\n]*" _hits "${_asm}")
list(LENGTH _hits _n)
if(_n GREATER 0)
  list(SUBLIST _hits 0 5 _first)
  string(REPLACE ";" "" _first "${_first}")
  message(FATAL_ERROR "check_no_fma: ${_n} fused multiply-add instructions in ${INPUT}, e.g.:${_first}")
endif()
message(STATUS "check_no_fma: no fused multiply-add in ${INPUT}")
