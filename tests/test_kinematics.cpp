// Runtime kinematics self-consistency (no host libraries; runs under qemu-aarch64 too): FK against the derived
// zero-configuration positions of pr2.md, the IK round trip FK -> IK -> FK, the selection rule, and every status.
// The independent check against KDL is tests/host/test_kinematics_kdl.cpp.
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

namespace {

using pavise::ArmFrame;
using pavise::IkSolutions;
using pavise::JointVector;
using pavise::Pose;
using pavise::Status;
using pavise::Vec3;

constexpr double kRoundTripTol = 1e-9;  // [rad] and [m], the bar

JointVector random_config(std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < pavise::kArmJoints; ++i) {
    std::uniform_real_distribution<double> u(pavise::pr2::kSoftLower[i], pavise::pr2::kSoftUpper[i]);
    q(i) = u(rng);
  }
  return q;
}

double rotation_angle(const pavise::Mat3& a, const pavise::Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

double config_distance(const JointVector& a, const JointVector& b) {
  double m = 0.0;
  for (int i = 0; i < pavise::kArmJoints; ++i)
    m = std::max(m, std::fabs(pavise::robot::joint_difference(i, a(i), b(i))));
  return m;
}

Pose fk(const JointVector& q) {
  Pose p;
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(pavise::shield_pose(q, &p), Status::kOk);
  return p;
}

TEST(ForwardKinematics, ZeroConfigurationMatchesTheDataSheet) {
  // pr2.md 1.1 (derived): at q = 0, in base_link, wrist centre (0.771, -0.188, 0.739675 + torso), tool frame 0.951.
  pavise::ArmPoses poses;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::arm_poses(JointVector::Zero(), &poses), Status::kOk);
  }
  const double z = 0.051 + 0.739675 + pavise::pr2::kTorsoLift;
  EXPECT_NEAR((poses[ArmFrame::kShoulderPan].position - Vec3(-0.05, -0.188, z)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((poses[ArmFrame::kShoulderLift].position - Vec3(0.05, -0.188, z)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((poses[ArmFrame::kElbowFlex].position - Vec3(0.45, -0.188, z)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((poses[ArmFrame::kWristFlex].position - Vec3(0.771, -0.188, z)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((poses[ArmFrame::kTool].position - Vec3(0.951, -0.188, z)).norm(), 0.0, 1e-15);
  const double mount = pavise::pr2::kShieldMountPosition[0];
  EXPECT_NEAR((poses[ArmFrame::kShield].position - Vec3(0.951 + mount, -0.188, z)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((pavise::shield_normal(poses[ArmFrame::kShield]) - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_STREQ(pavise::arm_frame_link(static_cast<int>(ArmFrame::kElbowFlex)), "r_elbow_flex_link");
  EXPECT_STREQ(pavise::arm_frame_aliases(static_cast<int>(ArmFrame::kUpperArmRoll)), "r_upper_arm_link");
  EXPECT_STREQ(pavise::arm_frame_link(static_cast<int>(ArmFrame::kShield)), "shield_link");
}

TEST(ForwardKinematics, SignsOfShoulderLiftAndElbow) {
  // pr2.md 1.1: a positive shoulder lift lowers the arm; a negative elbow flex raises the forearm (lift 0).
  JointVector q = JointVector::Zero();
  q(1) = 0.5;
  const double z0 = fk(JointVector::Zero()).position.z();
  EXPECT_LT(fk(q).position.z(), z0 - 0.1);
  q(1) = 0.0;
  q(3) = -1.0;
  EXPECT_GT(fk(q).position.z(), z0 + 0.1);
}

TEST(ForwardKinematics, AllEntryPointsAgree) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x51);
  const std::size_t n = pavise_test::cases(2000);
  for (std::size_t c = 0; c < n; ++c) {
    const JointVector q = random_config(rng);
    Pose shield, wrist;
    pavise::ArmPoses poses;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::shield_pose(q, &shield), Status::kOk);
      ASSERT_EQ(pavise::arm_poses(q, &poses), Status::kOk);
      ASSERT_EQ(pavise::wrist_pose_in_torso(q, &wrist), Status::kOk);
    }
    EXPECT_EQ((shield.position - poses[ArmFrame::kShield].position).norm(), 0.0);
    EXPECT_EQ((shield.rotation - poses[ArmFrame::kShield].rotation).norm(), 0.0);
    const Pose torso = pavise::torso_pose();
    EXPECT_LT((wrist.position + torso.position - poses[ArmFrame::kWristRoll].position).norm(), 1e-15);
    // The frame change IK uses is the exact inverse of the mount chain.
    const Pose back = pavise::wrist_in_torso_from_shield(shield);
    EXPECT_LT((back.position - wrist.position).norm(), 1e-15);
    EXPECT_LT((back.rotation - wrist.rotation).norm(), 1e-15);
    // Rotations stay orthonormal.
    EXPECT_LT((shield.rotation.transpose() * shield.rotation - pavise::Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(ForwardKinematics, InvalidJointsAreRejected) {
  JointVector q = JointVector::Zero();
  Pose p;
  q(4) = std::numeric_limits<double>::quiet_NaN();
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(pavise::shield_pose(q, &p), Status::kInvalidInput);
  q(4) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(pavise::shield_pose(q, &p), Status::kInvalidInput);
  q(4) = 1e6;
  pavise::ArmPoses poses;
  EXPECT_EQ(pavise::arm_poses(q, &poses), Status::kInvalidInput);
}

TEST(AnalyticIk, RoundTripRecoversTheConfiguration) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x1c);
  const std::size_t n = pavise_test::cases(20000);
  std::size_t multi = 0;
  double worst_q = 0.0, worst_p = 0.0, worst_r = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const JointVector q = random_config(rng);
    const Pose target = fk(q);
    IkSolutions ik;
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = pavise::solve_ik(target, q(2), &ik);
    }
    ASSERT_EQ(s, Status::kOk) << "case " << c << " q = " << q.transpose();
    ASSERT_EQ(ik.status, Status::kOk);
    ASSERT_LE(ik.solutions.size(), pavise::kMaxIkSolutions);
    ASSERT_LT(ik.selected, ik.solutions.size());
    if (ik.solutions.size() > 1) ++multi;
    double best = 1e9;
    for (const JointVector& sol : ik.solutions) {
      best = std::min(best, config_distance(sol, q));
      EXPECT_TRUE(pavise::robot::within_soft_limits(sol));
      EXPECT_EQ(sol(2), q(2));
      const Pose back = fk(sol);
      worst_p = std::max(worst_p, (back.position - target.position).norm());
      worst_r = std::max(worst_r, rotation_angle(back.rotation, target.rotation));
    }
    worst_q = std::max(worst_q, best);
    EXPECT_LE(best, kRoundTripTol) << "case " << c << " q = " << q.transpose();
  }
  EXPECT_LE(worst_p, kRoundTripTol);
  EXPECT_LE(worst_r, kRoundTripTol);
  std::printf(
      "round trip over %zu cases: max |q - q*| %.3g rad, max pose error %.3g m / %.3g rad, %zu with >1 solution\n", n,
      worst_q, worst_p, worst_r, multi);
}

TEST(AnalyticIk, ContinuousJointsNearTheWrap) {
  // Forearm roll and wrist roll at +-pi: the solutions come back in [-pi, pi] and match modulo 2 pi.
  std::mt19937_64 rng(pavise_test::seed() ^ 0x77);
  for (int c = 0; c < 200; ++c) {
    JointVector q = random_config(rng);
    q(4) = (c % 2 ? 1.0 : -1.0) * (pavise::robot::kPi - 1e-12 * (c % 5));
    q(6) = (c % 3 ? -1.0 : 1.0) * pavise::robot::kPi;
    IkSolutions ik;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::solve_ik(fk(q), q(2), &ik), Status::kOk);
    }
    double best = 1e9;
    for (const JointVector& sol : ik.solutions) {
      EXPECT_LE(std::fabs(sol(4)), pavise::robot::kPi);
      EXPECT_LE(std::fabs(sol(6)), pavise::robot::kPi);
      best = std::min(best, config_distance(sol, q));
    }
    EXPECT_LE(best, kRoundTripTol);
  }
}

TEST(AnalyticIk, SelectionIsNearestToTheReferenceAndDeterministic) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x5e);
  for (int c = 0; c < 5000; ++c) {
    const JointVector q = random_config(rng);
    const Pose target = fk(q);
    IkSolutions a, b;
    JointVector chosen = JointVector::Constant(99.0);
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::solve_ik(target, q(2), &a), Status::kOk);
      ASSERT_EQ(pavise::solve_ik(target, q(2), &b), Status::kOk);
      ASSERT_EQ(pavise::ik_selected(target, q(2), &chosen), Status::kOk);
    }
    ASSERT_EQ(a.solutions.size(), b.solutions.size());
    EXPECT_EQ(a.selected, b.selected);
    EXPECT_EQ(chosen, a.solutions[a.selected]);
    // Independent restatement of the rule.
    auto dist = [](const JointVector& s) {
      double d = 0.0;
      for (int i = 0; i < pavise::kArmJoints; ++i)
        if (i != 2) d += std::pow(pavise::robot::joint_difference(i, s(i), pavise::pr2::kIkSelectionReference[i]), 2);
      return d;
    };
    for (std::size_t k = 0; k < a.solutions.size(); ++k) {
      EXPECT_GE(dist(a.solutions[k]), dist(a.solutions[a.selected]) - pavise::kIkSelectionTieTolerance);
      if (k < a.selected) {
        EXPECT_GT(dist(a.solutions[k]), dist(a.solutions[a.selected]) + pavise::kIkSelectionTieTolerance);
      }
      if (k > 0) {
        EXPECT_LT(a.branch[k - 1], a.branch[k]);  // branch order is strictly increasing
      }
    }
  }
}

TEST(AnalyticIk, InvalidInputs) {
  JointVector q0;
  q0 << -0.5, 0.3, -0.5, -1.0, 0.5, -0.8, 0.2;
  const Pose good = fk(q0);
  IkSolutions ik;
  Pose nan = good, huge = good, skew = good, mirror = good;
  nan.position.x() = std::numeric_limits<double>::quiet_NaN();
  huge.position.z() = 1e9;
  skew.rotation(0, 0) *= 1.01;                       // not orthonormal
  mirror.rotation.col(2) = -mirror.rotation.col(2);  // a reflection
  Status s[8];
  std::size_t n_after_nan = 99;
  {
    pavise_test::NoHeapScope no_heap;
    s[0] = pavise::solve_ik(nan, -0.5, &ik);
    n_after_nan = ik.solutions.size();
    s[1] = pavise::solve_ik(huge, -0.5, &ik);
    s[2] = pavise::solve_ik(skew, -0.5, &ik);
    s[3] = pavise::solve_ik(mirror, -0.5, &ik);
    s[4] = pavise::solve_ik(good, std::numeric_limits<double>::infinity(), &ik);
    s[5] = pavise::solve_ik_wrist(mirror, -0.5, &ik);
    s[6] = pavise::solve_ik(good, 0.7, &ik);  // the free angle outside its soft range [-3.75, 0.65]
    s[7] = pavise::solve_ik(good, -0.5, &ik);
  }
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s[i], Status::kInvalidInput) << i;
  EXPECT_EQ(n_after_nan, 0u);
  EXPECT_EQ(s[6], Status::kOutsideJointLimits);
  EXPECT_EQ(s[7], Status::kOk);
}

