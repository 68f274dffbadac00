#pragma once
//! @file mirror.hpp
//! The PR2's two arms are mirror images through the x-z plane of base_footprint (y -> -y): the left shoulder pan
//! sits at y = +0.188 m where the right one sits at -0.188 m, every other joint origin lies on the link's x axis,
//! and the axes are the same. Conjugating the right arm's chain by the reflection S = diag(1, -1, 1) therefore
//! gives the left arm's chain with the joints about x or z negated (shoulder pan, upper-arm roll, forearm roll,
//! wrist roll) and the joints about y unchanged (docs/robot.md, "The left arm"). This header is that map and the
//! left arm's FK and IK through it: the left arm has no constants, no tables and no solver of its own.
//!
//! Every map here is exact (it negates components, which rounds nothing) and is its own inverse, so a mirrored
//! result has the same bits as the right arm's computation, on every target. Heap-free; fixed work per call.
//!
//! Frames: a point p maps to S p, a direction likewise, a rotation R (columns = local axes) to S R S so that it
//! stays proper (det +1): the mirrored frame's x and z axes are the reflected ones, its y axis is the reflection of
//! y negated, which is what the URDF's left links use. The left arm's shield mount is the mirror image of the right
//! one's (the default mount, 0.04 m along the tool x axis, is its own mirror image).

#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/retiming.hpp>
#include <pavise/status.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>

#include <pavise/gen/pr2_constants.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

