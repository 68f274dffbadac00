// The mirror map between the arms (mirror.hpp) without host libraries (runs under qemu-aarch64 too): the maps are
// exact involutions, the left arm's FK is the reflected right FK, its limits are the URDF left limits (pr2.md §2,
// typed in here independently of the generated constants), the left IK round trip, and every status. The
// independent check against KDL on the URDF's left chain is tests/host/test_mirror_kdl.cpp.
#include <pavise/mirror.hpp>
#include <pavise/retiming.hpp>
#include <pavise/robot.hpp>
#include <pavise/trajectory.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace {

using pavise::Arm;
using pavise::JointVector;
using pavise::Pose;
using pavise::Status;
using pavise::Vec3;

// The left arm's soft limits as the PR2 URDF states them (shoulder pan [-0.5646, 2.1354] = -pi/4 reflected, upper-arm
// roll [-0.65, 3.75]; lift, elbow and wrist flex as the right arm; the roll joints continuous).
constexpr double kPi = 3.14159265358979323846;
const double kLeftSoftLower[7] = {0.78539816339744831 - 1.35, -0.3536, -0.65, -2.1213, -kPi, -2.0, -kPi};
const double kLeftSoftUpper[7] = {0.78539816339744831 + 1.35, 1.2963, 3.75, -0.15, kPi, -0.1, kPi};

JointVector random_left(std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < 7; ++i) q(i) = std::uniform_real_distribution<double>(kLeftSoftLower[i], kLeftSoftUpper[i])(rng);
  return q;
}

