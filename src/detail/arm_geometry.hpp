#pragma once
//! @file arm_geometry.hpp
//! Private helpers shared by forward_kinematics.cpp and ik_analytic.cpp: the generated constants as Eigen values and
//! the elementary-rotation products the PR2 chain reduces to (every joint origin has rpy 0, axes are x, y or z).

#include <pavise/robot.hpp>
#include <pavise/types.hpp>

#include <pavise/gen/pr2_constants.hpp>

#include <cmath>
#include <cstddef>

namespace pavise {
namespace detail {

inline Vec3 vec3(const std::array<double, 3>& a) noexcept { return Vec3(a[0], a[1], a[2]); }

//! torso_lift_link origin in base_footprint [m]. The sum is written out in one fixed order (base, origin, lift) so it
//! rounds the same way as the chain product KDL evaluates.
inline Vec3 torso_origin() noexcept {
  return Vec3(pr2::kBaseLinkInFootprint[0] + pr2::kTorsoLiftOrigin[0],
              pr2::kBaseLinkInFootprint[1] + pr2::kTorsoLiftOrigin[1],
              pr2::kBaseLinkInFootprint[2] + (pr2::kTorsoLiftOrigin[2] + pr2::kTorsoLift));
}

//! Shield mount rotation (shield_link in r_gripper_tool_frame).
inline Mat3 mount_rotation() noexcept {
  Mat3 r;
  r << pr2::kShieldMountRotation[0], pr2::kShieldMountRotation[1], pr2::kShieldMountRotation[2],
      pr2::kShieldMountRotation[3], pr2::kShieldMountRotation[4], pr2::kShieldMountRotation[5],
      pr2::kShieldMountRotation[6], pr2::kShieldMountRotation[7], pr2::kShieldMountRotation[8];
  return r;
}

//! True when the mount has no rotation: the wrist and shield frames are then parallel and a product is skipped.
inline constexpr bool mount_is_identity() noexcept {
  return pr2::kShieldMountRotation[0] == 1.0 && pr2::kShieldMountRotation[1] == 0.0 &&
         pr2::kShieldMountRotation[2] == 0.0 && pr2::kShieldMountRotation[3] == 0.0 &&
         pr2::kShieldMountRotation[4] == 1.0 && pr2::kShieldMountRotation[5] == 0.0 &&
         pr2::kShieldMountRotation[6] == 0.0 && pr2::kShieldMountRotation[7] == 0.0 &&
         pr2::kShieldMountRotation[8] == 1.0;
}

//! shield_link origin in the wrist (r_wrist_roll_link) frame [m]: tool offset, then the mount (tool frame rotation
//! is the identity, checked by the emitter).
inline Vec3 wrist_to_shield() noexcept {
  return Vec3(pr2::kWristToTool[0] + pr2::kShieldMountPosition[0], pr2::kWristToTool[1] + pr2::kShieldMountPosition[1],
              pr2::kWristToTool[2] + pr2::kShieldMountPosition[2]);
}

//! r = r * R_axis(angle) given c = cos, s = sin, for axis 0 (x), 1 (y), 2 (z): only two columns change.
inline void rotate_local(Mat3& r, int axis, double c, double s) noexcept {
  // Rx: col1' = c col1 + s col2, col2' = -s col1 + c col2; Ry: col0' = c col0 - s col2, col2' = s col0 + c col2;
  // Rz: col0' = c col0 + s col1, col1' = -s col0 + c col1.
  const int a = axis == 0 ? 1 : (axis == 1 ? 2 : 0);  // the column that picks up +s times the other
  const int b = axis == 0 ? 2 : (axis == 1 ? 0 : 1);
  const Vec3 ca = r.col(a);
  const Vec3 cb = r.col(b);
  r.col(a) = c * ca + s * cb;
  r.col(b) = c * cb - s * ca;
}

}  // namespace detail
}  // namespace pavise
