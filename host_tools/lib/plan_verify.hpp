#pragma once
// Independent verification of a plan (issue 6), not by the planner's own checks: the timed trajectory sampled
// densely is checked with FCL on the real geometry plus a small margin, against the joint position, velocity and
// acceleration limits and for continuity, and the object's parabola must cross the final shield disc. The same for a
// spliced motion (a replan): the current motion up to the splice, then the replan's transition, with position and
// velocity continuous at the splice, and the disc across the new object estimate's path. Host only.
#include <cstddef>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <string>
#include <vector>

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
  //! The velocity and acceleration limits checked: the profile the plan was timed with (default MoveIt), each arm's
  //! own; custom_limits for LimitProfile::kCustom (both arms).
  pavise::LimitProfile limit_profile = pavise::LimitProfile::kMoveIt;
  pavise::JointLimits custom_limits{pavise::robot::moveit_max_velocity(), pavise::robot::moveit_max_acceleration()};
  //! Splice continuity: the transition starts within this of the current motion's position [rad] (rounding only)
  //! and within limit_slack * max_velocity of its velocity.
  double splice_position_tolerance = 1e-12;
  //! The object must cross the disc plane within this distance of the shield centre [m] (the disc radius).
  double block_radius = pavise::robot::kShieldRadius;
};

//! What the verification found. `ok` is the conjunction of every check.
struct VerifyResult {
  bool ok = false;
  bool collision_free = false, within_limits = false, continuous = false, blocks = false;
  std::size_t samples = 0;  //!< trajectory samples checked with FCL
  //! Spliced motions: the largest |jump| of a joint's position [rad] and velocity [rad/s] at the splice.
  double splice_position_jump = 0.0, splice_velocity_jump = 0.0;
  double crossing = 0.0;       //!< distance from the shield centre where the object crosses the disc plane [m]
  double crossing_time = 0.0;  //!< [s]
  std::string failure;         //!< the first failed check, readable ("" when ok)
};

//! Either arm (Plan::arm, Replan::arm, CurrentMotion::arm): the limits are that arm's own (soft limits, MoveIt
//! velocity and acceleration limits), the block is checked with its shield. A left-arm configuration is checked with
//! FCL as its mirror image in `world`, the right-arm world: for a table that serves both arms that world holds the
//! left arm at the mirror image of the home, so the mirror image of a left motion in it is the left motion among
//! the right arm at home, up to the model's four asymmetric boxes (each 1 mm from its mirror image, docs/collision.md
//! "Mirror symmetry"), which the verification's 2.5 mm margin over the real geometry covers: a left motion verified
//! here clears the mesh bounds (the real geometry) by at least 1.5 mm.
//!
//! The limits verification checks for `arm` (VerifyOptions::limit_profile, custom_limits).
pavise::JointLimits verify_limits(const VerifyOptions& o, pavise::Arm arm);

//! The FCL world the verification uses (built once; constructing it parses the URDF).
CollisionWorldOptions verification_world_options(const VerifyOptions& o = {});
//! The same for the world a table was verified in (Table::other_arm: the left arm tucked, or at
//! Table::other_arm_joints with its shield).
CollisionWorldOptions verification_world_options(const pavise::Table& table, const VerifyOptions& o = {});
//! The world a table was made in (1 cm padding, the table's left arm), e.g. for baselines planning in it.
CollisionWorldOptions table_world_options(const pavise::Table& table);

//! Verifies one plan for the object state it was made for. A plan without a trajectory fails with a reason.
VerifyResult verify_plan(const CollisionWorld& world, const pavise::ObjectState& object, const pavise::Plan& plan,
                         const VerifyOptions& o = {});

//! Verifies a spliced motion: the arm follows `current` from its start until `elapsed` + replan.splice_time (the
//! splice), then replan.trajectory. `object` is the estimate the replan was made for, at `elapsed` on the current
//! motion's clock (the replan's "now"). Every check of verify_plan over both pieces (FCL every sample_step, limits,
//! no jumps inside a piece), position and velocity continuity at the splice, and the disc of the transition's final
//! configuration across the path of `object`. A replan without a plan fails with a reason.
VerifyResult verify_replan(const CollisionWorld& world, const pavise::ObjectState& object,
                           const pavise::CurrentMotion& current, double elapsed, const pavise::Replan& replan,
                           const VerifyOptions& o = {});

//! One piece of an executed motion chain: a plan or a transition, and the absolute time of its t = 0 [s].
struct ChainPiece {
  pavise::CurrentMotion motion{};
  double start = 0.0;
};

//! Verifies a whole executed chain (the closed loop's: a plan, then any number of transitions, each spliced in at its
//! start): piece k is followed from its start to the next piece's start (the last one to its end at rest), sampled
//! every sample_step with every check of verify_plan (FCL, joint position, velocity and acceleration limits, no jumps
//! within a piece), and position and velocity are continuous at every splice. Starts must be finite and ascending.
//! The block is not checked here (the closed loop scores it against the true object): `blocks` stays false and `ok`
//! is collision_free && within_limits && continuous. An empty chain fails with a reason.
VerifyResult verify_chain(const CollisionWorld& world, const std::vector<ChainPiece>& pieces,
                          const VerifyOptions& o = {});

}  // namespace pavise_host
