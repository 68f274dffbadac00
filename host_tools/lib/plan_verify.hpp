#pragma once
// Independent verification of a plan (issue 6), not by the planner's own checks: the timed trajectory sampled
// densely is checked with FCL on the real geometry plus a small margin, against the joint position, velocity and
// acceleration limits and for continuity, and the object's parabola must cross the final shield disc. Host only.
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>

#include <cstddef>
#include <string>

#include "collision_world.hpp"

namespace pavise_host {

struct VerifyOptions {
  //! Time between trajectory samples [s]. At <= 1.5 rad/s no joint moves more than 3 mrad between samples.
  double sample_step = 0.002;
  //! Collision padding of the verification world [m]: the URDF's 1 cm padding minus 7.5 mm, i.e. the real
  //! geometry with 2.5 mm to spare (the planner's tables were made with the full 1 cm).
  double padding = -0.0075;
  //! Relative slack on the velocity and acceleration limits (rounding only).
  double limit_slack = 1e-9;
  //! The object must cross the disc plane within this distance of the shield centre [m] (the disc radius).
  double block_radius = pavise::robot::kShieldRadius;
};

//! What the verification found. `ok` is the conjunction of every check.
struct VerifyResult {
  bool ok = false;
  bool collision_free = false, within_limits = false, continuous = false, blocks = false;
  std::size_t samples = 0;      //!< trajectory samples checked with FCL
  double crossing = 0.0;        //!< distance from the shield centre where the object crosses the disc plane [m]
  double crossing_time = 0.0;   //!< [s]
  std::string failure;          //!< the first failed check, readable ("" when ok)
};

//! The FCL world the verification uses (built once; constructing it parses the URDF).
CollisionWorldOptions verification_world_options(const VerifyOptions& o = {});

//! Verifies one plan for the object state it was made for. A plan without a trajectory fails with a reason.
VerifyResult verify_plan(const CollisionWorld& world, const pavise::ObjectState& object, const pavise::Plan& plan,
                         const VerifyOptions& o = {});

}  // namespace pavise_host
