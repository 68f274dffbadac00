#pragma once
//! @file robot.hpp
//! The PR2 right arm as the runtime sees it: joint limits, the assumed torso height and the shield, all taken from
//! gen/pr2_constants.hpp (emitted from host_tools/robot/pr2_shield.urdf; see docs/robot.md).

#include <pavise/types.hpp>

#include <pavise/gen/pr2_constants.hpp>

#include <cmath>
#include <cstddef>

namespace pavise {
namespace robot {

static_assert(pr2::kJoints == kArmJoints, "the generated model must have 7 arm joints");

inline constexpr double kPi = 3.14159265358979323846;        //!< [rad]
inline constexpr double kTwoPi = 6.28318530717958647692;     //!< [rad]
inline constexpr double kShieldRadius = pr2::kShieldRadius;  //!< Disc radius [m].
inline constexpr double kTorsoLift = pr2::kTorsoLift;        //!< torso_lift_joint value the runtime assumes [m].
//! Joint values beyond this magnitude are treated as invalid input (sin/cos lose all precision long before) [rad].
inline constexpr double kMaxJointMagnitude = 1000.0;

//! A per-joint constant array as a JointVector.
inline JointVector to_joint_vector(const std::array<double, kArmJoints>& a) noexcept {
  JointVector v;
  for (int i = 0; i < kArmJoints; ++i) v(i) = a[static_cast<std::size_t>(i)];
  return v;
}
inline JointVector soft_lower() noexcept { return to_joint_vector(pr2::kSoftLower); }          //!< [rad]
inline JointVector soft_upper() noexcept { return to_joint_vector(pr2::kSoftUpper); }          //!< [rad]
inline JointVector velocity_limit() noexcept { return to_joint_vector(pr2::kVelocityLimit); }  //!< URDF [rad/s]
inline JointVector moveit_max_velocity() noexcept { return to_joint_vector(pr2::kMoveItMaxVelocity); }  //!< [rad/s]
inline JointVector moveit_max_acceleration() noexcept {                                                 //!< [rad/s^2]
  return to_joint_vector(pr2::kMoveItMaxAcceleration);
}
inline bool is_continuous(int joint) noexcept { return pr2::kJointContinuous[static_cast<std::size_t>(joint)]; }

//! Maps an angle to [-pi, pi] (one 2*pi step; exact for inputs in [-3*pi, 3*pi]) [rad].
inline double wrap_once(double a) noexcept {
  if (a > kPi) return a - kTwoPi;
  if (a < -kPi) return a + kTwoPi;
  return a;
}

//! Signed difference a - b, taken modulo 2*pi for continuous joints [rad]. Inputs must be in [-pi, pi] for those.
inline double joint_difference(int joint, double a, double b) noexcept {
  const double d = a - b;
  return is_continuous(joint) ? wrap_once(d) : d;
}

//! `to` with each continuous joint moved by a whole number of turns so that it lies within pi of `from`: the
//! configuration a controller reaches from `from` by the short way. The generator verifies every segment of a
//! path with exactly this rule, and the planner builds executed paths with it. [rad]
inline JointVector unwrap_toward(const JointVector& from, const JointVector& to) noexcept {
  JointVector out = to;
  for (int i = 0; i < kArmJoints; ++i) {
    if (!is_continuous(i)) continue;
    const double d = to(i) - from(i);
    out(i) = from(i) + (d - kTwoPi * std::floor((d + kPi) / kTwoPi));
  }
  return out;
}

//! True if every joint is finite and within the soft limits (continuous joints: within [-pi, pi]).
inline bool within_soft_limits(const JointVector& q) noexcept {
  for (int i = 0; i < kArmJoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!(q(i) >= pr2::kSoftLower[k] && q(i) <= pr2::kSoftUpper[k])) return false;
  }
  return true;
}

}  // namespace robot
}  // namespace pavise
