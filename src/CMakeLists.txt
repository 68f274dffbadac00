include(PaviseWarnings)
include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR for the INSTALL_INTERFACE include paths below
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- pavise::headers: the public headers, the generated ones and the code-generation rules every user shares ----
# Generated headers are included as <pavise/gen/NAME.hpp>: the build copies gen/*.hpp into a build-tree include
# folder of that shape (reconfigured when one changes); the install puts them in include/pavise/gen.
set(PAVISE_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
file(GLOB _pavise_gen_headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/gen/*.hpp")
foreach(h ${_pavise_gen_headers})
  get_filename_component(_n ${h} NAME)
  configure_file(${h} ${PAVISE_GENERATED_INCLUDE_DIR}/pavise/gen/${_n} COPYONLY)
endforeach()

add_library(pavise_headers INTERFACE)
add_library(pavise::headers ALIAS pavise_headers)
set_target_properties(pavise_headers PROPERTIES EXPORT_NAME headers)
target_include_directories(pavise_headers
  INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
            $<BUILD_INTERFACE:${PAVISE_GENERATED_INCLUDE_DIR}>
            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pavise_headers INTERFACE Eigen3::Eigen)
target_compile_features(pavise_headers INTERFACE cxx_std_17)
# Same bits on every target: GCC contracts a*b+c into a fused multiply-add by default in C++ wherever the ISA has one
# (aarch64, Cortex-M7's fpv5, x86-64 with -mfma), and a fused result rounds once instead of twice. Branch decisions
# (hit or miss, root kept or dropped, goal chosen) that hinge on the last bit would then differ between the x86-64
# host and the target. On the interface, so inline code in the public headers rounds the same way in every
# translation unit. tests/test_crossarch_digest.cpp checks the outcome.
target_compile_options(pavise_headers INTERFACE -ffp-contract=off)
# Eigen must never size anything at run time; this also keeps it from pulling in iostream-based asserts.
target_compile_definitions(pavise_headers INTERFACE EIGEN_MPL2_ONLY)

# ---- pavise::runtime: the algorithm stages in this folder ------------------------------------------------------
# A glob keeps added stage files from needing CMake edits; CONFIGURE_DEPENDS re-globs on build.
file(GLOB PAVISE_RUNTIME_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.cpp")

# pavise_add_runtime(<target>): one build of the runtime sources with the runtime's rules (no exceptions, no RTTI).
function(pavise_add_runtime target)
  add_library(${target} STATIC ${PAVISE_RUNTIME_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC pavise_headers)
  pavise_target_warnings(${target})
  pavise_runtime_flags(${target})
  pavise_sanitize(${target})
endfunction()

# The release runtime: what is installed, what the host tools, benchmarks and firmware link, and what every figure
# in the README measures. No checks beyond the runtime's own statuses.
pavise_add_runtime(pavise_runtime)
add_library(pavise::runtime ALIAS pavise_runtime)
set_target_properties(pavise_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME pavise)

# The checked runtime, for tests only: the same sources with Eigen's allocation check armed. Eigen reports through
# eigen_assert, which NDEBUG silences; here it traps instead, so an Eigen allocation inside a NoHeapScope fails even
# before the malloc wrapper sees it. A forced include, because a function-like macro cannot be passed portably with -D.
if(PAVISE_BUILD_TESTS AND PAVISE_ALLOC_TRAP)
  set(_trap_cfg ${PROJECT_BINARY_DIR}/pavise_alloc_trap_config.h)
  file(WRITE ${_trap_cfg}.in "#pragma once\n#define EIGEN_RUNTIME_NO_MALLOC 1\n#define eigen_assert(x) ((x) ? (void)0 : __builtin_trap())\n")
  configure_file(${_trap_cfg}.in ${_trap_cfg} COPYONLY)
  pavise_add_runtime(pavise_runtime_checked)
  add_library(pavise::runtime_checked ALIAS pavise_runtime_checked)
  target_compile_options(pavise_runtime_checked PUBLIC "SHELL:-include ${_trap_cfg}")
  target_compile_definitions(pavise_runtime_checked PUBLIC PAVISE_CHECKED_BUILD=1)
endif()

# ---- pavise::tables: the generated tables in gen/ and their registry --------------------------------------------
# A target of its own, so the generator and the host tools link the algorithms without the tables they write (a
# schema change never needs stale tables deleted first). Constant data only: it needs the headers, not a runtime, so
# tests link it next to the checked runtime and everyone else next to the release one.
file(GLOB _pavise_table_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/gen/table_*.cpp")
set(_pavise_all_tables)
foreach(src ${_pavise_table_files})
  get_filename_component(_n ${src} NAME_WE)
  string(REGEX REPLACE "^table_" "" _n ${_n})
  list(APPEND _pavise_all_tables ${_n})
endforeach()
list(SORT _pavise_all_tables)
set(PAVISE_DEFAULT_TABLE "home_opt" CACHE STRING "The table pavise::default_table() returns (a gen/table_NAME.cpp)")
if(NOT PAVISE_DEFAULT_TABLE IN_LIST _pavise_all_tables)
  message(FATAL_ERROR "PAVISE_DEFAULT_TABLE=${PAVISE_DEFAULT_TABLE} names no table in gen/ (${_pavise_all_tables})")
endif()
# The tables compiled and registered: every one in gen/ unless a build lists fewer. Each is ~5 MB of source; the
# host-reference sub-builds (tests/crossarch, host_tools/firmware) and the cortex-m7 preset, whose programs use only
# default_table(), compile just the default one ("default" names it without repeating its name).
set(PAVISE_TABLES "" CACHE STRING
    "Tables to compile and register (a ;-list of gen/table_NAME.cpp names; \"default\": PAVISE_DEFAULT_TABLE; empty: all)")
if(PAVISE_TABLES STREQUAL "default")
  set(PAVISE_TABLE_NAMES ${PAVISE_DEFAULT_TABLE})
elseif(PAVISE_TABLES)
  set(PAVISE_TABLE_NAMES ${PAVISE_TABLES})
  list(SORT PAVISE_TABLE_NAMES)
  foreach(n ${PAVISE_TABLE_NAMES})
    if(NOT n IN_LIST _pavise_all_tables)
      message(FATAL_ERROR "PAVISE_TABLES: ${n} names no table in gen/ (${_pavise_all_tables})")
    endif()
  endforeach()
  if(NOT PAVISE_DEFAULT_TABLE IN_LIST PAVISE_TABLE_NAMES)
    message(FATAL_ERROR "PAVISE_TABLES (${PAVISE_TABLES}) leaves out PAVISE_DEFAULT_TABLE=${PAVISE_DEFAULT_TABLE}")
  endif()
else()
  set(PAVISE_TABLE_NAMES ${_pavise_all_tables})
endif()
set(PAVISE_TABLE_SOURCES)
foreach(n ${PAVISE_TABLE_NAMES})
  list(APPEND PAVISE_TABLE_SOURCES ${PROJECT_SOURCE_DIR}/gen/table_${n}.cpp)
endforeach()
# Direct goal states (gen/direct_<table>.cpp, docs/tables.md "Direct goal states"): extensions of the tables above.
# Those of the tables this build compiles.
file(GLOB _pavise_direct_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/gen/direct_*.cpp")
set(PAVISE_DIRECT_NAMES)
set(PAVISE_DIRECT_SOURCES)
foreach(src ${_pavise_direct_files})
  get_filename_component(_n ${src} NAME_WE)
  string(REGEX REPLACE "^direct_" "" _n ${_n})
  if(_n IN_LIST PAVISE_TABLE_NAMES)
    list(APPEND PAVISE_DIRECT_NAMES ${_n})
    list(APPEND PAVISE_DIRECT_SOURCES ${src})
  endif()
endforeach()
list(SORT PAVISE_DIRECT_NAMES)
set(PAVISE_DIRECT_DECLARATIONS "")
set(PAVISE_DIRECT_POINTERS "")
foreach(n ${PAVISE_DIRECT_NAMES})
  string(APPEND PAVISE_DIRECT_DECLARATIONS "extern const DirectGoals direct_${n};\n")
  string(APPEND PAVISE_DIRECT_POINTERS "    &tables::direct_${n},\n")
endforeach()
if(PAVISE_DIRECT_POINTERS STREQUAL "")
  set(PAVISE_DIRECT_POINTERS "    nullptr,\n")  # a zero-length array is ill-formed; find_direct_goals skips it
endif()
if(PAVISE_DEFAULT_TABLE IN_LIST PAVISE_DIRECT_NAMES)
  set(PAVISE_DEFAULT_DIRECT_DECLARATION "extern const DirectGoals direct_${PAVISE_DEFAULT_TABLE};")
  set(PAVISE_DEFAULT_DIRECT "&tables::direct_${PAVISE_DEFAULT_TABLE}")
else()
  set(PAVISE_DEFAULT_DIRECT_DECLARATION "")
  set(PAVISE_DEFAULT_DIRECT "nullptr")
endif()
# The registry and the default table, written from the list above (two files, so that an image that asks only for
# default_table() links only that table).
set(PAVISE_TABLE_DECLARATIONS "")
set(PAVISE_TABLE_POINTERS "")
foreach(n ${PAVISE_TABLE_NAMES})
  string(APPEND PAVISE_TABLE_DECLARATIONS "extern const Table ${n};\n")
  string(APPEND PAVISE_TABLE_POINTERS "    &tables::${n},\n")
endforeach()
set(_registry_dir ${PROJECT_BINARY_DIR}/generated/src)
configure_file(${PROJECT_SOURCE_DIR}/host_tools/cmake/table_registry.cpp.in ${_registry_dir}/table_registry.cpp @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/host_tools/cmake/table_default.cpp.in ${_registry_dir}/table_default.cpp @ONLY)
configure_file(${PROJECT_SOURCE_DIR}/host_tools/cmake/table_default_direct.cpp.in
               ${_registry_dir}/table_default_direct.cpp @ONLY)

add_library(pavise_tables STATIC ${PAVISE_TABLE_SOURCES} ${PAVISE_DIRECT_SOURCES} ${_registry_dir}/table_registry.cpp
            ${_registry_dir}/table_default.cpp ${_registry_dir}/table_default_direct.cpp)
add_library(pavise::tables ALIAS pavise_tables)
set_target_properties(pavise_tables PROPERTIES EXPORT_NAME tables OUTPUT_NAME pavise_tables)
target_link_libraries(pavise_tables PUBLIC pavise_headers)
pavise_target_warnings(pavise_tables)
pavise_runtime_flags(pavise_tables)
