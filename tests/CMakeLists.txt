include(PaviseWarnings)

# GoogleTest: Debian's prebuilt library natively; built from Debian's sources (/usr/src/googletest) when
# cross-compiling, so the aarch64 tests link an aarch64 gtest.
if(CMAKE_CROSSCOMPILING)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  set(PAVISE_GTEST gtest)
else()
  find_package(GTest REQUIRED)
  set(PAVISE_GTEST GTest::gtest)
endif()

# Test support: the heap trap and the suite-size flags, shared by every test executable. Runtime tests run the
# checked runtime (Eigen's allocation check armed, src/CMakeLists.txt) when the build has one.
if(TARGET pavise::runtime_checked)
  set(PAVISE_TEST_RUNTIME pavise::runtime_checked)
else()
  set(PAVISE_TEST_RUNTIME pavise::runtime)
endif()
# A sanitizer build without host tools, benchmarks or install (preset asan) has no use for the release runtime: its
# two other programs (the cross-arch digest, which only runs there, and the fuzzers' seed corpus) take the tests'
# runtime too, and the release copy is left out of the default build (the fuzzers compile a third, instrumented
# copy of the sources, tests/fuzz).
set(PAVISE_TOOL_RUNTIME pavise::runtime)
if(PAVISE_SANITIZE AND NOT PAVISE_BUILD_HOST_TOOLS AND NOT PAVISE_BUILD_BENCHMARKS AND NOT PAVISE_INSTALL)
  set(PAVISE_TOOL_RUNTIME ${PAVISE_TEST_RUNTIME})
  set_target_properties(pavise_runtime PROPERTIES EXCLUDE_FROM_ALL TRUE)
endif()
add_library(pavise_test_support STATIC support/alloc_trap.cpp support/test_main.cpp)
target_include_directories(pavise_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(pavise_test_support PUBLIC pavise::headers ${PAVISE_GTEST})
pavise_sanitize(pavise_test_support)
# Route every C allocation in the test executables through the trap (see support/alloc_trap.cpp).
target_link_options(pavise_test_support INTERFACE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=aligned_alloc -Wl,--wrap=posix_memalign)
if(CMAKE_CROSSCOMPILING)
  # Static executables run under qemu-user without a target sysroot.
  target_link_options(pavise_test_support INTERFACE -static)
endif()
if(CMAKE_CROSSCOMPILING_EMULATOR)
  # qemu-user cannot re-exec a foreign binary: death tests fork without exec there (see support/test_main.cpp).
  target_compile_definitions(pavise_test_support PRIVATE PAVISE_DEATH_TEST_STYLE="fast")
endif()

# pavise_add_test(NAME <name> SOURCES <files...> [HOST] [SCALE <x>] [ARGS <ctest args...>] [LIBS <libs...>]
#                 [LABELS <labels...>]); SCALE replaces PAVISE_TEST_SCALE for this test
# Adds a gtest executable linked with the runtime, the tables and the test support, and registers it with ctest.
# Runtime tests link the checked runtime; HOST tests (they link pavise_host, which carries the release runtime that
# the host tools use) link the release runtime, so that one executable never holds two builds of the runtime.
function(pavise_add_test)
  cmake_parse_arguments(T "HOST" "NAME;SCALE" "SOURCES;ARGS;LIBS;LABELS" ${ARGN})
  if(NOT DEFINED T_SCALE)
    set(T_SCALE ${PAVISE_TEST_SCALE})
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  if(T_HOST)
    set(_runtime pavise::runtime)
  else()
    set(_runtime ${PAVISE_TEST_RUNTIME})
  endif()
  target_link_libraries(${T_NAME} PRIVATE pavise_test_support ${T_LIBS} ${_runtime} pavise::tables)
  pavise_target_warnings(${T_NAME})
  pavise_sanitize(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS} --scale=${T_SCALE})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
endfunction()

# ---- runtime tests (run natively and under qemu-aarch64) ------------------------------------------------------
# test_planner and test_portable_math run a quarter of the native case counts under qemu-aarch64 (the emulated run is
# ~10x slower; the cross-arch digest compares every output bit of the runtime against x86-64's anyway, and the native
# and sanitizer builds run the full counts; `--scale=1` on the binary runs them under qemu too). test_replan keeps its
# full counts: its rarer paths (a fallback after a refused candidate, the motion-check bound reached) need them.
if(CMAKE_CROSSCOMPILING)
  set(_pavise_emulated_scale 0.25)
else()
  set(_pavise_emulated_scale ${PAVISE_TEST_SCALE})
endif()
pavise_add_test(NAME test_foundation SOURCES test_foundation.cpp LABELS runtime)
pavise_add_test(NAME test_trajectory SOURCES test_trajectory.cpp LABELS runtime)
pavise_add_test(NAME test_quartic SOURCES test_quartic.cpp LABELS runtime)
pavise_add_test(NAME test_portable_math SOURCES test_portable_math.cpp SCALE ${_pavise_emulated_scale} LABELS runtime)
pavise_add_test(NAME test_landing SOURCES test_landing.cpp LABELS runtime)
pavise_add_test(NAME test_kinematics SOURCES test_kinematics.cpp LABELS runtime)
pavise_add_test(NAME test_mirror SOURCES test_mirror.cpp LABELS runtime)
pavise_add_test(NAME test_lattice SOURCES test_lattice.cpp LABELS runtime)
pavise_add_test(NAME test_planner SOURCES test_planner.cpp SCALE ${_pavise_emulated_scale} LABELS runtime)
pavise_add_test(NAME test_two_arms SOURCES test_two_arms.cpp ${PROJECT_SOURCE_DIR}/gen/regression/table_patch_mirror.cpp LABELS runtime)
pavise_add_test(NAME test_direct_goals SOURCES test_direct_goals.cpp ${PROJECT_SOURCE_DIR}/gen/regression/table_patch_direct.cpp
                ${PROJECT_SOURCE_DIR}/gen/regression/direct_patch_direct.cpp LABELS runtime)