double rotation_angle(const pavise::Mat3& a, const pavise::Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// Equal values (a reference product S R S may turn -0 into +0, which the map itself keeps).
bool same_values(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.size() == b.size() && (a.array() == b.array()).all();
}

TEST(Mirror, NegatesExactlyThePanAndRollJoints) {
  const bool expected[7] = {true, false, true, false, true, false, true};
  for (int j = 0; j < 7; ++j) EXPECT_EQ(pavise::mirror_negates_joint(j), expected[j]) << j;
  EXPECT_FALSE(pavise::mirror_negates_joint(-1));
  EXPECT_FALSE(pavise::mirror_negates_joint(7));
  EXPECT_STREQ(pavise::arm_name(Arm::kRight), "right");
  EXPECT_STREQ(pavise::arm_name(Arm::kLeft), "left");
  EXPECT_STREQ(pavise::arm_name(static_cast<Arm>(7)), "unknown");
}

TEST(Mirror, LeftLimitsAreTheUrdfLeftLimits) {
  pavise_test::NoHeapScope no_heap;
  const JointVector lo = pavise::soft_lower(Arm::kLeft), hi = pavise::soft_upper(Arm::kLeft);
  for (int j = 0; j < 7; ++j) {
    EXPECT_NEAR(lo(j), kLeftSoftLower[j], 1e-12) << j;
    EXPECT_NEAR(hi(j), kLeftSoftUpper[j], 1e-12) << j;
  }
  EXPECT_EQ(pavise::soft_lower(Arm::kRight), pavise::robot::soft_lower());
  EXPECT_EQ(pavise::soft_upper(Arm::kRight), pavise::robot::soft_upper());
  // The MoveIt limits of the two arms (PR2 MoveIt joint_limits.yaml): the right wrist roll's odd 1.123352 and the
  // right arm's acceleration 5 on the last three joints, against 2 on the left.
  const double lv[7] = {1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.5}, la[7] = {1.0, 1.0, 2.0, 2.0, 2.0, 2.0, 2.0};
  const double rv[7] = {1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.123352}, ra[7] = {1.0, 1.0, 2.0, 2.0, 5.0, 5.0, 5.0};
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(pavise::moveit_max_velocity(Arm::kLeft)(j), lv[j]) << j;
    EXPECT_EQ(pavise::moveit_max_acceleration(Arm::kLeft)(j), la[j]) << j;
    EXPECT_EQ(pavise::moveit_max_velocity(Arm::kRight)(j), rv[j]) << j;
    EXPECT_EQ(pavise::moveit_max_acceleration(Arm::kRight)(j), ra[j]) << j;
  }
  // Within the limits: the mirror of a right configuration inside the right limits is inside the left ones.
  std::mt19937_64 rng(pavise_test::seed() ^ 0x11);
  for (std::size_t c = 0; c < pavise_test::cases(10000); ++c) {
    const JointVector q = random_left(rng);
    JointVector m;
    ASSERT_EQ(pavise::mirror_joints(q, &m), Status::kOk);
    EXPECT_TRUE(pavise::within_soft_limits(Arm::kLeft, q));
    EXPECT_TRUE(pavise::within_soft_limits(Arm::kRight, m));
    EXPECT_EQ(pavise::within_soft_limits(Arm::kLeft, m),
              pavise::robot::within_soft_limits(m) && pavise::within_soft_limits(Arm::kLeft, m));
  }
  JointVector q = JointVector::Zero();
  q(0) = 1.0;  // beyond the right pan's 0.5646, inside the left's 2.1354
  EXPECT_TRUE(pavise::within_soft_limits(Arm::kLeft, (JointVector() << 1.0, 0, 0, -1, 0, -1, 0).finished()));
  EXPECT_FALSE(pavise::within_soft_limits(Arm::kRight, (JointVector() << 1.0, 0, 0, -1, 0, -1, 0).finished()));
  q(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(pavise::within_soft_limits(Arm::kLeft, q));
}

TEST(Mirror, MapsAreExactInvolutions) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x12);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (std::size_t c = 0; c < pavise_test::cases(10000); ++c) {
    const Vec3 v(u(rng), u(rng), u(rng));
    const Pose p{Vec3(u(rng), u(rng), u(rng)),
                 Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix()};
    JointVector q;
    for (int j = 0; j < 7; ++j) q(j) = u(rng);
    pavise::ObjectState o{v, Vec3(u(rng), u(rng), u(rng))};
    Vec3 v1, v2;
    Pose p1, p2;
    JointVector q1, q2, r1;
    pavise::ObjectState o1, o2;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::mirror_vector(v, &v1), Status::kOk);
      ASSERT_EQ(pavise::mirror_vector(v1, &v2), Status::kOk);
      ASSERT_EQ(pavise::mirror_pose(p, &p1), Status::kOk);
      ASSERT_EQ(pavise::mirror_pose(p1, &p2), Status::kOk);
      ASSERT_EQ(pavise::mirror_joints(q, &q1), Status::kOk);
      ASSERT_EQ(pavise::mirror_joints(q1, &q2), Status::kOk);
      ASSERT_EQ(pavise::mirror_joint_rates(q, &r1), Status::kOk);
      ASSERT_EQ(pavise::mirror_object(o, &o1), Status::kOk);
      ASSERT_EQ(pavise::mirror_object(o1, &o2), Status::kOk);
    }
    EXPECT_TRUE(same_bits(v2, v) && same_bits(p2.position, p.position) && same_bits(p2.rotation, p.rotation));
    EXPECT_TRUE(same_bits(q2, q) && same_bits(r1, q1));
    EXPECT_TRUE(same_bits(o2.position, o.position) && same_bits(o2.velocity, o.velocity));
    // Reference: the reflection as a matrix; S R S is proper and maps every local axis as S does (x and z), or
    // as -S (y: the left links' y axis).
    const Eigen::Matrix3d s = Eigen::Vector3d(1, -1, 1).asDiagonal();
    EXPECT_TRUE(same_bits(v1, s * v));
    EXPECT_TRUE(p1.rotation.isApprox(s * p.rotation * s, 0.0));
    EXPECT_GT(p1.rotation.determinant(), 0.0);
    EXPECT_EQ(q1(1), q(1));
    EXPECT_EQ(q1(0), -q(0));
  }
}

