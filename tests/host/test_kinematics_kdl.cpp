// The runtime FK and analytic IK against an independent reference: KDL, with the chain built by kdl_parser from the
// same URDF (host_tools/robot/pr2_shield.urdf). 100,000 configurations each (the size) by default.
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace {

using pavise::JointVector;
using pavise::Pose;
using pavise::Status;

const std::string kUrdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";

struct KdlArm {
  KDL::Chain chain;  // base_footprint -> shield_link: torso_lift_joint + the 7 arm joints
  KdlArm() {
    KDL::Tree tree;
    if (!kdl_parser::treeFromFile(kUrdf, tree)) ADD_FAILURE() << "kdl_parser cannot read " << kUrdf;
    if (!tree.getChain("base_footprint", "shield_link", chain)) ADD_FAILURE() << "no chain to shield_link";
  }
  KDL::JntArray joints(const JointVector& q) const {
    KDL::JntArray j(chain.getNrOfJoints());
    j(0) = pavise::pr2::kTorsoLift;
    for (int i = 0; i < pavise::kArmJoints; ++i) j(static_cast<unsigned>(i + 1)) = q(i);
    return j;
  }
  // Index of the segment named `link` (its pose is JntToCart(..., index + 1)).
  int segment(const std::string& link) const {
    for (unsigned i = 0; i < chain.getNrOfSegments(); ++i)
      if (chain.getSegment(i).getName() == link) return static_cast<int>(i);
    return -1;
  }
};

Pose to_pose(const KDL::Frame& f) {
  Pose p;
  p.position = pavise::Vec3(f.p.x(), f.p.y(), f.p.z());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.rotation(r, c) = f.M(r, c);
  return p;
}

double angle_between(const pavise::Mat3& a, const pavise::Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

JointVector random_config(std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < pavise::kArmJoints; ++i) {
    std::uniform_real_distribution<double> u(pavise::pr2::kSoftLower[i], pavise::pr2::kSoftUpper[i]);
    q(i) = u(rng);
  }
  return q;
}

TEST(KdlReference, ChainHasTheExpectedJoints) {
  KdlArm arm;
  ASSERT_EQ(arm.chain.getNrOfJoints(), 8u);
  for (int f = 0; f < pavise::kArmFrames; ++f) EXPECT_GE(arm.segment(pavise::arm_frame_link(f)), 0) << f;
}

TEST(KdlReference, ForwardKinematicsAgrees) {
  KdlArm arm;
  KDL::ChainFkSolverPos_recursive fk(arm.chain);
  int seg[pavise::kArmFrames];
  for (int f = 0; f < pavise::kArmFrames; ++f) seg[f] = arm.segment(pavise::arm_frame_link(f));
  std::mt19937_64 rng(pavise_test::seed() ^ 0xfc);
  const std::size_t n = pavise_test::cases(100000);
  double worst_p = 0.0, worst_r = 0.0, worst_link_p = 0.0, worst_link_r = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    // Half inside the soft limits, half anywhere in [-pi, pi] (FK is defined everywhere).
    JointVector q = random_config(rng);
    if (c % 2) {
      std::uniform_real_distribution<double> u(-pavise::robot::kPi, pavise::robot::kPi);
      for (int i = 0; i < pavise::kArmJoints; ++i) q(i) = u(rng);
    }
    const KDL::JntArray j = arm.joints(q);
    KDL::Frame tip;
    ASSERT_GE(fk.JntToCart(j, tip), 0);
    const Pose ref = to_pose(tip);
    Pose got;
    pavise::ArmPoses poses;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::shield_pose(q, &got), Status::kOk);
      ASSERT_EQ(pavise::arm_poses(q, &poses), Status::kOk);
    }
    worst_p = std::max(worst_p, (got.position - ref.position).norm());
    worst_r = std::max(worst_r, angle_between(got.rotation, ref.rotation));
    if (c % 16 == 0) {  // link frames on a subset: each costs a full KDL chain walk
      for (int f = 0; f < pavise::kArmFrames; ++f) {
        KDL::Frame lf;
        ASSERT_GE(fk.JntToCart(j, lf, seg[f] + 1), 0);
        const Pose lr = to_pose(lf);
        worst_link_p = std::max(worst_link_p, (poses.frames[f].position - lr.position).norm());
        worst_link_r = std::max(worst_link_r, angle_between(poses.frames[f].rotation, lr.rotation));
      }
    }
  }
  std::printf("FK vs KDL over %zu configurations: shield max %.3g m / %.3g rad; link frames max %.3g m / %.3g rad\n", n,
              worst_p, worst_r, worst_link_p, worst_link_r);
  EXPECT_LE(worst_p, 1e-12);
  EXPECT_LE(worst_r, 1e-12);
  EXPECT_LE(worst_link_p, 1e-12);
  EXPECT_LE(worst_link_r, 1e-12);
}

TEST(KdlReference, IkRoundTripAgainstKdlFk) {
  KdlArm arm;
  KDL::ChainFkSolverPos_recursive fk(arm.chain);
  std::mt19937_64 rng(pavise_test::seed() ^ 0x1b);
  const std::size_t n = pavise_test::cases(100000);
  double worst_q = 0.0, worst_p = 0.0, worst_r = 0.0;
  std::size_t total_solutions = 0, failures = 0;
  JointVector worst_case = JointVector::Zero();
  for (std::size_t c = 0; c < n; ++c) {
    const JointVector q = random_config(rng);
    KDL::Frame tip;
    ASSERT_GE(fk.JntToCart(arm.joints(q), tip), 0);
    const Pose target = to_pose(tip);
    pavise::IkSolutions ik;
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = pavise::solve_ik(target, q(2), &ik);
    }
    if (s != Status::kOk) {
      ++failures;
      ADD_FAILURE() << "case " << c << ": " << pavise::status_name(s) << " for q = " << q.transpose();
      continue;
    }
    double best = 1e9;
    for (const JointVector& sol : ik.solutions) {
      double d = 0.0;
      for (int i = 0; i < pavise::kArmJoints; ++i)
        d = std::max(d, std::fabs(pavise::robot::joint_difference(i, sol(i), q(i))));
      best = std::min(best, d);
      KDL::Frame back;
      ASSERT_GE(fk.JntToCart(arm.joints(sol), back), 0);
      const Pose b = to_pose(back);
      worst_p = std::max(worst_p, (b.position - target.position).norm());
      worst_r = std::max(worst_r, angle_between(b.rotation, target.rotation));
    }
    total_solutions += ik.solutions.size();
    if (best > worst_q) {
      worst_q = best;
      worst_case = q;
    }
  }
  std::printf(
      "IK round trip over %zu configurations: %zu failures, max |q - q*| %.3g rad, every solution within "
      "%.3g m / %.3g rad of the KDL pose, %.4f solutions per pose\n",
      n, failures, worst_q, worst_p, worst_r, static_cast<double>(total_solutions) / static_cast<double>(n));
  std::printf("  worst case q = [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]\n", worst_case(0), worst_case(1),
              worst_case(2), worst_case(3), worst_case(4), worst_case(5), worst_case(6));
  EXPECT_EQ(failures, 0u);
  EXPECT_LE(worst_q, 1e-9);
  EXPECT_LE(worst_p, 1e-9);
  EXPECT_LE(worst_r, 1e-9);
}

}  // namespace
