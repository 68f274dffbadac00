include(PaviseWarnings)
include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR for the INSTALL_INTERFACE include paths below
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Sources are the algorithm stages in this folder plus the generated tables in gen/.
# A glob keeps stage files and regenerated tables from needing CMake edits; CONFIGURE_DEPENDS re-globs on build.
file(GLOB PAVISE_RUNTIME_SOURCES CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/src/*.cpp"
     "${PROJECT_SOURCE_DIR}/gen/*.cpp")

add_library(pavise_runtime STATIC ${PAVISE_RUNTIME_SOURCES})
add_library(pavise::runtime ALIAS pavise_runtime)
set_target_properties(pavise_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME pavise)

target_include_directories(pavise_runtime
  PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
          $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/gen>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pavise/gen>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pavise_runtime PUBLIC Eigen3::Eigen)
target_compile_features(pavise_runtime PUBLIC cxx_std_17)
pavise_target_warnings(pavise_runtime)
pavise_runtime_flags(pavise_runtime)
pavise_sanitize(pavise_runtime)
# Same bits on every target: GCC contracts a*b+c into a fused multiply-add by default in C++ wherever the ISA has one
# (aarch64, Cortex-M7's fpv5, x86-64 with -mfma), and a fused result rounds once instead of twice. Branch decisions
# (hit or miss, root kept or dropped, goal chosen) that hinge on the last bit would then differ between the x86-64
# host and the target. PUBLIC, so inline code in the public headers rounds the same way in every translation unit.
# tests/test_crossarch_digest.cpp checks the outcome.
target_compile_options(pavise_runtime PUBLIC -ffp-contract=off)
# Eigen must never size anything at run time; this also keeps it from pulling in iostream-based asserts.
target_compile_definitions(pavise_runtime PUBLIC EIGEN_MPL2_ONLY)
if(PAVISE_ALLOC_TRAP)
  # Lets a test turn any Eigen heap allocation into a failure (Eigen::internal::set_is_malloc_allowed). Eigen
  # reports through eigen_assert, which NDEBUG silences; in this build it traps instead, so an Eigen allocation
  # inside a NoHeapScope fails even before the malloc wrapper sees it. A forced include, because a function-like
  # macro cannot be passed portably with -D.
  set(_trap_cfg ${PROJECT_BINARY_DIR}/pavise_alloc_trap_config.h)
  file(WRITE ${_trap_cfg}.in "#pragma once\n#define EIGEN_RUNTIME_NO_MALLOC 1\n#define eigen_assert(x) ((x) ? (void)0 : __builtin_trap())\n")
  configure_file(${_trap_cfg}.in ${_trap_cfg} COPYONLY)
  target_compile_options(pavise_runtime PUBLIC "$<BUILD_INTERFACE:SHELL:-include ${_trap_cfg}>")
endif()
