// The mirror map between the PR2's arms (mirror.hpp, docs/robot.md "The left arm"): negations only, so every mirrored
// result has the bits of the right arm's computation.
#include <pavise/mirror.hpp>

#include <pavise/robot.hpp>

#include "detail/fixed_order.hpp"
#include "detail/reflection.hpp"

#include <cmath>

namespace pavise {
namespace {

bool valid_arm(Arm arm) noexcept { return arm == Arm::kRight || arm == Arm::kLeft; }

bool bounded(double x, double limit) noexcept { return std::fabs(x) <= limit; }  // false for NaN

bool bounded3(const Vec3& v, double limit) noexcept {
  for (int i = 0; i < 3; ++i)  // bounded: 3 components
    if (!bounded(v(i), limit)) return false;
  return true;
}

using detail::reflected;  // vectors and rotations (detail/reflection.hpp)

Pose reflected(const Pose& p) noexcept {
  Pose out;
  out.position = reflected(p.position);
  out.rotation = reflected(p.rotation);
  return out;
}

JointVector reflected(const JointVector& q) noexcept {
  JointVector out = q;
  for (int j = 0; j < kArmJoints; ++j)  // bounded: kArmJoints
    if (mirror_negates_joint(j)) out(j) = -q(j);
  return out;
}

bool valid_rotation(const Mat3& r) noexcept {
  for (int i = 0; i < 3; ++i)    // bounded: 3 rows
    for (int j = 0; j < 3; ++j)  // bounded: 3 columns
      if (!std::isfinite(r(i, j))) return false;
  const Mat3 e = detail::transposed_mul(r, r) - Mat3::Identity();
  if (!(e.cwiseAbs().maxCoeff() <= kIkOrthonormalityTolerance)) return false;
  return r.determinant() > 0.0;
}

bool valid_joints(const JointVector& q) noexcept {
  for (int j = 0; j < kArmJoints; ++j)  // bounded: kArmJoints
    if (!bounded(q(j), robot::kMaxJointMagnitude)) return false;
  return true;
}

// Left limits from the right ones: for a negated joint [l, u] becomes [-u, -l].
JointVector limit_of(Arm arm, const std::array<double, kArmJoints>& lower, const std::array<double, kArmJoints>& upper,
                     bool want_lower) noexcept {
  JointVector out;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    const std::size_t k = static_cast<std::size_t>(j);
    if (arm == Arm::kLeft && mirror_negates_joint(j)) {
      out(j) = want_lower ? -upper[k] : -lower[k];
    } else {
      out(j) = want_lower ? lower[k] : upper[k];
    }
  }
  return out;
}

// The PR2 MoveIt configuration's left-arm limits (pr2_moveit_config joint_limits.yaml, l_* joints, URDF order);
// the right arm's come from gen/pr2_constants.hpp. They differ on the forearm roll, wrist flex and wrist roll.
constexpr std::array<double, kArmJoints> kLeftMoveItMaxVelocity = {1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.5};
constexpr std::array<double, kArmJoints> kLeftMoveItMaxAcceleration = {1.0, 1.0, 2.0, 2.0, 2.0, 2.0, 2.0};

}  // namespace

const char* arm_name(Arm arm) noexcept {
  switch (arm) {
    case Arm::kRight:
      return "right";
    case Arm::kLeft:
      return "left";
  }
  return "unknown";
}

Status mirror_vector(const Vec3& v, Vec3* out) noexcept {
  if (out == nullptr || !bounded3(v, kMirrorMaxMagnitude)) return Status::kInvalidInput;
  *out = reflected(v);
  return Status::kOk;
}

Status mirror_pose(const Pose& pose, Pose* out) noexcept {
  if (out == nullptr || !bounded3(pose.position, kMirrorMaxMagnitude) || !valid_rotation(pose.rotation)) {
    return Status::kInvalidInput;
  }
  *out = reflected(pose);
  return Status::kOk;
}

Status mirror_joints(const JointVector& q, JointVector* out) noexcept {
  if (out == nullptr || !valid_joints(q)) return Status::kInvalidInput;
  *out = reflected(q);
  return Status::kOk;
}

Status mirror_joint_rates(const JointVector& qd, JointVector* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  for (int j = 0; j < kArmJoints; ++j)  // bounded: kArmJoints
    if (!std::isfinite(qd(j))) return Status::kInvalidInput;
  *out = reflected(qd);
  return Status::kOk;
}

Status mirror_object(const ObjectState& object, ObjectState* out) noexcept {
  if (out == nullptr || !bounded3(object.position, kMirrorMaxMagnitude) ||
      !bounded3(object.velocity, kMirrorMaxMagnitude)) {
    return Status::kInvalidInput;
  }
  out->position = reflected(object.position);
  out->velocity = reflected(object.velocity);
  return Status::kOk;
}

Status mirror_trajectory(const Trajectory& in, Trajectory* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  for (std::size_t i = 0; i < in.waypoints.size(); ++i) {  // bounded: kMaxTrajectoryWaypoints
    if (!valid_joints(in.waypoints[i])) return Status::kInvalidInput;
  }
  for (std::size_t i = 0; i < in.velocity.size(); ++i) {  // bounded: kMaxTrajectoryWaypoints
    for (int j = 0; j < kArmJoints; ++j)                  // bounded: kArmJoints
      if (!std::isfinite(in.velocity[i](j))) return Status::kInvalidInput;
  }
  if (out != &in) *out = in;
  for (std::size_t i = 0; i < out->waypoints.size(); ++i) {  // bounded: kMaxTrajectoryWaypoints
    out->waypoints[i] = reflected(out->waypoints[i]);
  }
  for (std::size_t i = 0; i < out->velocity.size(); ++i) {  // bounded: kMaxTrajectoryWaypoints
    out->velocity[i] = reflected(out->velocity[i]);
  }
  return Status::kOk;
}

