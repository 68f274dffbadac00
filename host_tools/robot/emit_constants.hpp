#pragma once
// The constants emitter: reads the project's PR2 URDF (geometry, limits, shield mount) and the robot config JSON
// (torso height, MoveIt trajectory limits, IK selection reference) and writes the C++ header gen/pr2_constants.hpp that
// the runtime kinematics compile against. Host only (urdfdom, nlohmann-json); it never links the runtime, so a stale or
// broken generated header can always be regenerated.
#include <cstdint>
#include <string>

namespace pavise_host {

//! The whole text of gen/pr2_constants.hpp for these inputs. Deterministic: no timestamps, no absolute paths.
//! Throws std::runtime_error when a file cannot be read or the URDF does not have the structure the runtime FK/IK
//! assumes (arm joint order and axes, identity origin rotations, lift/elbow/wrist offsets along x, ...).
std::string emit_pr2_constants(const std::string& urdf_path, const std::string& config_path);

//! Same, from the file contents (used by tests to feed deliberately broken models).
std::string emit_pr2_constants_from_text(const std::string& urdf_text, const std::string& config_text,
                                         const std::string& urdf_name, const std::string& config_name);

//! Writes `text` to `path` only if the file's content differs (keeps timestamps stable). Returns true if written.
bool write_if_changed(const std::string& path, const std::string& text);

//! Reads a whole file; throws std::runtime_error if it cannot.
std::string read_file_text(const std::string& path);

}  // namespace pavise_host
