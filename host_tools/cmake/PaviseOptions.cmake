# All project options carry the PAVISE_ prefix.
option(PAVISE_BUILD_TESTS        "Build the unit and property tests" ON)
option(PAVISE_BUILD_HOST_TOOLS   "Build host_tools/ (CLI, generator, KDL/FCL/OMPL checks)" OFF)
option(PAVISE_BUILD_BENCHMARKS   "Build Google Benchmark harnesses (needs host tools)" OFF)
option(PAVISE_BUILD_FIRMWARE     "Build the bare-metal Cortex-M7 image (arm-none-eabi toolchain)" OFF)
option(PAVISE_BUILD_FIRMWARE_REFERENCE "Build only the host program the emulated firmware image is compared with" OFF)
option(PAVISE_ALLOC_TRAP         "Define EIGEN_RUNTIME_NO_MALLOC on the runtime so tests can trap Eigen allocations" ON)
option(PAVISE_SANITIZE           "Build the runtime and tests with ASan + UBSan" OFF)
option(PAVISE_INSTALL            "Generate install and export rules" ON)
set(PAVISE_TEST_SCALE "1" CACHE STRING "Multiplier for the size of the seeded randomized suites run by ctest")
option(PAVISE_WERROR             "Treat warnings as errors (the supported GCC builds); off for the clang fuzz build" ON)
option(PAVISE_BUILD_FUZZERS      "Build the libFuzzer targets (clang) under tests/fuzz" OFF)
# Unity build of the host tools' libraries (pavise_host, pavise_collision; batches of 8 files compiled as one): the
# heavy headers (Eigen, nlohmann-json, FCL) and the templates they instantiate are compiled once per batch instead of
# once per file (8 of pavise_host's files: 22 s of CPU instead of 39 s). Never the runtime, tests or benchmarks.
# quickstart.sh test turns it on (a one-shot build); off by default, so that an edit recompiles one file, not a batch.
option(PAVISE_UNITY_HOST_TOOLS  "Compile the host libraries as unity batches (faster one-shot builds)" OFF)
