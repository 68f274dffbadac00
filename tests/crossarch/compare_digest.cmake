# Compares the digest printed by the target build of test_crossarch_digest (run through the emulator) with the one
# printed by the same program built for the host. Any difference fails, and the first differing recorded values are
# printed (both programs rerun with --dump).
#   cmake -DREFERENCE=<host exe> -DTARGET=<target exe> "-DEMULATOR=<emulator|args...>" [-DPERTURB=ON]
#         -P compare_digest.cmake
cmake_minimum_required(VERSION 3.20)
foreach(v REFERENCE TARGET)
  if(NOT EXISTS "${${v}}")
    message(FATAL_ERROR "compare_digest: ${v} executable not found: '${${v}}'")
  endif()
endforeach()
string(REPLACE "|" ";" EMULATOR "${EMULATOR}")
set(_extra)
if(PERTURB)
  set(_extra --perturb)
endif()

execute_process(COMMAND ${REFERENCE} OUTPUT_VARIABLE _ref RESULT_VARIABLE _ref_rc ERROR_VARIABLE _ref_err)
execute_process(COMMAND ${EMULATOR} ${TARGET} ${_extra} OUTPUT_VARIABLE _tgt RESULT_VARIABLE _tgt_rc
                ERROR_VARIABLE _tgt_err)
message(STATUS "host (reference) digest:\n${_ref}")
message(STATUS "target digest (${EMULATOR}):\n${_tgt}")
if(NOT _ref_rc EQUAL 0)
  message(FATAL_ERROR "compare_digest: the host digest program failed (${_ref_rc}): ${_ref_err}")
endif()
if(NOT _tgt_rc EQUAL 0 AND NOT PERTURB)
  message(FATAL_ERROR "compare_digest: the target digest program failed (${_tgt_rc}): ${_tgt_err}")
endif()

if(_ref STREQUAL _tgt)
  message(STATUS "DIGEST MATCH: the target computes the same bits as the host")
  return()
endif()

# Locate the first differing recorded values: dump only the sections whose digests differ, then diff(1) the dumps.
string(REPLACE "\n" ";" _ref_lines "${_ref}")
string(REPLACE "\n" ";" _tgt_lines "${_tgt}")
set(_bad_sections)
foreach(_line ${_ref_lines})
  if(_line MATCHES "^section ([a-z0-9_]+) " AND NOT _line IN_LIST _tgt_lines)
    list(APPEND _bad_sections ${CMAKE_MATCH_1})
  endif()
endforeach()
message("sections that differ: ${_bad_sections}")
get_filename_component(_dir "${TARGET}" DIRECTORY)
foreach(_s ${_bad_sections})
  execute_process(COMMAND ${REFERENCE} --dump=${_s} OUTPUT_FILE ${_dir}/digest_${_s}.host.txt)
  execute_process(COMMAND ${EMULATOR} ${TARGET} --dump=${_s} ${_extra} OUTPUT_FILE ${_dir}/digest_${_s}.target.txt)
  execute_process(COMMAND diff ${_dir}/digest_${_s}.host.txt ${_dir}/digest_${_s}.target.txt
                  OUTPUT_VARIABLE _diff)
  string(LENGTH "${_diff}" _len)
  if(_len GREATER 2000)
    string(SUBSTRING "${_diff}" 0 2000 _diff)
    set(_diff "${_diff}\n...")
  endif()
  message("first differences in section ${_s} (< host, > target; full dumps in ${_dir}/digest_${_s}.*.txt):\n${_diff}")
endforeach()
message(FATAL_ERROR "DIGEST MISMATCH: the target and the host disagree on the bits above")
