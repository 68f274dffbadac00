# Cross-architecture digest (see tests/test_crossarch_digest.cpp). Natively it only runs (and checks that it is
# repeatable). In an emulated cross build the same program is also built for the host (an ExternalProject of this
# source tree with the host compiler) and ctest compares the two digests bit for bit.
include(PaviseWarnings)

add_executable(test_crossarch_digest ${PROJECT_SOURCE_DIR}/tests/test_crossarch_digest.cpp)
target_link_libraries(test_crossarch_digest PRIVATE pavise::runtime pavise::tables)
pavise_target_warnings(test_crossarch_digest)
pavise_sanitize(test_crossarch_digest)
# A stage joins the digest once its public header and its source both exist (PAVISE_DIGEST_HAS_<STAGE>); the
# src/*.cpp glob (CONFIGURE_DEPENDS) reconfigures when a source appears. Entries: <STAGE>:<header>:<source>.
foreach(_entry QUARTIC:quartic.hpp:quartic.cpp LANDING:landing.hpp:landing.cpp PLANNER:planner.hpp:plan.cpp
               RETIMING:retiming.hpp:retiming.cpp REPLAN:replan.hpp:replan.cpp)
  string(REPLACE ":" ";" _parts ${_entry})
  list(GET _parts 0 _stage)
  list(GET _parts 1 _header)
  list(GET _parts 2 _source)
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/pavise/${_header} AND EXISTS ${PROJECT_SOURCE_DIR}/src/${_source})
    target_compile_definitions(test_crossarch_digest PRIVATE PAVISE_DIGEST_HAS_${_stage})
  endif()
endforeach()
if(CMAKE_CROSSCOMPILING)
  target_link_options(test_crossarch_digest PRIVATE -static)
endif()
add_test(NAME test_crossarch_digest COMMAND test_crossarch_digest)
set_tests_properties(test_crossarch_digest PROPERTIES LABELS "runtime;crossarch")

if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  include(ExternalProject)
  set(_ref_dir ${CMAKE_BINARY_DIR}/host-reference)
  set(_ref_exe ${_ref_dir}/tests/crossarch/test_crossarch_digest)
  set(_py)
  if(Python3_EXECUTABLE)
    set(_py -DPython3_EXECUTABLE=${Python3_EXECUTABLE})
  endif()
  # Same sources, same build type, host compiler (no toolchain file is passed on).
  ExternalProject_Add(pavise_host_reference
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${_ref_dir}
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DPAVISE_BUILD_TESTS=ON -DPAVISE_BUILD_HOST_TOOLS=OFF
               -DPAVISE_BUILD_BENCHMARKS=OFF -DPAVISE_INSTALL=OFF -DPAVISE_ALLOC_TRAP=${PAVISE_ALLOC_TRAP} ${_py}
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${_ref_dir} --target test_crossarch_digest
    BUILD_ALWAYS TRUE
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${_ref_exe})
  add_dependencies(test_crossarch_digest pavise_host_reference)

  # The emulator command is a list ("qemu-aarch64;-L;<sysroot>"); passed joined with '|' so it stays one argument.
  string(REPLACE ";" "|" _emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  set(_compare ${CMAKE_COMMAND} -DREFERENCE=${_ref_exe} -DTARGET=$<TARGET_FILE:test_crossarch_digest>
      "-DEMULATOR=${_emulator}")
  add_test(NAME crossarch_digest_matches_host
           COMMAND ${_compare} -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_digest.cmake)
  # The comparison must be able to fail: one flipped bit in the target's output has to be reported.
  add_test(NAME crossarch_digest_catches_difference
           COMMAND ${_compare} -DPERTURB=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_digest.cmake)
  set_tests_properties(crossarch_digest_catches_difference PROPERTIES
                       PASS_REGULAR_EXPRESSION "DIGEST MISMATCH.*disagree")
  set_tests_properties(crossarch_digest_matches_host crossarch_digest_catches_difference PROPERTIES
                       LABELS "runtime;crossarch")
endif()
