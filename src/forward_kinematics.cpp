// Forward kinematics of the PR2 right arm: the chain torso_lift_link -> shield_link from gen/pr2_constants.hpp.
// Every joint origin has rpy 0 (the emitter refuses anything else), so each step is "translate by the origin in the
// current frame, then rotate about one local axis", and the rotation update touches only two columns.
#include <pavise/kinematics.hpp>

#include <pavise/portable_math.hpp>
#include <pavise/robot.hpp>

#include "detail/arm_geometry.hpp"
#include "detail/fixed_order.hpp"

#include <cmath>
#include <cstddef>

namespace pavise {
namespace {

bool valid_joints(const JointVector& q) noexcept {
  for (int i = 0; i < kArmJoints; ++i)
    if (!(std::fabs(q(i)) <= robot::kMaxJointMagnitude)) return false;  // also rejects NaN
  return true;
}

// Walks the 7 joints from torso_lift_link. The frame after joint i is passed to `visit(i, rotation, position)`.
// Returns the wrist (r_wrist_roll_link) pose relative to `start`.
template <typename Visit>
void walk_chain(const JointVector& q, Mat3& r, Vec3& p, Visit&& visit) noexcept {
  for (int i = 0; i < kArmJoints; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const auto& o = pr2::kJointOrigins[k];
    p += detail::mul(r, Vec3(o[0], o[1], o[2]));
    double s = 0.0, c = 1.0;
    pm::sincos(q(i), &s, &c);
    detail::rotate_local(r, pr2::kJointAxes[k], c, s);
    visit(i, r, p);
  }
}

}  // namespace

const char* arm_frame_link(int frame) noexcept {
  if (frame >= 0 && frame < kArmJoints) return pr2::kJointChildLinks[static_cast<std::size_t>(frame)];
  if (frame == static_cast<int>(ArmFrame::kTool)) return pr2::kToolLink;
  if (frame == static_cast<int>(ArmFrame::kShield)) return pr2::kShieldLink;
  return "";
}

const char* arm_frame_aliases(int frame) noexcept {
  if (frame >= 0 && frame < kArmJoints) return pr2::kJointChildAliases[static_cast<std::size_t>(frame)];
  return "";
}

Pose torso_pose() noexcept {
  Pose t;
  t.position = detail::torso_origin();
  return t;
}

Status wrist_pose_in_torso(const JointVector& q, Pose* wrist_ptr) noexcept {
  if (wrist_ptr == nullptr) return Status::kInvalidInput;
  Pose& wrist = *wrist_ptr;
  if (!valid_joints(q)) return Status::kInvalidInput;
  Mat3 r = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  walk_chain(q, r, p, [](int, const Mat3&, const Vec3&) {});
  wrist.rotation = r;
  wrist.position = p;
  return Status::kOk;
}

Status shield_pose(const JointVector& q, Pose* shield_ptr) noexcept {
  if (shield_ptr == nullptr) return Status::kInvalidInput;
  Pose& shield = *shield_ptr;
  if (!valid_joints(q)) return Status::kInvalidInput;
  Mat3 r = Mat3::Identity();
  Vec3 p = detail::torso_origin();
  walk_chain(q, r, p, [](int, const Mat3&, const Vec3&) {});
  // Tool frame first, then the mount: the same two steps (and roundings) as arm_poses() and a URDF chain.
  shield.position =
      (p + detail::mul(r, detail::vec3(pr2::kWristToTool))) + detail::mul(r, detail::vec3(pr2::kShieldMountPosition));
  if constexpr (detail::mount_is_identity()) {
    shield.rotation = r;
  } else {
    shield.rotation = detail::mul(r, detail::mount_rotation());
  }
  return Status::kOk;
}

Status arm_poses(const JointVector& q, ArmPoses* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  ArmPoses& out = *out_ptr;
  if (!valid_joints(q)) return Status::kInvalidInput;
  Mat3 r = Mat3::Identity();
  Vec3 p = detail::torso_origin();
  walk_chain(q, r, p, [&out](int i, const Mat3& ri, const Vec3& pi) {
    out.frames[static_cast<std::size_t>(i)].rotation = ri;
    out.frames[static_cast<std::size_t>(i)].position = pi;
  });
  Pose& tool = out.frames[static_cast<std::size_t>(ArmFrame::kTool)];
  tool.rotation = r;
  tool.position = p + detail::mul(r, detail::vec3(pr2::kWristToTool));
  Pose& shield = out.frames[static_cast<std::size_t>(ArmFrame::kShield)];
  shield.position = tool.position + detail::mul(r, detail::vec3(pr2::kShieldMountPosition));
  shield.rotation = detail::mul(r, detail::mount_rotation());
  return Status::kOk;
}

}  // namespace pavise