pavise_add_test(NAME test_shield_offsets SOURCES test_shield_offsets.cpp LABELS runtime)
pavise_add_test(NAME test_table_integrity SOURCES test_table_integrity.cpp LABELS runtime)
pavise_add_test(NAME test_motion_check SOURCES test_motion_check.cpp LABELS runtime)
pavise_add_test(NAME test_replan SOURCES test_replan.cpp LABELS runtime)
pavise_add_test(NAME test_retiming SOURCES test_retiming.cpp LABELS runtime)
pavise_add_test(NAME test_estimator SOURCES test_estimator.cpp LABELS runtime)
pavise_add_test(NAME test_blocker SOURCES test_blocker.cpp LABELS runtime)
# ctest -j starts tests in descending COST when it has no timings of its own yet (a fresh build tree, as in CI): the
# long ones first, so that no long test starts last while the other slot idles. Rough seconds of the suite's runs.
if(CMAKE_CROSSCOMPILING_EMULATOR)  # qemu-user
  set_tests_properties(test_replan PROPERTIES COST 64)
  set_tests_properties(test_planner PROPERTIES COST 15)
  set_tests_properties(test_quartic PROPERTIES COST 14)
  set_tests_properties(test_portable_math test_retiming PROPERTIES COST 10)
  set_tests_properties(test_two_arms PROPERTIES COST 6)
  set_tests_properties(test_blocker test_estimator PROPERTIES COST 4)
elseif(PAVISE_SANITIZE)
  set_tests_properties(test_replan PROPERTIES COST 28)
else()
  set_tests_properties(test_planner test_replan PROPERTIES COST 8)
endif()

# ---- cross-architecture digest: same bits on x86-64 and aarch64 (see crossarch/CMakeLists.txt) ----------------
add_subdirectory(crossarch)

# ---- source checks (host only) --------------------------------------------------------------------------------
if(NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME check_heap_free
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_heap_free.py
                   ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  # The check must be able to fail: run it on a fixture full of violations and expect failure.
  add_test(NAME check_heap_free_catches_violations
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_heap_free.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/heap_violations)
  set_tests_properties(check_heap_free_catches_violations PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(check_heap_free check_heap_free_catches_violations PROPERTIES LABELS "lint")

  # Style: every hand-written C++ file is what clang-format makes of it (.clang-format), and the runtime passes the
  # checks in .clang-tidy. Both tools come from Debian (quickstart installs them); a missing tool fails the test.
  find_program(PAVISE_CLANG_FORMAT NAMES clang-format-14 clang-format)
  find_program(PAVISE_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
  if(PAVISE_CLANG_FORMAT)
    add_test(NAME check_format
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_format.py ${PAVISE_CLANG_FORMAT}
                     ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME check_format COMMAND sh -c "echo 'clang-format not found (apt-get install clang-format)' >&2; exit 1")
  endif()
  if(PAVISE_CLANG_TIDY)
    # Each file once (compile_commands.json lists the runtime's sources for the release and the checked build: the
    # same code), on up to 4 cores; PROCESSORS tells ctest -j how many it takes.
    file(GLOB _tidy_sources ${PROJECT_SOURCE_DIR}/src/*.cpp)
    cmake_host_system_information(RESULT _tidy_jobs QUERY NUMBER_OF_LOGICAL_CORES)
    if(_tidy_jobs GREATER 4)
      set(_tidy_jobs 4)
    endif()
    add_test(NAME clang_tidy_runtime
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_clang_tidy.py ${PAVISE_CLANG_TIDY}
                     ${PROJECT_BINARY_DIR} ${_tidy_jobs} ${_tidy_sources})
    set_tests_properties(clang_tidy_runtime PROPERTIES PROCESSORS ${_tidy_jobs} COST 100)
  else()
    add_test(NAME clang_tidy_runtime COMMAND sh -c "echo 'clang-tidy not found (apt-get install clang-tidy)' >&2; exit 1")
  endif()
  set_tests_properties(check_format clang_tidy_runtime PROPERTIES LABELS "lint")

  # Install/export: install the runtime into a fresh prefix and build tests/consumer (find_package) against it.
  if(PAVISE_INSTALL)
    add_test(NAME consumer_find_package
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                     -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer "-DGENERATOR=${CMAKE_GENERATOR}"
                     -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DPAVISE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
    set_tests_properties(consumer_find_package PROPERTIES LABELS "install" COST 12)
  endif()

  # One-include compile check per public header: each header must stand alone.
  file(GLOB_RECURSE _pavise_public_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
       ${PROJECT_SOURCE_DIR}/include/pavise/*.hpp)
  set(_header_check_sources)
  foreach(h ${_pavise_public_headers})
    string(REGEX REPLACE "[/.]" "_" _n ${h})
    set(_src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${_n}.cpp)
    file(WRITE ${_src}.in "#include <${h}>\n#include <${h}>\n")
    configure_file(${_src}.in ${_src} COPYONLY)
    list(APPEND _header_check_sources ${_src})
  endforeach()
  add_library(pavise_header_check OBJECT ${_header_check_sources})
  target_link_libraries(pavise_header_check PRIVATE pavise::headers)
  pavise_target_warnings(pavise_header_check)
  target_compile_options(pavise_header_check PRIVATE -fno-exceptions -fno-rtti)
endif()

if(PAVISE_BUILD_HOST_TOOLS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(host)
endif()

if(PAVISE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
