cmake_minimum_required(VERSION 3.20)

# The version lives in one header; CMake reads it from there.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/pavise/version.hpp" _pavise_version_line
     REGEX "^#define PAVISE_VERSION_STRING ")
string(REGEX REPLACE "^#define PAVISE_VERSION_STRING \"([0-9.]+)\".*" "\\1" PAVISE_VERSION "${_pavise_version_line}")

project(pavise VERSION ${PAVISE_VERSION} LANGUAGES CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/host_tools/cmake")
include(PaviseOptions)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for the clang-tidy test (tests/CMakeLists.txt)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Before any add_subdirectory: host tools and the firmware register tests (benchmark smoke runs, image checks).
if(PAVISE_BUILD_TESTS OR PAVISE_BUILD_FIRMWARE)
  enable_testing()
endif()

# The runtime: Eigen only, heap-free, no exceptions, no RTTI.
add_subdirectory(src)

if(PAVISE_BUILD_HOST_TOOLS)
  add_subdirectory(host_tools)
endif()

if(PAVISE_BUILD_FIRMWARE)
  add_subdirectory(host_tools/firmware)  # its image checks run under ctest even without PAVISE_BUILD_TESTS
elseif(PAVISE_BUILD_FIRMWARE_REFERENCE)
  add_subdirectory(host_tools/firmware/reference)  # the host program the firmware's emulated run compares with
endif()

if(PAVISE_BUILD_TESTS)
  add_subdirectory(tests)
endif()

include(PaviseInstall)
