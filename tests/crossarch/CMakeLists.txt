# Cross-architecture digest (see tests/test_crossarch_digest.cpp). Natively it only runs (and checks that it is
# repeatable). In an emulated cross build the same program is also built for the host (an ExternalProject of this
# source tree with the host compiler) and ctest compares the two digests bit for bit.
include(PaviseWarnings)

add_executable(test_crossarch_digest ${PROJECT_SOURCE_DIR}/tests/test_crossarch_digest.cpp)
target_link_libraries(test_crossarch_digest PRIVATE ${PAVISE_TOOL_RUNTIME} pavise::tables)  # tests/CMakeLists.txt
pavise_target_warnings(test_crossarch_digest)
pavise_sanitize(test_crossarch_digest)
if(CMAKE_CROSSCOMPILING)
  target_link_options(test_crossarch_digest PRIVATE -static)
endif()
add_test(NAME test_crossarch_digest COMMAND test_crossarch_digest)
set_tests_properties(test_crossarch_digest PROPERTIES LABELS "runtime;crossarch")

if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  # The host program: by default built here (below); or taken from a native build tree of this source that is
  # already there (quickstart.sh test passes its native stage's tree, which builds the same program with the same
  # build type and default table: the host runtime is then compiled once, not twice). The tree must be kept built.
  set(PAVISE_HOST_REFERENCE_DIR "" CACHE PATH
      "Native build tree of this source whose tests/crossarch/test_crossarch_digest is the reference (empty: build one)")
  if(PAVISE_HOST_REFERENCE_DIR)
    load_cache(${PAVISE_HOST_REFERENCE_DIR} READ_WITH_PREFIX _ref_ CMAKE_BUILD_TYPE PAVISE_DEFAULT_TABLE)
    if(NOT _ref_CMAKE_BUILD_TYPE STREQUAL CMAKE_BUILD_TYPE OR NOT _ref_PAVISE_DEFAULT_TABLE STREQUAL PAVISE_DEFAULT_TABLE)
      message(FATAL_ERROR "PAVISE_HOST_REFERENCE_DIR=${PAVISE_HOST_REFERENCE_DIR}: build type '${_ref_CMAKE_BUILD_TYPE}' "
                          "and default table '${_ref_PAVISE_DEFAULT_TABLE}' must be this build's ('${CMAKE_BUILD_TYPE}', "
                          "'${PAVISE_DEFAULT_TABLE}')")
    endif()
    set(_ref_exe ${PAVISE_HOST_REFERENCE_DIR}/tests/crossarch/test_crossarch_digest)
  else()
    include(ExternalProject)
    set(_ref_dir ${CMAKE_BINARY_DIR}/host-reference)
    set(_ref_exe ${_ref_dir}/tests/crossarch/test_crossarch_digest)
    set(_py)
    if(Python3_EXECUTABLE)
      set(_py -DPython3_EXECUTABLE=${Python3_EXECUTABLE})
    endif()
    # Same sources, build type and default table (the sub-build's own cached default could differ from the
    # target's), host compiler (no toolchain file is passed on). The digest reads only the default table: the other
    # tables are not compiled there.
    ExternalProject_Add(pavise_host_reference
      SOURCE_DIR ${PROJECT_SOURCE_DIR}
      BINARY_DIR ${_ref_dir}
      CMAKE_ARGS -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DPAVISE_DEFAULT_TABLE=${PAVISE_DEFAULT_TABLE}
                 -DPAVISE_TABLES=${PAVISE_DEFAULT_TABLE}
                 -DPAVISE_BUILD_TESTS=ON -DPAVISE_BUILD_HOST_TOOLS=OFF
                 -DPAVISE_BUILD_BENCHMARKS=OFF -DPAVISE_INSTALL=OFF -DPAVISE_ALLOC_TRAP=${PAVISE_ALLOC_TRAP} ${_py}
      BUILD_COMMAND ${CMAKE_COMMAND} --build ${_ref_dir} --target test_crossarch_digest
      BUILD_ALWAYS TRUE
      INSTALL_COMMAND ""
      BUILD_BYPRODUCTS ${_ref_exe})
    add_dependencies(test_crossarch_digest pavise_host_reference)
  endif()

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
                       LABELS "runtime;crossarch" COST 12)
endif()

# ---- no fused multiply-add in the runtime (aarch64): the reason the digest once differed (src/detail/fixed_order.hpp)
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64" AND CMAKE_OBJDUMP)
  add_test(NAME runtime_has_no_fma
           COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DINPUT=$<TARGET_FILE:pavise_runtime>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_fma.cmake)
  add_library(pavise_fma_probe OBJECT fma_probe.cpp)
  add_test(NAME runtime_fma_check_can_fail
           COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP} -DINPUT=$<TARGET_OBJECTS:pavise_fma_probe>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_fma.cmake)
  set_tests_properties(runtime_fma_check_can_fail PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(runtime_has_no_fma runtime_fma_check_can_fail PROPERTIES LABELS "runtime;crossarch")
endif()