TEST(Mirror, LeftFkIsTheReflectedRightFk) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x13);
  const Eigen::Matrix3d s = Eigen::Vector3d(1, -1, 1).asDiagonal();
  for (std::size_t c = 0; c < pavise_test::cases(10000); ++c) {
    const JointVector q = random_left(rng);
    JointVector qr;
    Pose left, right, wl, wr;
    pavise::ArmPoses pl, pr;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::mirror_joints(q, &qr), Status::kOk);
      ASSERT_EQ(pavise::shield_pose(Arm::kLeft, q, &left), Status::kOk);
      ASSERT_EQ(pavise::shield_pose(Arm::kRight, qr, &right), Status::kOk);
      ASSERT_EQ(pavise::arm_poses(Arm::kLeft, q, &pl), Status::kOk);
      ASSERT_EQ(pavise::arm_poses(qr, &pr), Status::kOk);
      ASSERT_EQ(pavise::wrist_pose_in_torso(Arm::kLeft, q, &wl), Status::kOk);
      ASSERT_EQ(pavise::wrist_pose_in_torso(qr, &wr), Status::kOk);
    }
    EXPECT_TRUE(same_values(left.position, s * right.position));
    EXPECT_TRUE(same_values(left.rotation, s * right.rotation * s));
    EXPECT_TRUE(same_values(wl.position, s * wr.position));
    for (int f = 0; f < pavise::kArmFrames; ++f) {
      EXPECT_TRUE(same_values(pl.frames[f].position, s * pr.frames[f].position)) << f;
      EXPECT_TRUE(same_values(pl.frames[f].rotation, s * pr.frames[f].rotation * s)) << f;
    }
    EXPECT_TRUE(same_values(pl.frames[static_cast<int>(pavise::ArmFrame::kShield)].position, left.position));
  }
}

TEST(Mirror, LeftShoulderSitsAtPlusY) {
  // pr2.md §1.1 / §2: at the zero configuration the left shoulder pan origin is (-0.05, +0.188, 0.739675 + torso)
  // in base_link, i.e. + 0.051 in z in base_footprint, and the wrist centre 0.821 m ahead of it.
  pavise::ArmPoses p;
  ASSERT_EQ(pavise::arm_poses(Arm::kLeft, JointVector::Zero(), &p), Status::kOk);
  const double z = 0.051 + 0.739675 + pavise::pr2::kTorsoLift;
  EXPECT_NEAR((p[pavise::ArmFrame::kShoulderPan].position - Vec3(-0.05, 0.188, z)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p[pavise::ArmFrame::kWristFlex].position - Vec3(0.771, 0.188, z)).norm(), 0.0, 1e-12);
  // A positive left pan swings the arm outward (towards +y), the opposite of the right arm's.
  JointVector q = JointVector::Zero();
  q(0) = 0.5;
  ASSERT_EQ(pavise::arm_poses(Arm::kLeft, q, &p), Status::kOk);
  EXPECT_GT(p[pavise::ArmFrame::kWristFlex].position.y(), 0.188);
}

TEST(Mirror, LeftIkRoundTrip) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x14);
  std::size_t failures = 0;
  double worst = 0.0;
  for (std::size_t c = 0; c < pavise_test::cases(20000); ++c) {
    const JointVector q = random_left(rng);
    Pose target;
    ASSERT_EQ(pavise::shield_pose(Arm::kLeft, q, &target), Status::kOk);
    pavise::IkSolutions ik, ikr;
    Pose mt;
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = pavise::solve_ik(Arm::kLeft, target, q(2), &ik);
      ASSERT_EQ(pavise::mirror_pose(target, &mt), Status::kOk);
      ASSERT_EQ(pavise::solve_ik(mt, -q(2), &ikr), s);
    }
    if (s != Status::kOk) {
      ++failures;
      continue;
    }
    ASSERT_EQ(ik.solutions.size(), ikr.solutions.size());
    EXPECT_EQ(ik.selected, ikr.selected);
    double best = 1e9;
    for (std::size_t i = 0; i < ik.solutions.size(); ++i) {
      const JointVector& sol = ik.solutions[i];
      EXPECT_TRUE(pavise::within_soft_limits(Arm::kLeft, sol));
      EXPECT_EQ(sol(2), q(2));
      EXPECT_EQ(ik.branch[i], ikr.branch[i]);
      Pose back;
      ASSERT_EQ(pavise::shield_pose(Arm::kLeft, sol, &back), Status::kOk);
      EXPECT_LE((back.position - target.position).norm(), 1e-9);
      EXPECT_LE(rotation_angle(back.rotation, target.rotation), 1e-9);
      double d = 0.0;
      for (int j = 0; j < 7; ++j) d = std::max(d, std::fabs(pavise::robot::joint_difference(j, sol(j), q(j))));
      best = std::min(best, d);
    }
    worst = std::max(worst, best);
    JointVector sel;
    ASSERT_EQ(pavise::ik_selected(Arm::kLeft, target, q(2), &sel), Status::kOk);
    EXPECT_EQ(sel, ik.solutions[ik.selected]);
  }
  EXPECT_EQ(failures, 0u);
  EXPECT_LE(worst, 1e-9);
}

