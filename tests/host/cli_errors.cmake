# Every `pavise` subcommand given a bad argument, a missing input or an unwritable output ends with a non-zero exit
# code (not a signal: an uncaught exception would abort) and a message that names the problem.
#   cmake -DPAVISE=<pavise executable> -DSOURCE_DIR=<repository> -P cli_errors.cmake
if(NOT PAVISE OR NOT SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DPAVISE=<pavise> -DSOURCE_DIR=<repository> -P cli_errors.cmake")
endif()

set(_failures 0)

# expect_failure(<message regex> <arguments...>): runs `pavise <arguments...>` in SOURCE_DIR.
function(expect_failure message_regex)
  execute_process(COMMAND ${PAVISE} ${ARGN} WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err TIMEOUT 120)
  string(REPLACE ";" " " shown "${ARGN}")
  set(ok TRUE)
  if(NOT rc MATCHES "^[0-9]+$")
    set(ok FALSE)
    set(why "did not exit normally (${rc})")
  elseif(rc EQUAL 0)
    set(ok FALSE)
    set(why "exited 0")
  elseif(NOT "${out}${err}" MATCHES "${message_regex}")
    set(ok FALSE)
    set(why "exit ${rc}, but no message matching '${message_regex}'")
  endif()
  if(ok)
    message(STATUS "ok (exit ${rc}): pavise ${shown}")
  else()
    message(STATUS "FAIL: pavise ${shown}: ${why}\n  stdout: ${out}\n  stderr: ${err}")
    math(EXPR n "${_failures} + 1")
    set(_failures ${n} PARENT_SCOPE)
  endif()
endfunction()

set(_short simulate --throws 1 --table home_070 --quiet --no-baselines --no-verify)

# Outputs: a folder that does not exist (refused before the run), a folder nothing can be written into (after it).
expect_failure("--plots /proc/nonexistent: no such directory" ${_short} --plots /proc/nonexistent)
expect_failure("pavise simulate: error: cannot write /proc/latency.svg" ${_short} --plots /proc)
expect_failure("--json /proc/nonexistent/s.json: the folder /proc/nonexistent does not exist"
               ${_short} --json /proc/nonexistent/s.json)
expect_failure("cannot write /proc/s.md" ${_short} --markdown /proc/s.md)
expect_failure("--export /proc/nonexistent/r.json: the folder" ${_short} --export /proc/nonexistent/r.json)
expect_failure("pavise generate: --out /proc/nonexistent: no such directory"
               generate --config host_tools/tables/patch.json --out /proc/nonexistent)
expect_failure("pavise emit-constants: .*cannot write '/proc/nonexistent/c.hpp'" emit-constants --out /proc/nonexistent/c.hpp)
expect_failure("derive-acm: --out /proc/nonexistent/acm.json: the folder" derive-acm --out /proc/nonexistent/acm.json)

# Inputs that do not exist or do not parse.
expect_failure("pavise generate: cannot read '/nonexistent.json'" generate --config /nonexistent.json)
expect_failure("pavise generate: .*parse" generate --config host_tools/robot/pr2_shield.urdf)
expect_failure("pavise plan: cannot read /nonexistent.jsonl" plan --input /nonexistent.jsonl)
expect_failure("cannot read URDF /nonexistent.urdf" collide --urdf /nonexistent.urdf 0 0 0 0 0 0 0)
expect_failure("pavise emit-constants: .*cannot read '/nonexistent.urdf'" emit-constants --urdf /nonexistent.urdf --check)

# Bad arguments.
expect_failure("no table named 'nosuch'" simulate --table nosuch)
# A host-side table file that is missing, or is not a table file (the README), is refused before anything runs.
expect_failure("cannot open gen/nosuch.pvtable \\(invalid_input\\)" simulate --table-file gen/nosuch.pvtable)
expect_failure("README.md: not a pavise table file" simulate --table-file README.md)
expect_failure("--landings: nowhere not in" simulate --landings nowhere)
expect_failure("--arc full does not apply to --landings cap" ${_short} --landings cap --arc full)
expect_failure("no table named 'nosuch'" demo --table nosuch)
expect_failure("no table named 'nosuch'" plan --table nosuch 1 2 3 4 5 6)
expect_failure("give X Y Z VX VY VZ" plan 1 2 3)
expect_failure("invalid_input" plan 1e9 0 0 0 0 0)
expect_failure("7 required but received 3" fk 0 0 0)
expect_failure("Could not convert|could not be converted|failed" landing a b c 1 2 3)
expect_failure("--stride: Value 0 not in range" survey-free-angles --stride 0)
expect_failure("no table named 'nosuch'" coverage --table nosuch)
expect_failure("does not serve both arms" coverage --table home_070 --quiet)
expect_failure("--holes" coverage --table home_opt --holes /nonexistent-dir/holes.jsonl)
expect_failure("--box: 6 required|--box" coverage --box 1 2 3)
expect_failure("--throws: Value 0 not in range" simulate --throws 0)
expect_failure("A subcommand is required|subcommand is required" )

if(_failures GREATER 0)
  message(FATAL_ERROR "${_failures} command(s) did not fail cleanly")
endif()
