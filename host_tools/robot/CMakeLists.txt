# The robot model (pr2_shield.urdf, pr2_default.json) and the constants emitter that turns them into
# gen/pr2_constants.hpp. The emitter does not link the runtime, so regenerating never depends on the header it writes.
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(pavise_emit STATIC emit_constants.cpp)
target_include_directories(pavise_emit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The host's header-only hash (host_tools/lib/hash.hpp): the emitter includes that one header from lib/ and links
# nothing of pavise_host.
target_include_directories(pavise_emit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../lib)
target_link_libraries(pavise_emit PUBLIC urdfdom::urdfdom_model PRIVATE nlohmann_json::nlohmann_json)
pavise_target_warnings(pavise_emit)
pavise_sanitize(pavise_emit)

add_executable(pavise_emit_constants emit_constants_main.cpp)
target_link_libraries(pavise_emit_constants PRIVATE pavise_emit)
pavise_target_warnings(pavise_emit_constants)
pavise_sanitize(pavise_emit_constants)

set(PAVISE_ROBOT_URDF ${CMAKE_CURRENT_SOURCE_DIR}/pr2_shield.urdf CACHE INTERNAL "")
set(PAVISE_ROBOT_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/pr2_default.json CACHE INTERNAL "")

# Rewrites the committed header from the URDF and config (only if its content changes).
add_custom_target(regen_constants
  COMMAND pavise_emit_constants --urdf ${PAVISE_ROBOT_URDF} --config ${PAVISE_ROBOT_CONFIG}
          --out ${PROJECT_SOURCE_DIR}/gen/pr2_constants.hpp
  DEPENDS pavise_emit_constants
  COMMENT "Regenerating gen/pr2_constants.hpp from host_tools/robot/"
  VERBATIM)
