#pragma once
// The motion-model emitter: turns the tables' collision world (host_tools/lib/collision_world.*: the URDF's padded
// primitives, the allowed-collision list) into gen/pr2_motion_model.hpp, the constant geometry the runtime motion
// check (src/motion_check.cpp) tests against. Host only; it links the collision world but never the runtime, so a
// stale or broken generated header can always be regenerated. See docs/collision.md, "Runtime motion check".
#include <string>

namespace pavise_host {

class CollisionWorld;

//! Inputs of the motion model.
struct MotionModelInputs {
  std::string urdf_path;          //!< empty = the repository's host_tools/robot/pr2_shield.urdf
  std::string acm_path;           //!< empty = host_tools/robot/allowed_collisions.json
  std::string robot_params_path;  //!< empty = host_tools/robot/pr2_default.json
  //! Inflation of every moving element beyond the primitive it encloses [m]: the continuous check's step is chosen
  //! so that this margin covers the motion between samples (docs/collision.md).
  double margin = 0.001;
};

//! The margin the committed header is generated with [m].
inline constexpr double kDefaultMotionMargin = 0.001;

//! The whole text of gen/pr2_motion_model.hpp. Deterministic: no timestamps, no absolute paths, numbers printed so
//! that they read back to the same double. Throws std::runtime_error when an input cannot be read, the committed
//! ACM does not belong to the URDF, or the model breaks an assumption of the runtime (more than 255 elements, ...).
std::string emit_motion_model(const MotionModelInputs& inputs);

//! The same from an already loaded world (its files are read for the input hashes).
std::string emit_motion_model(const CollisionWorld& world, const MotionModelInputs& inputs);

}  // namespace pavise_host
