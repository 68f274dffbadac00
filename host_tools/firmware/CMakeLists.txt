# Bare-metal Cortex-M7 image (arm-none-eabi, fpv5-d16, hard float) that calls the public runtime API, plus the
# checks that it is heap-free and exception-free. Configured by the cortex-m7 preset; `ctest --preset cortex-m7`
# runs the checks.
include(PaviseWarnings)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Per-function stack usage (.su files next to the objects) for the runtime and the firmware; check_image.py
# reports the largest frame.
target_compile_options(pavise_runtime PRIVATE -fstack-usage)

set(PAVISE_FIRMWARE_LD ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld)

# pavise_firmware_image(<name> SOURCES ... [LINKER_SCRIPT <ld>] [DEFINES ...] [LINK_OPTIONS ...])
function(pavise_firmware_image name)
  cmake_parse_arguments(F "" "LINKER_SCRIPT" "SOURCES;DEFINES;LINK_OPTIONS" ${ARGN})
  if(NOT F_LINKER_SCRIPT)
    set(F_LINKER_SCRIPT ${PAVISE_FIRMWARE_LD})
  endif()
  add_executable(${name} ${F_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf"
                        LINK_DEPENDS "${F_LINKER_SCRIPT};${CMAKE_CURRENT_SOURCE_DIR}/pavise_sections.ld")
  target_link_libraries(${name} PRIVATE pavise::runtime pavise::tables)
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_compile_options(${name} PRIVATE -fstack-usage)
  pavise_target_warnings(${name})
  # Own start-up code (startup.cpp) instead of newlib's crt0; no nosys stubs, so a stray syscall fails to link.
  # -L: the scripts INCLUDE pavise_sections.ld from this directory.
  target_link_options(${name} PRIVATE -nostartfiles -L${CMAKE_CURRENT_SOURCE_DIR} -T${F_LINKER_SCRIPT}
                      -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map -Wl,--print-memory-usage ${F_LINK_OPTIONS})
endfunction()

pavise_firmware_image(pavise_firmware SOURCES main.cpp startup.cpp)

# The check's self-test: the same image plus a planted operator new (linked with newlib's nosys stubs so that
# the allocator it drags in links at all). Built with the default target so the WILL_FAIL test has an image.
pavise_firmware_image(pavise_firmware_planted SOURCES main.cpp startup.cpp planted_heap.cpp
                      DEFINES PAVISE_FIRMWARE_PLANTED_HEAP LINK_OPTIONS -specs=nosys.specs)
target_link_options(pavise_firmware_planted PRIVATE -Wl,--defsym=end=_ebss)

get_filename_component(_bin ${CMAKE_CXX_COMPILER} DIRECTORY)
find_program(PAVISE_ARM_NM NAMES arm-none-eabi-nm HINTS ${_bin} REQUIRED)
find_program(PAVISE_ARM_SIZE NAMES arm-none-eabi-size HINTS ${_bin} REQUIRED)

set(_check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_image.py
    --nm ${PAVISE_ARM_NM} --size ${PAVISE_ARM_SIZE} --stack-reserve 23552)  # = _stack_reserve, pavise_sections.ld
add_test(NAME firmware_image_check
         COMMAND ${_check} --image $<TARGET_FILE:pavise_firmware> --library $<TARGET_FILE:pavise_runtime>
                 --flash-budget 2097152 --ram-budget 32768
                 --su-dir ${PROJECT_BINARY_DIR}/src/CMakeFiles/pavise_runtime.dir
                 --su-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/pavise_firmware.dir)
add_test(NAME firmware_image_check_catches_planted_heap
         COMMAND ${_check} --image $<TARGET_FILE:pavise_firmware_planted> --quiet)
# Passes only if the check names the planted operator new: a crash or a missing image cannot pass it by accident.
set_tests_properties(firmware_image_check_catches_planted_heap PROPERTIES PASS_REGULAR_EXPRESSION "FORBIDDEN: _Znwj")
set_tests_properties(firmware_image_check firmware_image_check_catches_planted_heap PROPERTIES LABELS "firmware")

# ---- the emulated test image: QEMU mps2-an500 (Cortex-M7) -----------------------------------------------------
# The same runtime library, linked for the board QEMU models (qemu_an500.ld), runs a batch of §IV throws and stress
# states and prints, over semihosting, instruction counts (SysTick under -icount), the stack high-water mark of the
# whole call chain and a digest of every output bit. run_qemu_batch.py compares the digest with the x86-64 one
# computed in the same test by pavise_fw_reference, built here from this source tree with the host compiler.
# PAVISE_HOST_REFERENCE_DIR: a native build tree of this source with the same default table that builds the
# reference (preset native: PAVISE_BUILD_FIRMWARE_REFERENCE=ON) and is kept built; quickstart.sh test passes its native
# stage's tree, so that the host runtime is not compiled once more here. Empty: an ExternalProject builds it below.
# That tree is a Release build, this one MinSizeRel: the x86-64 digest does not depend on the optimisation level
# (the runtime is compiled with -ffp-contract=off and calls no libm function whose result could vary).
set(PAVISE_HOST_REFERENCE_DIR "" CACHE PATH
    "Native build tree of this source whose pavise_fw_reference and batch are the host side (empty: build one)")
if(PAVISE_HOST_REFERENCE_DIR)
  load_cache(${PAVISE_HOST_REFERENCE_DIR} READ_WITH_PREFIX _ref_ PAVISE_DEFAULT_TABLE PAVISE_BUILD_FIRMWARE_REFERENCE)
  if(NOT _ref_PAVISE_DEFAULT_TABLE STREQUAL PAVISE_DEFAULT_TABLE OR NOT _ref_PAVISE_BUILD_FIRMWARE_REFERENCE)
    message(FATAL_ERROR "PAVISE_HOST_REFERENCE_DIR=${PAVISE_HOST_REFERENCE_DIR}: needs default table "
                        "'${PAVISE_DEFAULT_TABLE}' (has '${_ref_PAVISE_DEFAULT_TABLE}') and "
                        "PAVISE_BUILD_FIRMWARE_REFERENCE=ON (has '${_ref_PAVISE_BUILD_FIRMWARE_REFERENCE}')")
  endif()
  set(_ref_exe ${PAVISE_HOST_REFERENCE_DIR}/host_tools/firmware/reference/pavise_fw_reference)
  # The batch, generated on the host and compiled into both the reference program and the image as exact hexfloat
  # literals, so both plan the same inputs bit for bit (generating it on the target would put newlib's sin/cos into
  # the inputs).
  set(_batch ${PAVISE_HOST_REFERENCE_DIR}/host_tools/firmware/reference/batch_data.cpp)
  set_source_files_properties(${_batch} PROPERTIES GENERATED TRUE)
else()
  include(ExternalProject)
  set(_ref_dir ${CMAKE_BINARY_DIR}/host-reference)
  set(_ref_exe ${_ref_dir}/host_tools/firmware/reference/pavise_fw_reference)
  # The batch, generated on the host and compiled into both the reference program and the image as exact hexfloat
  # literals, so both plan the same inputs bit for bit (generating it on the target would put newlib's sin/cos into
  # the inputs, and even the host's Eigen build mode into them).
  set(_batch ${_ref_dir}/host_tools/firmware/reference/batch_data.cpp)
  ExternalProject_Add(pavise_fw_host_reference
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${_ref_dir}
    # Same sources, build type and default table (a cached default of its own could differ from the image's after
    # the project's default changes), host compiler (no toolchain file is passed on), only what the reference needs
    # (of the tables, the default one: the batch and the reference use default_table() alone).
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DPAVISE_DEFAULT_TABLE=${PAVISE_DEFAULT_TABLE}
               -DPAVISE_TABLES=${PAVISE_DEFAULT_TABLE}
               -DPAVISE_BUILD_TESTS=OFF -DPAVISE_BUILD_HOST_TOOLS=OFF
               -DPAVISE_BUILD_BENCHMARKS=OFF -DPAVISE_BUILD_FIRMWARE=OFF -DPAVISE_BUILD_FIRMWARE_REFERENCE=ON
               -DPAVISE_INSTALL=OFF -DPAVISE_ALLOC_TRAP=OFF -DPython3_EXECUTABLE=${Python3_EXECUTABLE}
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${_ref_dir} --target pavise_fw_reference
    BUILD_ALWAYS TRUE
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${_ref_exe} ${_batch})
endif()
pavise_firmware_image(pavise_firmware_qemu SOURCES qemu_main.cpp startup.cpp batch_run.cpp ${_batch}
                      LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/qemu_an500.ld)
target_include_directories(pavise_firmware_qemu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET pavise_fw_host_reference)
  add_dependencies(pavise_firmware_qemu pavise_fw_host_reference)
endif()

find_program(PAVISE_QEMU_SYSTEM_ARM NAMES qemu-system-arm)
if(NOT PAVISE_QEMU_SYSTEM_ARM)
  set(PAVISE_QEMU_SYSTEM_ARM qemu-system-arm)  # the tests then fail, saying so (Debian package qemu-system-arm)
endif()
set(_script ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu_batch.py)
set(_image_args --qemu ${PAVISE_QEMU_SYSTEM_ARM} --image $<TARGET_FILE:pavise_firmware_qemu> --reference ${_ref_exe})
set(_out ${CMAKE_CURRENT_BINARY_DIR}/qemu_batch)
# One emulated run of the whole batch (and the x86-64 reference), saved; the checks below read it.
add_test(NAME firmware_qemu_run COMMAND ${_script} --out ${_out} --run ${_image_args})
set_tests_properties(firmware_qemu_run PROPERTIES FIXTURES_SETUP qemu_batch TIMEOUT 1200)
# The digest of every output bit equals x86-64's (on a mismatch: which values differ, by how many ulps).
add_test(NAME firmware_qemu_digest_matches_host COMMAND ${_script} --out ${_out} --check digest ${_image_args})
# It holds because the runtime uses no libm beyond sqrt (pavise::pm for the elementary functions) and writes its 3-D
# sums out in one order (src/detail/fixed_order.hpp): newlib, glibc and Eigen's SIMD or scalar code then agree.
# Instruction counts per call (the report: p50, max, counted worst case, 480 MHz) and the bar on plan_block.
add_test(NAME firmware_qemu_instructions_within_bar
         COMMAND ${_script} --out ${_out} --check instructions --max-plan-instructions 500000
                 --report ${_out}/instructions.md)
# The whole call chain's stack high-water mark within the reserve.
add_test(NAME firmware_qemu_stack_within_reserve COMMAND ${_script} --out ${_out} --check stack)
set_tests_properties(firmware_qemu_digest_matches_host firmware_qemu_instructions_within_bar
                     firmware_qemu_stack_within_reserve PROPERTIES FIXTURES_REQUIRED qemu_batch)
# Self-tests, each on one short section: a flipped bit must be reported, and so must a stack deeper than the reserve.
add_test(NAME firmware_qemu_catches_difference
         COMMAND ${_script} --out ${_out}_perturbed --run ${_image_args} --perturb --only validate --check digest)
set_tests_properties(firmware_qemu_catches_difference PROPERTIES PASS_REGULAR_EXPRESSION "DIGEST MISMATCH")
add_test(NAME firmware_qemu_catches_deep_stack
         COMMAND ${_script} --out ${_out}_deep --run ${_image_args} --stack-self-test --only validate --check stack)
set_tests_properties(firmware_qemu_catches_deep_stack PROPERTIES
                     PASS_REGULAR_EXPRESSION "STACK OVER RESERVE: self_test")
# The test image is as heap- and exception-free as the product.
add_test(NAME firmware_qemu_image_check COMMAND ${_check} --image $<TARGET_FILE:pavise_firmware_qemu> --quiet)
set_tests_properties(firmware_qemu_run firmware_qemu_digest_matches_host firmware_qemu_instructions_within_bar
                     firmware_qemu_stack_within_reserve firmware_qemu_catches_difference
                     firmware_qemu_catches_deep_stack firmware_qemu_image_check PROPERTIES LABELS "firmware;qemu")