Status mirror_retimed(const RetimedTrajectory& in, RetimedTrajectory* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    const std::size_t k = static_cast<std::size_t>(j);
    if (!std::isfinite(in.goal(j)) || !std::isfinite(in.lowest(j)) || !std::isfinite(in.highest(j))) {
      return Status::kInvalidInput;
    }
    for (const RetimePhase& p : in.phases[k]) {  // bounded: kRetimePhases
      if (!std::isfinite(p.position) || !std::isfinite(p.velocity) || !std::isfinite(p.acceleration)) {
        return Status::kInvalidInput;
      }
    }
  }
  if (out != &in) *out = in;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    if (!mirror_negates_joint(j)) continue;
    const std::size_t k = static_cast<std::size_t>(j);
    for (RetimePhase& p : out->phases[k]) {  // bounded: kRetimePhases
      p.position = -p.position;
      p.velocity = -p.velocity;
      p.acceleration = -p.acceleration;
    }
    out->goal(j) = -out->goal(j);
    const double lo = out->lowest(j);
    out->lowest(j) = -out->highest(j);
    out->highest(j) = -lo;
  }
  return Status::kOk;
}

bool surface_is_symmetric(const SphericalCap& surface) noexcept {
  return surface.centre(1) == 0.0 && surface.axis(1) == 0.0;
}

Status mirror_landing(const LandingPrediction& landing, LandingPrediction* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  if (landing.has_landing &&
      (!bounded3(landing.point, kMirrorMaxMagnitude) || !bounded3(landing.velocity, kMirrorMaxMagnitude))) {
    return Status::kInvalidInput;
  }
  *out = landing;
  if (landing.has_landing) {
    out->point = reflected(landing.point);
    out->velocity = reflected(landing.velocity);
  }
  return Status::kOk;
}

JointVector soft_lower(Arm arm) noexcept { return limit_of(arm, pr2::kSoftLower, pr2::kSoftUpper, true); }
JointVector soft_upper(Arm arm) noexcept { return limit_of(arm, pr2::kSoftLower, pr2::kSoftUpper, false); }

bool within_soft_limits(Arm arm, const JointVector& q) noexcept {
  const JointVector lo = soft_lower(arm), hi = soft_upper(arm);
  for (int j = 0; j < kArmJoints; ++j)  // bounded: kArmJoints
    if (!(q(j) >= lo(j) && q(j) <= hi(j))) return false;
  return true;
}

JointVector moveit_max_velocity(Arm arm) noexcept {
  return arm == Arm::kLeft ? robot::to_joint_vector(kLeftMoveItMaxVelocity) : robot::moveit_max_velocity();
}

JointVector moveit_max_acceleration(Arm arm) noexcept {
  return arm == Arm::kLeft ? robot::to_joint_vector(kLeftMoveItMaxAcceleration) : robot::moveit_max_acceleration();
}

Status shield_pose(Arm arm, const JointVector& q, Pose* shield) noexcept {
  if (shield == nullptr || !valid_arm(arm)) return Status::kInvalidInput;
  if (arm == Arm::kRight) return shield_pose(q, shield);
  if (!valid_joints(q)) return Status::kInvalidInput;
  Pose right;
  const Status s = shield_pose(reflected(q), &right);
  if (s != Status::kOk) return s;
  *shield = reflected(right);
  return Status::kOk;
}

Status arm_poses(Arm arm, const JointVector& q, ArmPoses* out) noexcept {
  if (out == nullptr || !valid_arm(arm)) return Status::kInvalidInput;
  if (arm == Arm::kRight) return arm_poses(q, out);
  if (!valid_joints(q)) return Status::kInvalidInput;
  const Status s = arm_poses(reflected(q), out);
  if (s != Status::kOk) return s;
  for (int f = 0; f < kArmFrames; ++f) {  // bounded: kArmFrames
    Pose& p = out->frames[static_cast<std::size_t>(f)];
    p = reflected(p);
  }
  return Status::kOk;
}

Status wrist_pose_in_torso(Arm arm, const JointVector& q, Pose* wrist) noexcept {
  if (wrist == nullptr || !valid_arm(arm)) return Status::kInvalidInput;
  if (arm == Arm::kRight) return wrist_pose_in_torso(q, wrist);
  if (!valid_joints(q)) return Status::kInvalidInput;
  Pose right;
  const Status s = wrist_pose_in_torso(reflected(q), &right);
  if (s != Status::kOk) return s;
  *wrist = reflected(right);
  return Status::kOk;
}

Status solve_ik(Arm arm, const Pose& shield, double free_angle, IkSolutions* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  if (!valid_arm(arm)) {
    out->solutions.clear();
    out->selected = 0;
    return out->status = Status::kInvalidInput;
  }
  if (arm == Arm::kRight) return solve_ik(shield, free_angle, out);
  // solve_ik validates the mirrored pose and free angle exactly as it would the originals (negation keeps NaN,
  // magnitudes and orthonormality), so its statuses carry over.
  const Status s = solve_ik(reflected(shield), -free_angle, out);
  if (s != Status::kOk) return s;
  for (std::size_t i = 0; i < out->solutions.size(); ++i) {  // bounded: kMaxIkSolutions
    out->solutions[i] = reflected(out->solutions[i]);
  }
  return s;
}

Status ik_selected(Arm arm, const Pose& shield, double free_angle, JointVector* q) noexcept {
  if (q == nullptr) return Status::kInvalidInput;
  IkSolutions all;
  const Status s = solve_ik(arm, shield, free_angle, &all);
  if (s == Status::kOk) *q = all.solutions[all.selected];
  return s;
}

}  // namespace pavise
