#pragma once
//! @file retiming.hpp
//! Time-optimal, synchronised joint motion from a moving state to a goal at rest, under per-joint velocity and
//! acceleration limits (second order: no jerk limit). Each joint gets the fastest profile of at most three
//! constant-acceleration phases; then every joint is re-timed to the slowest joint's duration so that all arrive
//! together (docs/trajectory.md, "Retiming from a moving state"). Heap-free; every loop bounded by a named constant.
//!
//! Footprint of RetimedTrajectory: kArmJoints * (kRetimePhases * 4 + 5) + 1 doubles + 1 byte (968 bytes).

#include <array>
#include <pavise/status.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>

namespace pavise {

//! Phases per joint: reach the cruise velocity (accelerating, or braking and reversing, in one constant-acceleration
//! phase), cruise, decelerate to rest. Unused phases have zero duration and zero acceleration.
inline constexpr int kRetimePhases = 3;
//! Smallest and largest accepted velocity and acceleration limit ([rad/s], [rad/s^2]); outside is kInvalidInput.
//! The range keeps every duration below ~5e6 s and every intermediate finite for |q| <= robot::kMaxJointMagnitude.
inline constexpr double kMinRetimeLimit = 1.0e-3;
inline constexpr double kMaxRetimeLimit = 1.0e3;
//! Largest accepted requested minimum duration [s]; longer is kInvalidInput.
inline constexpr double kMaxRetimeDuration = 1.0e4;

//! One constant-acceleration phase of one joint, valid from `begin` until the next phase's begin (the last phase:
//! until the trajectory's duration).
struct RetimePhase {
  double begin = 0.0;         //!< [s] start time, from the start of the trajectory
  double position = 0.0;      //!< [rad] position at begin
  double velocity = 0.0;      //!< [rad/s] velocity at begin
  double acceleration = 0.0;  //!< [rad/s^2] constant over the phase
};

//! A synchronised motion of the arm from (start position, start velocity) at t = 0 to `goal` at rest at
//! t = duration. Joint j follows phases[j][0..kRetimePhases) in order; every joint ends at the same time.
struct RetimedTrajectory {
  std::array<std::array<RetimePhase, kRetimePhases>, kArmJoints> phases{};  //!< per joint, in time order
  JointVector goal = JointVector::Zero();                                   //!< [rad] exactly as passed in
  JointVector minimum_duration = JointVector::Zero();  //!< [s] each joint's own time-optimal duration
  JointVector lowest = JointVector::Zero();            //!< [rad] smallest position each joint passes (up to rounding)
  JointVector highest = JointVector::Zero();           //!< [rad] largest position each joint passes (up to rounding)
  JointVector peak_speed = JointVector::Zero();        //!< [rad/s] largest |velocity| of each joint
  double duration = 0.0;                               //!< [s] common arrival time of every joint
  bool valid = false;                                  //!< true when made by a successful retime()
};

//! Each joint's time-optimal duration from (q0, v0) to goal at rest, and their maximum: the smallest duration at
//! which all joints can arrive together (for a goal at rest every longer duration is feasible too, see
//! docs/trajectory.md). Same input contract and statuses as retime(); `duration` is 0 on failure. [s]
Status minimum_retime_duration(const JointVector& q0, const JointVector& v0, const JointVector& goal,
                               const JointLimits& limits, double* duration) noexcept;

//! Retimes the arm from positions q0 [rad] and velocities v0 [rad/s] at t = 0 to `goal` [rad] at rest, every joint
//! arriving at out.duration = max(minimum_duration, the slowest joint's time optimum). minimum_duration = 0 gives
//! the time-optimal synchronised motion; a larger value makes every joint arrive at that later time (no joint waits:
//! each lowers its cruise velocity).
//! Goals are taken literally, joint by joint: continuous joints are NOT wrapped; pass robot::unwrap_toward(q0, goal)
//! for the short way round.
//! Contract (else kInvalidInput, out.valid = false): all values finite; |q0|, |goal| <= robot::kMaxJointMagnitude;
//! limits within [kMinRetimeLimit, kMaxRetimeLimit]; |v0_j| <= max_velocity_j (no tolerance: the limit is never
//! exceeded, so a start beyond it cannot be honoured); 0 <= minimum_duration <= kMaxRetimeDuration.
//! Guarantees on success: |velocity_j| <= max_velocity_j and |acceleration_j| <= max_acceleration_j at all times
//! (up to rounding), sample(t = 0) returns exactly (q0, v0), sample(t >= duration) exactly (goal, 0).
Status retime(const JointVector& q0, const JointVector& v0, const JointVector& goal, const JointLimits& limits,
              double minimum_duration, RetimedTrajectory* out) noexcept;

//! The time-optimal synchronised motion: retime(q0, v0, goal, limits, 0.0, out).
Status retime(const JointVector& q0, const JointVector& v0, const JointVector& goal, const JointLimits& limits,
              RetimedTrajectory* out) noexcept;

//! Samples a retimed trajectory at time t [s] after its start. t >= duration holds the goal at rest (position =
//! goal exactly, velocity and acceleration 0): the arm stays where it arrived. t < 0, non-finite t or a trajectory
//! that is not valid gives kInvalidInput and a zero sample.
Status sample(const RetimedTrajectory& trajectory, double t, TrajectorySample* out) noexcept;

}  // namespace pavise
