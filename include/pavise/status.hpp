#pragma once
//! @file status.hpp
//! How a runtime call ended. Every public runtime function returns a Status (or a result carrying one);
//! none throws, aborts or returns NaN for bad input. One convention across the API: inputs by value or const
//! reference first, outputs as pointers last; a null output pointer gives kInvalidInput.

#include <cstdint>

namespace pavise {

//! Outcome of a runtime call. Values are stable: they are part of the JSON output and of the firmware ABI.
//! Append new values at the end of their group; never renumber.
enum class Status : std::uint8_t {
  // --- success ---------------------------------------------------------------------------------------------------
  kOk = 0,  //!< The call did what it was asked.

  // --- misuse: the caller passed something the contract excludes -------------------------------------------------
  kInvalidInput = 10,    //!< NaN, Inf, or a value outside the documented range (see docs/status.md).
  kInvalidSurface = 11,  //!< The protective surface itself is malformed (radius <= 0, half-angle outside (0, pi]).
  kTableMismatch = 12,   //!< A table was built for a different schema or robot model.
  kNotReady = 13,        //!< An object was used before a successful setup (e.g. Planner::setup).

  // --- landing prediction ----------------------------------------------------------------------------------------
  kMissesSphere = 20,  //!< The parabola never enters the sphere for t > 0.
  kOutsideCap = 21,    //!< The parabola enters the sphere, but outside the cap's half-angle.
  kStartsInside = 22,  //!< The object starts inside the sphere (or on it, moving inward).

  // --- kinematics ------------------------------------------------------------------------------------------------
  kUnreachable = 30,         //!< No joint configuration reaches the pose (for this free angle).
  kOutsideJointLimits = 31,  //!< Solutions exist, but none lies within the soft joint limits.
  kDegenerate = 32,          //!< A kinematic singularity leaves the solution undetermined (e.g. wrist on the pan axis).

  // --- planning --------------------------------------------------------------------------------------------------
  kNotCovered = 40,           //!< No subregion of the table covers any goal candidate.
  kInCollision = 41,          //!< A configuration or motion collides with the robot's body (runtime motion check).
  kLate = 42,                 //!< A plan was found, but the shield arrives after the object does.
  kBudgetExhausted = 43,      //!< A named compile-time work bound was hit before the call finished.
  kCapacityExceeded = 44,     //!< A fixed-capacity output could not hold the result.
  kTableCorrupt = 45,         //!< A table's data contradicts its own proofs (a stored state without IK, a greedy
                              //!< walk that misses its attractor, an index out of range) or its CRC-32
                              //!< (check_table_integrity): altered flash, not physics.
  kNoSafeMotion = 46,         //!< Covered goals exist, but no transition to one stays within the joint limits and
                              //!< passes the motion check: keep the current motion.
  kLeftArmUnavailable = 47,   //!< The landing is on the left half, which only the left arm reaches, and the table
                              //!< serves the right arm only (its world keeps the left arm tucked: the paper's
                              //!< one-arm setting, docs/planner.md "Two arms"). Not a gap in the coverage.
  kMotionModelMismatch = 48,  //!< Replanning needs the runtime motion check, whose compiled model
                              //!< (gen/pr2_motion_model.hpp) represents two worlds: the other arm tucked, or at
                              //!< rest at the table's other_arm_joints with its shield. This table's world is
                              //!< neither, so no transition can be checked: keep the current motion. First plans
                              //!< from home are unaffected (their motions are the table's).

  // --- estimation ------------------------------------------------------------------------------------------------
  kRejectedByGate = 50,  //!< A measurement failed the filter's Mahalanobis gate: not used, the state is unchanged.
  kOutOfOrder = 51,      //!< A time not after the filter's last used measurement: not used, the state is unchanged.
  kNoTrack = 52,         //!< The filter has no state yet (fewer than two usable measurements since a (re)start).
  kTrackLost = 53,       //!< The track was dropped (consecutive rejections, a gap, an implausible initial pair);
                         //!< the measurement starts a new one.
  kGrazing = 54,         //!< The mean state lands but a nearby state misses: the landing uncertainty is undefined.
};

//! A short, constant English description of a status; never null. Unknown values give "unknown status".
const char* to_string(Status status) noexcept;

//! A stable snake_case identifier for a status (used as the JSON "status" field); never null.
const char* status_name(Status status) noexcept;

//! True for statuses that describe caller misuse rather than an outcome of the physics or the tables.
constexpr bool is_misuse(Status s) noexcept {
  return static_cast<std::uint8_t>(s) >= 10 && static_cast<std::uint8_t>(s) < 20;
}

}  // namespace pavise
