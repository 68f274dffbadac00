#pragma once
//! @file trajectory.hpp
//! Time parameterisation of a joint-space polyline within per-joint velocity and acceleration limits, without
//! stopping at interior waypoints: linear segments joined by constant-acceleration (parabolic) blends whose
//! deviation from each corner is bounded (docs/trajectory.md). Heap-free; every loop bounded by a named constant.
//!
//! Footprint of Trajectory: kMaxTrajectoryWaypoints * (7 + 7 + 5 doubles + 1 byte) + eight sizes (about 4.9 KiB).

#include <pavise/fixed_vector.hpp>
#include <pavise/status.hpp>
#include <pavise/types.hpp>

#include <cstddef>
#include <cstdint>

namespace pavise {

//! Most waypoints a trajectory holds: home, stored path, greedy chain (tables prove they fit).
inline constexpr std::size_t kMaxTrajectoryWaypoints = 32;
//! Local repair passes before the exact global rescale takes over (see time_path).
inline constexpr int kMaxTimingRepairPasses = 32;

//! Per-joint kinematic limits used for timing.
struct JointLimits {
  JointVector max_velocity;      //!< [rad/s], > 0
  JointVector max_acceleration;  //!< [rad/s^2], > 0
};

//! Options of the timing law.
struct TimingOptions {
  double max_deviation = 0.005;  //!< [rad] largest per-joint distance of a blend from the corner it cuts
};

//! How the motion passes an interior waypoint.
enum class Corner : std::uint8_t {
  kBlend = 0,  //!< one parabolic blend cuts the corner, within TimingOptions::max_deviation
  kStop = 1,   //!< decelerate to rest exactly at the waypoint, then accelerate out (no deviation)
};

//! A timed trajectory. Segment j (waypoint j to j+1) is cruised at constant velocity; around waypoint k the
//! velocity changes at constant acceleration during blend_in[k] before and blend_out[k] after the corner
//! (one shared blend of length blend_in[k] == blend_out[k] when corner[k] is kBlend). Waypoints 0 and n-1 are
//! always kStop: the motion starts at rest at waypoint 0 at t = 0 and ends at rest at waypoint n-1 at
//! t = duration. arrival[k] / departure[k] are the times at which the straight cruise lines of the adjacent
//! segments pass through waypoint k (equal for kBlend; a blend is centred there).
struct Trajectory {
  FixedVector<JointVector, kMaxTrajectoryWaypoints> waypoints;  //!< [rad]
  FixedVector<JointVector, kMaxTrajectoryWaypoints> velocity;   //!< [rad/s] cruise velocity of segment j
  FixedVector<double, kMaxTrajectoryWaypoints> segment_time;    //!< [s] departure[j] to arrival[j+1]
  FixedVector<double, kMaxTrajectoryWaypoints> blend_in;        //!< [s]
  FixedVector<double, kMaxTrajectoryWaypoints> blend_out;       //!< [s]
  FixedVector<double, kMaxTrajectoryWaypoints> arrival;         //!< [s]
  FixedVector<double, kMaxTrajectoryWaypoints> departure;       //!< [s]
  FixedVector<Corner, kMaxTrajectoryWaypoints> corner;
  double duration = 0.0;  //!< [s]
};

//! Joint state of a trajectory at one instant.
struct TrajectorySample {
  JointVector position = JointVector::Zero();      //!< [rad]
  JointVector velocity = JointVector::Zero();      //!< [rad/s]
  JointVector acceleration = JointVector::Zero();  //!< [rad/s^2]
};

//! Times the polyline waypoints[0..count): blends where a blend within the deviation bound is faster, stops
//! where it is not (the shortest of: all blends, stops only at sharp corners, stops everywhere; docs/trajectory.md).
//! Consecutive duplicates are dropped. Returns kInvalidInput for
//! non-finite waypoints or non-positive/non-finite limits or deviation, kCapacityExceeded if count exceeds
//! kMaxTrajectoryWaypoints. The result keeps every |velocity| <= max_velocity and |acceleration| <=
//! max_acceleration, per joint, at all times, and each blend within max_deviation of its corner.
Status time_path(const JointVector* waypoints, std::size_t count, const JointLimits& limits,
                 const TimingOptions& options, Trajectory* out) noexcept;

//! The baseline the timing law is compared with: stop at every waypoint (a trapezoidal, per-segment
//! synchronised profile per segment, every corner kStop). Same contract as time_path.
Status time_path_stop_and_go(const JointVector* waypoints, std::size_t count, const JointLimits& limits,
                             Trajectory* out) noexcept;

//! Samples a trajectory made by time_path at time t [s]; t outside [0, duration] gives kInvalidInput.
Status sample(const Trajectory& trajectory, double t, TrajectorySample* out) noexcept;

}  // namespace pavise
