# All project options carry the PAVISE_ prefix.
option(PAVISE_BUILD_TESTS        "Build the unit and property tests" ON)
option(PAVISE_BUILD_HOST_TOOLS   "Build host_tools/ (CLI, generator, KDL/FCL/OMPL checks)" OFF)
option(PAVISE_BUILD_BENCHMARKS   "Build Google Benchmark harnesses (needs host tools)" OFF)
option(PAVISE_BUILD_FIRMWARE     "Build the bare-metal Cortex-M7 image (arm-none-eabi toolchain)" OFF)
option(PAVISE_ALLOC_TRAP         "Define EIGEN_RUNTIME_NO_MALLOC on the runtime so tests can trap Eigen allocations" ON)
option(PAVISE_SANITIZE           "Build the runtime and tests with ASan + UBSan" OFF)
option(PAVISE_INSTALL            "Generate install and export rules" ON)
set(PAVISE_TEST_SCALE "1" CACHE STRING "Multiplier for the size of the seeded randomized suites run by ctest")
