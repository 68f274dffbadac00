# Bare-metal Cortex-M7 image (arm-none-eabi, fpv5-d16, hard float) that calls the public runtime API, plus the
# checks that it is heap-free and exception-free. Configured by the cortex-m7 preset; `ctest --preset cortex-m7`
# runs the checks.
include(PaviseWarnings)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Per-function stack usage (.su files next to the objects) for the runtime and the firmware; check_image.py
# reports the largest frame.
target_compile_options(pavise_runtime PRIVATE -fstack-usage)

set(PAVISE_FIRMWARE_LD ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld)

# pavise_firmware_image(<name> SOURCES ... [DEFINES ...] [LINK_OPTIONS ...])
function(pavise_firmware_image name)
  cmake_parse_arguments(F "" "" "SOURCES;DEFINES;LINK_OPTIONS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${PAVISE_FIRMWARE_LD})
  target_link_libraries(${name} PRIVATE pavise::runtime pavise::tables)
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_compile_options(${name} PRIVATE -fstack-usage)
  pavise_target_warnings(${name})
  # Own start-up code (startup.cpp) instead of newlib's crt0; no nosys stubs, so a stray syscall fails to link.
  target_link_options(${name} PRIVATE -nostartfiles -T${PAVISE_FIRMWARE_LD}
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
    --nm ${PAVISE_ARM_NM} --size ${PAVISE_ARM_SIZE} --stack-reserve 24576)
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
