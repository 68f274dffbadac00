# The host side of the emulated-firmware test: pavise_fw_batch generates the batch (batch_data.cpp, exact hexfloat
# literals); pavise_fw_reference compiles that file and prints the x86-64 digest the image's must equal. Built by the
# cortex-m7 preset as an ExternalProject of this source tree with the host compiler (host_tools/firmware/CMakeLists.txt,
# which compiles the same batch_data.cpp into the image), or directly with -DPAVISE_BUILD_FIRMWARE_REFERENCE=ON.
include(PaviseWarnings)
set(_fw ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_executable(pavise_fw_batch generate.cpp)
target_include_directories(pavise_fw_batch PRIVATE ${_fw})
target_link_libraries(pavise_fw_batch PRIVATE pavise::runtime pavise::tables)
pavise_target_warnings(pavise_fw_batch)

set(_batch ${CMAKE_CURRENT_BINARY_DIR}/batch_data.cpp)
add_custom_command(OUTPUT ${_batch} COMMAND pavise_fw_batch ${_batch} DEPENDS pavise_fw_batch
                   COMMENT "Generating the firmware batch")
add_executable(pavise_fw_reference reference.cpp ${_fw}/batch_run.cpp ${_batch})
target_include_directories(pavise_fw_reference PRIVATE ${_fw})
target_link_libraries(pavise_fw_reference PRIVATE pavise::runtime pavise::tables)
pavise_target_warnings(pavise_fw_reference)
