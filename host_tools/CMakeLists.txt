# Host-side tools: the pavise CLI, the table generator and the URDF emitter. The only place where FCL, KDL, OMPL,
# nlohmann-json and CLI11 may appear. Never linked into the runtime.
include(PaviseWarnings)

find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Everything the CLI's subcommands share lives in pavise_host (a static library), so tests can link it too.
file(GLOB PAVISE_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
add_library(pavise_host STATIC ${PAVISE_HOST_SOURCES})
target_include_directories(pavise_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(pavise_host PUBLIC pavise::runtime nlohmann_json::nlohmann_json)
target_compile_definitions(pavise_host PUBLIC PAVISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pavise_target_warnings(pavise_host)
pavise_sanitize(pavise_host)

file(GLOB PAVISE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pavise ${PAVISE_CLI_SOURCES})
target_link_libraries(pavise PRIVATE pavise_host CLI11::CLI11)
pavise_target_warnings(pavise)
pavise_sanitize(pavise)

if(PAVISE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
