# Host-side tools: the pavise CLI, the table generator and the URDF emitter. The only place where FCL, KDL, OMPL,
# nlohmann-json and CLI11 may appear. Never linked into the runtime.
include(PaviseWarnings)

find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Collision world (lib/collision_world.cpp): FCL primitives from the URDF (urdfdom).
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
# Home -> attractor paths and the online baseline (lib/home_planner.cpp): OMPL 1.5 (Debian, config in /usr/share/ompl/cmake).
find_package(ompl REQUIRED)
# KDL's numeric IK, the goal-generation baseline of the evaluation (lib/kdl_ik.cpp). Debian's kdl_parser package
# runs ament's Python helpers: configure with -DPython3_EXECUTABLE=/usr/bin/python3 (the presets do).
find_package(orocos_kdl REQUIRED)
find_package(kdl_parser REQUIRED)
# The generator's CRC-32 of each table (lib/table_serialise.cpp), independent of the runtime's own.
find_package(ZLIB REQUIRED)

# The robot model and the constants emitter (pavise_emit, pavise_emit_constants, target regen_constants).
add_subdirectory(robot)

# The collision world alone (FCL, urdfdom, JSON; no runtime), so that the motion-model emitter below never depends on
# the header it writes.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(pavise_collision STATIC lib/collision_world.cpp lib/collision_world_load.cpp)
target_include_directories(pavise_collision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_compile_definitions(pavise_collision PUBLIC PAVISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pavise_collision PUBLIC Eigen3::Eigen fcl urdfdom::urdfdom_model PRIVATE nlohmann_json::nlohmann_json)
pavise_target_warnings(pavise_collision)
pavise_sanitize(pavise_collision)

# The runtime motion check's geometry (gen/pr2_motion_model.hpp) from the collision world (docs/collision.md).
add_library(pavise_emit_motion STATIC robot/emit_motion_model.cpp)
target_include_directories(pavise_emit_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/robot)
target_link_libraries(pavise_emit_motion PUBLIC pavise_collision pavise_emit)
pavise_target_warnings(pavise_emit_motion)
pavise_sanitize(pavise_emit_motion)
add_executable(pavise_emit_motion_model robot/emit_motion_model_main.cpp)
target_link_libraries(pavise_emit_motion_model PRIVATE pavise_emit_motion)
pavise_target_warnings(pavise_emit_motion_model)
pavise_sanitize(pavise_emit_motion_model)
# Rewrites the committed header from the URDF, the ACM and the robot parameters (only if its content changes).
add_custom_target(regen_motion_model
  COMMAND pavise_emit_motion_model --out ${PROJECT_SOURCE_DIR}/gen/pr2_motion_model.hpp
  DEPENDS pavise_emit_motion_model
  COMMENT "Regenerating gen/pr2_motion_model.hpp from host_tools/robot/"
  VERBATIM)

# Everything the CLI's subcommands share lives in pavise_host (a static library), so tests can link it too.
file(GLOB PAVISE_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.cpp)
list(REMOVE_ITEM PAVISE_HOST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/lib/collision_world.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/lib/collision_world_load.cpp)
add_library(pavise_host STATIC ${PAVISE_HOST_SOURCES})
target_include_directories(pavise_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(pavise_host PUBLIC pavise::runtime nlohmann_json::nlohmann_json pavise_collision pavise_emit_motion)
target_link_libraries(pavise_host PUBLIC pavise_emit)
target_link_libraries(pavise_host PRIVATE ZLIB::ZLIB)
target_compile_definitions(pavise_host PUBLIC PAVISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pavise_host PUBLIC fcl urdfdom::urdfdom_model)
target_include_directories(pavise_host SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(pavise_host PUBLIC ${OMPL_LIBRARIES})
target_include_directories(pavise_host SYSTEM PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(pavise_host PUBLIC ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES})
pavise_target_warnings(pavise_host)
pavise_sanitize(pavise_host)

# The CLI's main, its registry and the subcommands the generator below shares with it, compiled once for both.
set(_cli_shared ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/commands.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_generate.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_derive_acm.cpp)
add_library(pavise_cli_shared OBJECT ${_cli_shared})
target_link_libraries(pavise_cli_shared PUBLIC pavise_host CLI11::CLI11)
pavise_target_warnings(pavise_cli_shared)
pavise_sanitize(pavise_cli_shared)

file(GLOB PAVISE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM PAVISE_CLI_SOURCES ${_cli_shared})
add_executable(pavise ${PAVISE_CLI_SOURCES} $<TARGET_OBJECTS:pavise_cli_shared>)
target_link_libraries(pavise PRIVATE pavise_host pavise::tables CLI11::CLI11)
pavise_target_warnings(pavise)
pavise_sanitize(pavise)
# PAVISE_UNITY_HOST_TOOLS (host_tools/cmake/PaviseOptions.cmake): the host libraries in unity batches. Not the CLI:
# each subcommand's file registers itself through a file-local `registered` of the same name. Nor the three files
# that call the table registry (pavise::tables): pavise_generate links pavise_host without it, and a batch holding
# one of them would bring the registry's symbols into every program that needs any file of that batch.
if(PAVISE_UNITY_HOST_TOOLS)
  set_target_properties(pavise_collision pavise_host PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  set_source_files_properties(lib/closed_loop.cpp lib/evaluation.cpp lib/replay_export.cpp
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
# Rewrites host_tools/robot/allowed_collisions.json after a URDF change (docs/collision.md).
add_custom_target(regen_acm COMMAND pavise_generate derive-acm WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} VERBATIM)

if(PAVISE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The generator alone (and the allowed-collision list's derivation): it does not link pavise::tables, so it builds
# even when the committed tables no longer compile (after a schema or URDF change). `regen` rebuilds every table
# with it.
add_executable(pavise_generate $<TARGET_OBJECTS:pavise_cli_shared>)
target_link_libraries(pavise_generate PRIVATE pavise_host CLI11::CLI11)
pavise_target_warnings(pavise_generate)
pavise_sanitize(pavise_generate)
file(GLOB PAVISE_TABLE_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/host_tools/tables/home_*.json)
set(_regen_commands)
foreach(cfg ${PAVISE_TABLE_CONFIGS})
  file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR} ${cfg})
  list(APPEND _regen_commands COMMAND pavise_generate generate --config ${_rel} --out gen)
endforeach()
# The host-side tables (docs/tables.md, "Table files"): the wrist reading of the paper's homes with pavise's and with
# the paper's heuristic. Not part of `regen` (each takes minutes) and nothing compiles them.
file(GLOB PAVISE_HOST_TABLE_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/host_tools/tables/wrist_*.json
     ${PROJECT_SOURCE_DIR}/host_tools/tables/paper_*.json)
set(_regen_host_commands)
foreach(cfg ${PAVISE_HOST_TABLE_CONFIGS})
  file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR} ${cfg})
  list(APPEND _regen_host_commands COMMAND pavise_generate generate --config ${_rel} --out gen)
endforeach()
add_custom_target(regen_host_tables ${_regen_host_commands} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL
                  VERBATIM)
add_custom_target(regen ${_regen_commands}
  COMMAND pavise_generate generate --config host_tools/tables/patch.json --out gen/regression
  COMMAND pavise_generate generate --config host_tools/tables/patch_joint.json --out gen/regression
  COMMAND pavise_generate generate --config host_tools/tables/patch_mirror.json --out gen/regression
  COMMAND pavise_generate generate --config host_tools/tables/patch_left.json --out gen/regression
  COMMAND pavise_generate generate --config host_tools/tables/patch_direct.json --out gen/regression
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} USES_TERMINAL VERBATIM)