TEST(Mirror, TimedMotionsMirrorExactly) {
  // A timed path and a retimed transition of the left arm are the mirror images of the right arm's on the mirrored
  // joints: the timing laws see |dq| per joint only. Reference: timing the left joints directly.
  std::mt19937_64 rng(pavise_test::seed() ^ 0x15);
  pavise::JointLimits lim;
  lim.max_velocity = pavise::moveit_max_velocity(Arm::kLeft);
  lim.max_acceleration = pavise::moveit_max_acceleration(Arm::kLeft);
  static pavise::Trajectory left, right, back;
  for (std::size_t c = 0; c < pavise_test::cases(500); ++c) {
    JointVector w[4], m[4];
    for (auto& q : w) q = random_left(rng);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(pavise::mirror_joints(w[i], &m[i]), Status::kOk);
    pavise::RetimedTrajectory rl, rr, rb;
    JointVector v0 = JointVector::Zero(), mv0;
    for (int j = 0; j < 7; ++j) v0(j) = std::uniform_real_distribution<double>(-0.9, 0.9)(rng) * lim.max_velocity(j);
    ASSERT_EQ(pavise::mirror_joint_rates(v0, &mv0), Status::kOk);
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::time_path(w, 4, lim, pavise::TimingOptions{}, &left), Status::kOk);
      ASSERT_EQ(pavise::time_path(m, 4, lim, pavise::TimingOptions{}, &right), Status::kOk);
      ASSERT_EQ(pavise::mirror_trajectory(right, &back), Status::kOk);
      ASSERT_EQ(pavise::retime(w[0], v0, w[3], lim, &rl), Status::kOk);
      ASSERT_EQ(pavise::retime(m[0], mv0, m[3], lim, &rr), Status::kOk);
      ASSERT_EQ(pavise::mirror_retimed(rr, &rb), Status::kOk);
    }
    EXPECT_EQ(back.duration, left.duration);
    ASSERT_EQ(back.waypoints.size(), left.waypoints.size());
    for (std::size_t i = 0; i < left.waypoints.size(); ++i)
      EXPECT_TRUE(same_values(back.waypoints[i], left.waypoints[i]));
    EXPECT_EQ(rb.duration, rl.duration);
    EXPECT_TRUE(same_values(rb.goal, rl.goal) && same_values(rb.lowest, rl.lowest) &&
                same_values(rb.highest, rl.highest));
    for (int k = 0; k <= 8; ++k) {
      const double t = left.duration * k / 8.0, u = rl.duration * k / 8.0;
      pavise::TrajectorySample a, b, x, y;
      ASSERT_EQ(pavise::sample(left, t, &a), Status::kOk);
      ASSERT_EQ(pavise::sample(back, t, &b), Status::kOk);
      ASSERT_EQ(pavise::sample(rl, u, &x), Status::kOk);
      ASSERT_EQ(pavise::sample(rb, u, &y), Status::kOk);
      EXPECT_LE((a.position - b.position).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((a.velocity - b.velocity).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((x.position - y.position).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((x.velocity - y.velocity).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  pavise::Trajectory bad;
  bad.waypoints.push_back(JointVector::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(pavise::mirror_trajectory(bad, &back), Status::kInvalidInput);
  EXPECT_EQ(pavise::mirror_trajectory(bad, nullptr), Status::kInvalidInput);
  pavise::RetimedTrajectory rbad;
  rbad.goal(0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(pavise::mirror_retimed(rbad, &rbad), Status::kInvalidInput);
}

TEST(Mirror, Statuses) {
  pavise_test::NoHeapScope no_heap;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Vec3 v;
  EXPECT_EQ(pavise::mirror_vector(Vec3(nan, 0, 0), &v), Status::kInvalidInput);
  EXPECT_EQ(pavise::mirror_vector(Vec3(0, 2e3, 0), &v), Status::kInvalidInput);
  EXPECT_EQ(pavise::mirror_vector(Vec3::Zero(), nullptr), Status::kInvalidInput);
  Pose p, bad;
  bad.rotation(0, 0) = 2.0;
  EXPECT_EQ(pavise::mirror_pose(bad, &p), Status::kInvalidInput);
  bad.rotation = -pavise::Mat3::Identity();  // improper
  EXPECT_EQ(pavise::mirror_pose(bad, &p), Status::kInvalidInput);
  EXPECT_EQ(pavise::mirror_pose(Pose{}, nullptr), Status::kInvalidInput);
  JointVector q = JointVector::Zero(), out;
  q(4) = 1001.0;
  EXPECT_EQ(pavise::mirror_joints(q, &out), Status::kInvalidInput);
  EXPECT_EQ(pavise::mirror_joint_rates(JointVector::Constant(nan), &out), Status::kInvalidInput);
  pavise::ObjectState o, oo;
  o.velocity(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(pavise::mirror_object(o, &oo), Status::kInvalidInput);
  pavise::LandingPrediction l, lo;
  l.has_landing = true;
  l.point = Vec3(0.8, -0.2, 1.0);
  l.velocity = Vec3(-5, 1, -2);
  l.time = 1.2;
  ASSERT_EQ(pavise::mirror_landing(l, &lo), Status::kOk);
  EXPECT_EQ(lo.point, Vec3(0.8, 0.2, 1.0));
  EXPECT_EQ(lo.velocity, Vec3(-5, -1, -2));
  EXPECT_EQ(lo.time, 1.2);
  l.point(0) = nan;
  EXPECT_EQ(pavise::mirror_landing(l, &lo), Status::kInvalidInput);
  EXPECT_TRUE(pavise::surface_is_symmetric(pavise::default_surface()));
  pavise::SphericalCap off = pavise::default_surface();
  off.centre(1) = 0.01;
  EXPECT_FALSE(pavise::surface_is_symmetric(off));

  Pose s;
  EXPECT_EQ(pavise::shield_pose(static_cast<Arm>(2), JointVector::Zero(), &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::shield_pose(Arm::kLeft, q, &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::shield_pose(Arm::kLeft, JointVector::Zero(), nullptr), Status::kInvalidInput);
  pavise::ArmPoses ap;
  EXPECT_EQ(pavise::arm_poses(Arm::kLeft, q, &ap), Status::kInvalidInput);
  pavise::IkSolutions ik;
  ASSERT_EQ(pavise::shield_pose(Arm::kLeft, (JointVector() << 0.5, 0.3, 1.0, -1.0, 0.2, -0.8, 0.1).finished(), &s),
            Status::kOk);
  EXPECT_EQ(pavise::solve_ik(Arm::kLeft, s, -1.0, &ik), Status::kOutsideJointLimits);  // left roll >= -0.65
  EXPECT_EQ(pavise::solve_ik(Arm::kLeft, s, 1.0, &ik), Status::kOk);
  EXPECT_EQ(pavise::solve_ik(Arm::kLeft, s, nan, &ik), Status::kInvalidInput);
  EXPECT_EQ(pavise::solve_ik(static_cast<Arm>(9), s, 1.0, &ik), Status::kInvalidInput);
  EXPECT_TRUE(ik.solutions.empty());
  EXPECT_EQ(pavise::solve_ik(Arm::kLeft, s, 1.0, nullptr), Status::kInvalidInput);
  JointVector sel = JointVector::Constant(7.0);
  EXPECT_EQ(pavise::ik_selected(Arm::kLeft, s, -1.0, &sel), Status::kOutsideJointLimits);
  EXPECT_EQ(sel, JointVector::Constant(7.0));
}

}  // namespace
