#pragma once
//! @file kinematics.hpp
//! Forward kinematics of the PR2 right arm carrying the shield. All poses are in base_footprint (x forward, y left,
//! z up) at the torso height pr2::kTorsoLift. Heap-free; every call is a fixed amount of work.

#include <pavise/status.hpp>
#include <pavise/types.hpp>

#include <array>
#include <cstdint>

namespace pavise {

//! The frames FK reports, in chain order. Each is the pose of a URDF link (see arm_frame_link()).
enum class ArmFrame : std::uint8_t {
  kShoulderPan = 0,   //!< r_shoulder_pan_link
  kShoulderLift = 1,  //!< r_shoulder_lift_link
  kUpperArmRoll = 2,  //!< r_upper_arm_roll_link (= r_upper_arm_link)
  kElbowFlex = 3,     //!< r_elbow_flex_link
  kForearmRoll = 4,   //!< r_forearm_roll_link (= r_forearm_link)
  kWristFlex = 5,     //!< r_wrist_flex_link (its origin is the wrist centre)
  kWristRoll = 6,     //!< r_wrist_roll_link (= r_gripper_palm_link)
  kTool = 7,          //!< r_gripper_tool_frame
  kShield = 8,        //!< shield_link: origin = disc centre, x axis = disc normal
};
inline constexpr int kArmFrames = 9;  //!< Number of ArmFrame values.

//! Poses of every ArmFrame, indexed by static_cast<int>(ArmFrame), in base_footprint.
struct ArmPoses {
  std::array<Pose, kArmFrames> frames{};
  const Pose& operator[](ArmFrame f) const noexcept { return frames[static_cast<std::size_t>(f)]; }
};

//! The URDF link name of a frame (the first of its rigid aliases), e.g. "r_elbow_flex_link"; "" if out of range.
const char* arm_frame_link(int frame) noexcept;
//! Other URDF links rigidly identical to the frame, comma-separated ("" if none), e.g. "r_upper_arm_link".
const char* arm_frame_aliases(int frame) noexcept;

//! torso_lift_link in base_footprint at pr2::kTorsoLift (a pure translation).
Pose torso_pose() noexcept;

//! Shield pose (centre, rotation; normal = rotation.col(0)) in base_footprint.
//! kInvalidInput if a joint is NaN/Inf or beyond robot::kMaxJointMagnitude. Limits are not checked (FK is defined
//! everywhere); use robot::within_soft_limits for that.
Status shield_pose(const JointVector& q, Pose* shield) noexcept;

//! Poses of all arm frames (for collision checking and replay); same contract as shield_pose().
Status arm_poses(const JointVector& q, ArmPoses* out) noexcept;

//! r_wrist_roll_link pose in torso_lift_link (the frame the analytic IK solves in); same contract as shield_pose().
Status wrist_pose_in_torso(const JointVector& q, Pose* wrist) noexcept;

//! The disc normal of a shield pose (unit) [-].
inline Vec3 shield_normal(const Pose& shield) noexcept { return shield.rotation.col(0); }

}  // namespace pavise
