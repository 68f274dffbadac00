// The analytic IK (solve_ik and ik_selected). The first byte picks the input: the pose of a configuration within
// the soft limits (reachable by construction), a pose anywhere near the robot, a rotation perturbed to the edge
// of the orthonormality tolerance, or raw doubles. Every solution is checked against forward kinematics (an
// independent computation): it reproduces the pose, has the requested free angle and is within the soft limits;
// a configuration's own pose with its own free angle is solved unless the solver reports a singularity.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

//! [m], [-] forward kinematics of a returned solution must reproduce the target this closely.
constexpr double kFkTolerance = 1e-6;

pavise::Mat3 quaternion_rotation(pavise_fuzz::Reader& in) {
  double q[4];
  double n = 0.0;
  for (double& v : q) {
    v = in.uniform(-1.0, 1.0);
    n += v * v;
  }
  if (n < 1e-6) return pavise::Mat3::Identity();
  n = std::sqrt(n);
  return Eigen::Quaterniond(q[0] / n, q[1] / n, q[2] / n, q[3] / n).toRotationMatrix();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pavise_fuzz::Reader in(data, size);
  const std::uint8_t mode = in.byte() % 4u;
  pavise::Pose target;
  double free_angle = 0.0;
  bool own_pose = false;  // target is the pose of a configuration within the limits, free_angle its own
  if (mode == 0) {
    const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
    pavise::JointVector q;
    for (int j = 0; j < pavise::kArmJoints; ++j) q(j) = in.uniform(lo(j), hi(j));
    require(pavise::shield_pose(q, &target) == Status::kOk);
    // Its own free angle: q itself solves the pose, so the solver must find a solution, unless q lies within
    // rounding of a limit (a reconstructed q may then land just outside and be dropped) or near a singularity.
    bool inside = true;
    for (int j = 0; j < pavise::kArmJoints; ++j) inside = inside && q(j) > lo(j) + 1e-6 && q(j) < hi(j) - 1e-6;
    const bool own_angle = (in.byte() & 1u) == 0;
    own_pose = own_angle && inside;
    free_angle = own_angle ? q(2) : in.uniform(lo(2) - 0.5, hi(2) + 0.5);
  } else if (mode == 1 || mode == 2) {
    target.position = pavise::Vec3(in.uniform(-1.5, 1.5), in.uniform(-1.5, 1.5), in.uniform(-0.5, 2.0));
    target.rotation = quaternion_rotation(in);
    free_angle = in.uniform(-4.0, 4.0);
    if (mode == 2) {  // off-orthonormal by 1e-12 .. 1e-7 (the tolerance is 1e-9)
      const double eps = std::pow(10.0, in.uniform(-12.0, -7.0));
      for (int k = 0; k < 9; ++k) target.rotation(k % 3, k / 3) += eps * in.uniform(-1.0, 1.0);
    }
  } else {
    for (int k = 0; k < 3; ++k) target.position[k] = in.raw();
    for (int k = 0; k < 9; ++k) target.rotation(k % 3, k / 3) = in.raw();
    free_angle = in.raw();
  }

  pavise::IkSolutions sol;
  const Status st = pavise::solve_ik(target, free_angle, &sol);
  require(st == sol.status);
  require(st == Status::kOk || st == Status::kInvalidInput || st == Status::kOutsideJointLimits ||
          st == Status::kDegenerate || st == Status::kUnreachable);
  require((st == Status::kOk) == !sol.solutions.empty());
  pavise::JointVector selected = pavise::JointVector::Constant(99.0);
  const Status st_sel = pavise::ik_selected(target, free_angle, &selected);
  require(st_sel == st);
  if (own_pose) require(st == Status::kOk || st == Status::kDegenerate);
  if (st != Status::kOk) {
    require(selected == pavise::JointVector::Constant(99.0));  // left untouched
    return 0;
  }
  require(sol.selected < sol.solutions.size());
  require(selected == sol.solutions[sol.selected]);
  require(sol.selected == pavise::select_ik_solution(sol.solutions));
  for (std::size_t i = 0; i < sol.solutions.size(); ++i) {
    const pavise::JointVector& q = sol.solutions[i];
    require(q.allFinite());
    require(pavise::robot::within_soft_limits(q));
    require(q(2) == free_angle);
    pavise::Pose fk;
    require(pavise::shield_pose(q, &fk) == Status::kOk);
    require((fk.position - target.position).norm() <= kFkTolerance);
    require((fk.rotation - target.rotation).cwiseAbs().maxCoeff() <= kFkTolerance);
  }
  return 0;
}
