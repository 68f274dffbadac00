# The host side of the emulated-firmware test: pavise_fw_batch generates the batch (batch_data.cpp, exact hexfloat
# literals); pavise_fw_reference compiles that file and prints the x86-64 digest the image's must equal. Built by the
# cortex-m7 preset as an ExternalProject of this source tree with the host compiler (host_tools/firmware/CMakeLists.txt,
# which compiles the same batch_data.cpp into the image), or directly with -DPAVISE_BUILD_FIRMWARE_REFERENCE=ON.
include(PaviseWarnings)
set(_fw ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The blocker's measurement streams come from the host's stereo sensor model: its one source file (it needs only the
# runtime's headers and the header-only hash.hpp), not the pavise_host library with its FCL/KDL dependencies.
set(_host_lib ${PROJECT_SOURCE_DIR}/host_tools/lib)
add_executable(pavise_fw_batch generate.cpp ${_host_lib}/stereo_sensor.cpp)
target_include_directories(pavise_fw_batch PRIVATE ${_fw} ${_host_lib})
target_link_libraries(pavise_fw_batch PRIVATE pavise::runtime pavise::tables)
pavise_target_warnings(pavise_fw_batch)

set(_batch ${CMAKE_CURRENT_BINARY_DIR}/batch_data.cpp)
add_custom_command(OUTPUT ${_batch} COMMAND pavise_fw_batch ${_batch} DEPENDS pavise_fw_batch
                   COMMENT "Generating the firmware batch")
add_executable(pavise_fw_reference reference.cpp ${_fw}/batch_run.cpp ${_batch})
target_include_directories(pavise_fw_reference PRIVATE ${_fw})
target_link_libraries(pavise_fw_reference PRIVATE pavise::runtime pavise::tables)
pavise_target_warnings(pavise_fw_reference)
