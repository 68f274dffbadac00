#pragma once
//! @file ik.hpp
//! Closed-form inverse kinematics of the PR2 right arm with the upper-arm roll (joint 2) as the free angle
//! (the variant the PR2's own pr2_arm_kinematics uses; derivation in docs/robot.md). Heap-free, fixed work:
//! at most 2 elbow roots x 2 elbow signs x 2 wrist-flex signs = kMaxIkSolutions candidates.

#include <pavise/fixed_vector.hpp>
#include <pavise/status.hpp>
#include <pavise/types.hpp>

#include <array>
#include <cstddef>
#include <cstdint>

namespace pavise {

//! Branches of the closed form; also the capacity of every IK output.
inline constexpr std::size_t kMaxIkSolutions = 8;
//! Input rotations must satisfy max |R^T R - I| <= this and det R > 0 [-].
inline constexpr double kIkOrthonormalityTolerance = 1e-9;
//! Positions beyond this distance from base_footprint are invalid input [m].
inline constexpr double kIkMaxPositionMagnitude = 100.0;
//! A candidate is kept only if its wrist centre reproduces the target within this [m] (drops numerical garbage).
inline constexpr double kIkVerifyTolerance = 1e-9;
//! Wrist centre closer than this to the shoulder-pan axis: shoulder pan undetermined (kDegenerate) [m].
inline constexpr double kIkPanAxisTolerance = 1e-6;
//! |sin(wrist flex)| below this: wrist straight or folded, roll split undetermined (kDegenerate) [-].
inline constexpr double kIkStraightWristTolerance = 1e-9;
//! Selection: a later candidate replaces the best one only if its squared distance is smaller by more than this
//! [rad^2]; within it the earlier branch wins.
inline constexpr double kIkSelectionTieTolerance = 1e-9;

//! All IK solutions within the soft limits for one (pose, free angle), in branch order, plus the selected one.
struct IkSolutions {
  Status status = Status::kUnreachable;                 //!< kOk iff !solutions.empty()
  FixedVector<JointVector, kMaxIkSolutions> solutions;  //!< [rad], continuous joints in [-pi, pi]
  //! Branch of each solution: bit 2 = second (smaller cos) elbow root, bit 1 = elbow flex > 0, bit 0 = wrist flex > 0.
  std::array<std::uint8_t, kMaxIkSolutions> branch{};
  std::size_t selected = 0;  //!< Index of the selection rule's pick (valid iff kOk).
};

//! r_wrist_roll_link pose in torso_lift_link for a shield pose in base_footprint (inverse of the fixed mount chain).
Pose wrist_in_torso_from_shield(const Pose& shield) noexcept;

//! Every solution for a shield pose (base_footprint) with the upper-arm roll fixed to `free_angle` [rad].
//! Returns (and stores in out.status):
//!  kOk                  at least one solution within the soft limits;
//!  kInvalidInput        NaN/Inf, |position| > kIkMaxPositionMagnitude, or a rotation that is not orthonormal/proper;
//!  kOutsideJointLimits  free_angle outside its soft limits, or exact solutions exist but none within the limits;
//!  kDegenerate          no solution, and a branch hit a singularity (wrist centre on the pan axis, straight wrist);
//!  kUnreachable         no configuration reaches the pose with this free angle.
Status solve_ik(const Pose& shield, double free_angle, IkSolutions* out) noexcept;

//! Same, for an r_wrist_roll_link pose in torso_lift_link (the PR2 IK's native problem).
Status solve_ik_wrist(const Pose& wrist_in_torso, double free_angle, IkSolutions* out) noexcept;

//! The selection rule: the solution nearest to pr2::kIkSelectionReference (entry 2 replaced by the free angle, which
//! all solutions share) in squared joint distance (continuous joints modulo 2*pi); ties within
//! kIkSelectionTieTolerance go to the earlier branch. Returns the index into `solutions` (0 if empty).
std::size_t select_ik_solution(const FixedVector<JointVector, kMaxIkSolutions>& solutions) noexcept;

//! Arm branches (elbow root x elbow sign) of the closed form.
inline constexpr std::size_t kMaxArmBranches = 4;

//! Lower bounds on how far joints 0, 1 and 3 of each solution of solve_ik are from reference angles, per arm
//! branch (elbow root x elbow sign), from the closed form's first stages without any arc function: the planner's
//! cheap lower bound on a goal's motion time (docs/planner.md, "Earliest arrival").
struct IkArmDistanceBounds {
  //! [rad] d[k][0], d[k][1], d[k][2] <= |q_j - reference_j| for j = 0, 1, 3 of branch k; every solution of
  //! solve_ik belongs to one branch (branches outside the joint limits are kept: the set only has to contain them)
  double d[kMaxArmBranches][3] = {};
  std::size_t count = 0;  //!< 0: solve_ik has no solution for this pose and free angle
  //! false near a fold of the position map, where solve_ik polishes the angles with a Newton step: the bounds then
  //! hold only for the unpolished angles (a caller must not use them)
  bool exact = true;
};

//! Reference angles of ik_arm_distance_bounds (joints 0..3; entry 2 unused) with their cosines and sines, computed
//! once for many calls.
struct IkReference {
  double c[4] = {1.0, 1.0, 1.0, 1.0};
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  bool finite = true;  //!< false if an angle was NaN or Inf
};
IkReference ik_reference(const double (&q)[4]) noexcept;

//! Fills *out for the r_wrist_roll_link pose in torso_lift_link `wrist_in_torso` (wrist_in_torso_from_shield) and
//! free_angle [rad], against `reference`. kOk; kInvalidInput (NaN/Inf, a bad rotation, a non-finite reference,
//! null out); kOutsideJointLimits (the free angle outside its soft limits; count 0).
Status ik_arm_distance_bounds(const Pose& wrist_in_torso, double free_angle, const IkReference& reference,
                              IkArmDistanceBounds* out) noexcept;

//! Convenience: solve_ik and return only the selected configuration in q (left untouched unless kOk).
//! A lattice state (pose, free angle) therefore means exactly one joint vector.
Status ik_selected(const Pose& shield, double free_angle, JointVector* q) noexcept;

}  // namespace pavise