namespace pavise {

//! Which arm carries the shield. Values are stable (JSON, firmware ABI).
enum class Arm : std::uint8_t {
  kRight = 0,  //!< the arm the tables are generated for
  kLeft = 1,   //!< served through the mirror map from the right arm's table
};

//! "right" or "left" (the JSON "arm" field); "unknown" for any other value. Never null.
const char* arm_name(Arm arm) noexcept;

//! The mirror image of joint i negates its angle iff its axis lies in the mirror plane (x or z): a rotation by q
//! about such an axis a reflects to a rotation by -q about S a = a; about y it reflects to -q about -y, i.e. q.
constexpr bool mirror_negates_joint(int joint) noexcept {
  return joint >= 0 && joint < kArmJoints && pr2::kJointAxes[static_cast<std::size_t>(joint)] != 1;
}
static_assert(pr2::kJointAxes[0] == 2 && pr2::kJointAxes[1] == 1 && pr2::kJointAxes[2] == 0 &&
                  pr2::kJointAxes[3] == 1 && pr2::kJointAxes[4] == 0 && pr2::kJointAxes[5] == 1 &&
                  pr2::kJointAxes[6] == 0,
              "the mirror map assumes the PR2 axes z, y, x, y, x, y, x (docs/robot.md)");
static_assert(pr2::kJointOrigins[0][0] == 0.0 && pr2::kJointOrigins[0][2] == 0.0 && pr2::kJointOrigins[1][1] == 0.0 &&
                  pr2::kJointOrigins[3][1] == 0.0 && pr2::kJointOrigins[5][1] == 0.0 && pr2::kWristToTool[1] == 0.0,
              "the mirror map assumes only the shoulder pan origin leaves the x axis (docs/robot.md)");
static_assert(pr2::kTorsoLiftOrigin[1] == 0.0 && pr2::kBaseLinkInFootprint[1] == 0.0,
              "torso_lift_link must lie in the mirror plane");

// ---- the maps (exact, involutive; they validate what they are given) -----------------------------------------------

//! Largest |component| of a position or velocity the maps accept: the landing's input bound (landing.hpp) [m], [m/s].
inline constexpr double kMirrorMaxMagnitude = kMaxPositionNorm > kMaxSpeed ? kMaxPositionNorm : kMaxSpeed;

//! S v: a point [m] or a direction (velocity [m/s], axis) in base_footprint or in torso_lift_link (both frames
//! have their x-z plane on the mirror plane). kInvalidInput for a null out or a non-finite component, or one beyond
//! kMirrorMaxMagnitude.
Status mirror_vector(const Vec3& v, Vec3* out) noexcept;

//! The mirror image of a pose (position S p, rotation S R S). kInvalidInput for a null out, a non-finite entry, a
//! position beyond kMirrorMaxMagnitude, or a rotation that is not orthonormal and proper within
//! kIkOrthonormalityTolerance (the map keeps what it is given; it does not repair it).
Status mirror_pose(const Pose& pose, Pose* out) noexcept;

//! Joints of one arm -> the joints of the other arm reaching the mirror-image pose (angles about x and z negated).
//! kInvalidInput for a null out or a joint that is NaN, Inf or beyond robot::kMaxJointMagnitude.
Status mirror_joints(const JointVector& q, JointVector* out) noexcept;

//! Joint velocities [rad/s] or accelerations [rad/s^2] mapped like mirror_joints (the map is linear). kInvalidInput
//! for a null out or a non-finite entry.
Status mirror_joint_rates(const JointVector& qd, JointVector* out) noexcept;

//! The mirror image of an object state (position and velocity). kInvalidInput for a null out or a component that
//! is non-finite or beyond kMirrorMaxMagnitude (predict_landing would refuse it as well).
Status mirror_object(const ObjectState& object, ObjectState* out) noexcept;

//! The mirror image of a timed joint trajectory: waypoints and cruise velocities mapped like mirror_joints, every
//! time and corner kept (the timing law depends on |dq| per joint only, and the limits are the same for a joint and
//! its negation). out may be &in. kInvalidInput for a null out or a waypoint that mirror_joints refuses (out is then
//! unchanged).
Status mirror_trajectory(const Trajectory& in, Trajectory* out) noexcept;

//! The mirror image of a retimed transition: on every negated joint the phases' positions, velocities and
//! accelerations, the goal, and lowest/highest (swapped) negated; durations and peak speeds kept. out may be &in.
//! kInvalidInput for a null out or a non-finite entry (out is then unchanged).
Status mirror_retimed(const RetimedTrajectory& in, RetimedTrajectory* out) noexcept;

//! True if the cap is its own mirror image: centre and axis with y exactly 0. Only then does a landing on it map to
//! a landing on it (default_surface() is symmetric).
bool surface_is_symmetric(const SphericalCap& surface) noexcept;

//! The mirror image of a landing on a symmetric cap: point and velocity reflected; time, angle, on_cap and status
//! kept (the quartic of a mirrored throw is the same quartic). kInvalidInput for a null out, or a landing with
//! has_landing whose point or velocity fails mirror_vector; a landing without has_landing is copied.
Status mirror_landing(const LandingPrediction& landing, LandingPrediction* out) noexcept;

// ---- the arms' limits --------------------------------------------------------------------------------------------

//! Soft limits of an arm [rad]: the left arm's are the right arm's mirrored (pan and upper-arm roll: [-u, -l];
//! the URDF's left limits are exactly these, tests/host/test_mirror_kdl checks it). An unknown arm gives the right
//! arm's.
JointVector soft_lower(Arm arm) noexcept;
JointVector soft_upper(Arm arm) noexcept;  //!< [rad], see soft_lower(Arm)

//! True if every joint is finite and within the arm's soft limits.
bool within_soft_limits(Arm arm, const JointVector& q) noexcept;

//! The PR2 MoveIt velocity limits of an arm [rad/s] (pr2.md §5: the left wrist roll has 1.5, the right 1.123352).
JointVector moveit_max_velocity(Arm arm) noexcept;
//! The PR2 MoveIt acceleration limits of an arm [rad/s^2] (left 1, 1, 2, 2, 2, 2, 2; right 1, 1, 2, 2, 5, 5, 5).
JointVector moveit_max_acceleration(Arm arm) noexcept;

// ---- FK and IK of either arm (the left through the map) ----------------------------------------------------------

//! Shield pose of `arm` at joints q, in base_footprint. Same contract as shield_pose(q, out); kInvalidInput also for
//! an arm that is neither kRight nor kLeft.
Status shield_pose(Arm arm, const JointVector& q, Pose* shield) noexcept;

//! Poses of every frame of `arm` (ArmFrame order; for the left arm the frames of the l_* links). Same contract.
Status arm_poses(Arm arm, const JointVector& q, ArmPoses* out) noexcept;

//! The wrist (l_ or r_wrist_roll_link) pose in torso_lift_link. Same contract.
Status wrist_pose_in_torso(Arm arm, const JointVector& q, Pose* wrist) noexcept;

//! Every IK solution of `arm` for a shield pose with that arm's upper-arm roll fixed to free_angle [rad]: the right
//! arm's solve_ik on the mirror image (free angle negated), each solution mirrored back. Statuses as solve_ik (a
//! free angle outside the left arm's soft limits is kOutsideJointLimits); kInvalidInput for an unknown arm. The
//! branch bits mean the same for both arms (elbow flex and wrist flex are not negated), and `selected` is the
//! solution nearest to the mirror image of pr2::kIkSelectionReference.
Status solve_ik(Arm arm, const Pose& shield, double free_angle, IkSolutions* out) noexcept;

//! solve_ik(arm, ...) and only the selected configuration (q untouched unless kOk).
Status ik_selected(Arm arm, const Pose& shield, double free_angle, JointVector* q) noexcept;

}  // namespace pavise
