# Bare-metal Cortex-M7 with the double-precision FPU (fpv5-d16), hard-float ABI, newlib + libstdc++ (nano specs).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(PAVISE_CM7_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${PAVISE_CM7_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${PAVISE_CM7_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
# newlib-nano, but no nosys stubs: the runtime needs no system calls, and a missing stub is a link error that points
# at whatever dragged one in (the firmware adds its own start-up code, see host_tools/firmware/).
set(CMAKE_EXE_LINKER_FLAGS_INIT "-specs=nano.specs -Wl,--gc-sections")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen is header-only: take Debian's host copy of the headers.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "")