TEST(AnalyticIk, UnreachableTarget) {
  JointVector q0;
  q0 << -0.5, 0.3, -0.5, -1.0, 0.5, -0.8, 0.2;
  Pose far = fk(q0);
  far.position += Vec3(1.0, 0.0, 0.0);  // 1 m beyond any reach
  IkSolutions ik;
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(pavise::solve_ik(far, -0.5, &ik), Status::kUnreachable);
  EXPECT_TRUE(ik.solutions.empty());
}

TEST(AnalyticIk, StraightWristIsDegenerate) {
  // Wrist flex 0: forearm roll and wrist roll are collinear (and 0 is outside the soft range anyway).
  JointVector q;
  q << -0.4, 0.3, -1.0, -1.2, 0.7, 0.0, 0.2;
  IkSolutions ik;
  const Pose target = fk(q);
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(pavise::solve_ik(target, q(2), &ik), Status::kDegenerate);
}

TEST(AnalyticIk, WristOnThePanAxisIsDegenerate) {
  // The wrist centre on the shoulder-pan axis needs vy = d5 sin(q3) sin(q4) = 0, i.e. q3 = 0 or -pi: there every q1
  // fits equally. Other free angles cannot reach the axis at all.
  const pavise::Vec3 pan(pavise::pr2::kJointOrigins[0][0], pavise::pr2::kJointOrigins[0][1],
                         pavise::pr2::kJointOrigins[0][2]);
  const double free_angles[] = {0.0, -pavise::robot::kPi, -1.0, 0.5};
  Status s[4];
  for (int k = 0; k < 4; ++k) {
    Pose wrist;
    wrist.position = pan + Vec3(0.0, 0.0, -0.45);
    IkSolutions ik;
    pavise_test::NoHeapScope no_heap;
    s[k] = pavise::solve_ik_wrist(wrist, free_angles[k], &ik);
  }
  EXPECT_EQ(s[0], Status::kDegenerate) << pavise::status_name(s[0]);
  EXPECT_EQ(s[1], Status::kDegenerate) << pavise::status_name(s[1]);
  EXPECT_EQ(s[2], Status::kUnreachable) << pavise::status_name(s[2]);
  EXPECT_EQ(s[3], Status::kUnreachable) << pavise::status_name(s[3]);
}

TEST(AnalyticIk, SolutionsOnlyOutsideTheLimits) {
  // The elbow bent the wrong way (q4 > 0) and the wrist flexed the wrong way: the mirrored in-limit branch does not
  // exist for this free angle, so exact solutions exist but none within the soft limits.
  std::mt19937_64 rng(pavise_test::seed() ^ 0x0f);
  int outside = 0;
  for (int c = 0; c < 500; ++c) {
    JointVector q = random_config(rng);
    q(3) = -q(3);  // elbow in (0.15, 2.12): outside [-2.1213, -0.15]
    IkSolutions ik;
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = pavise::solve_ik(fk(q), q(2), &ik);
    }
    // Never the original (out-of-limit) configuration, never a solution outside the limits.
    for (const JointVector& sol : ik.solutions) {
      EXPECT_TRUE(pavise::robot::within_soft_limits(sol));
      EXPECT_GT(config_distance(sol, q), 1e-6);
    }
    EXPECT_NE(s, Status::kUnreachable);  // the configuration q itself reaches it
    if (s == Status::kOutsideJointLimits) ++outside;
  }
  EXPECT_GT(outside, 0);
}

}  // namespace
