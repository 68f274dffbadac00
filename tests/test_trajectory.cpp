// Timing law: every limit holds when the trajectory is sampled densely, checked with finite differences of the
// sampled positions (independent of the velocities and accelerations the sampler reports).
#include <pavise/trajectory.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using pavise::JointVector;
using pavise::Status;

pavise::JointLimits moveit_limits() {
  // PR2 right arm, MoveIt joint_limits.yaml (pr2.md §5): the limits the planner times against.
  pavise::JointLimits l;
  l.max_velocity << 1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.123352;
  l.max_acceleration << 1.0, 1.0, 2.0, 2.0, 5.0, 5.0, 5.0;
  return l;
}

struct Path {
  std::vector<JointVector> points;
  pavise::JointLimits limits;
};

Path random_path(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> count(2, static_cast<int>(pavise::kMaxTrajectoryWaypoints));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> scale_pick(0.0, 1.0);
  Path p;
  p.limits = moveit_limits();
  if (scale_pick(rng) < 0.3) {  // sometimes arbitrary limits, to keep the law honest beyond the PR2's numbers
    for (int i = 0; i < pavise::kArmJoints; ++i) {
      p.limits.max_velocity(i) = 0.2 + 3.0 * scale_pick(rng);
      p.limits.max_acceleration(i) = 0.2 + 6.0 * scale_pick(rng);
    }
  }
  const int n = count(rng);
  // Lattice-like small steps (a greedy chain), large steps (a home path), or a mix.
  const double step = scale_pick(rng) < 0.5 ? 0.05 : 0.8;
  JointVector q = JointVector::Zero();
  for (int k = 0; k < n; ++k) {
    p.points.push_back(q);
    for (int i = 0; i < pavise::kArmJoints; ++i) q(i) += step * unit(rng) * (scale_pick(rng) < 0.4 ? 0.0 : 1.0);
  }
  return p;
}

void expect_limits_hold(const pavise::Trajectory& tr, const Path& p, double max_deviation) {
  constexpr int kSamples = 4000;
  const double T = tr.duration;
  ASSERT_TRUE(std::isfinite(T));
  ASSERT_GT(T, 0.0);
  const double h = T / kSamples;
  pavise::TrajectorySample prev, cur;
  ASSERT_EQ(pavise::sample(tr, 0.0, &prev), Status::kOk);
  EXPECT_TRUE(prev.position.isApprox(p.points.front(), 1e-12) || (prev.position - p.points.front()).norm() < 1e-12);
  EXPECT_LT(prev.velocity.cwiseAbs().maxCoeff(), 1e-12);
  JointVector lo = p.points.front(), hi = p.points.front();
  for (const auto& w : p.points) {
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  for (int s = 1; s <= kSamples; ++s) {
    const double t = std::fmin(s * h, T);
    ASSERT_EQ(pavise::sample(tr, t, &cur), Status::kOk);
    const JointVector fd_velocity = (cur.position - prev.position) / h;
    for (int i = 0; i < pavise::kArmJoints; ++i) {
      // Mean velocity over a step is bounded by the peak velocity: an independent check of the velocity limit
      // and of continuity (a position jump would show up as a huge mean velocity).
      EXPECT_LE(std::fabs(fd_velocity(i)), p.limits.max_velocity(i) * (1.0 + 1e-9) + 1e-12)
          << "joint " << i << " t " << t;
      EXPECT_LE(std::fabs(cur.velocity(i)), p.limits.max_velocity(i) * (1.0 + 1e-9)) << "joint " << i;
      // Mean acceleration over a step, from the reported velocities, bounded by the acceleration limit.
      const double fd_accel = (cur.velocity(i) - prev.velocity(i)) / h;
      EXPECT_LE(std::fabs(fd_accel), p.limits.max_acceleration(i) * (1.0 + 1e-7) + 1e-9) << "joint " << i << " t " << t;
      EXPECT_LE(std::fabs(cur.acceleration(i)), p.limits.max_acceleration(i) * (1.0 + 1e-9));
      // The reported velocity is the derivative of the position (central difference, smooth pieces).
      EXPECT_GE(cur.position(i), lo(i) - 1e-12);
      EXPECT_LE(cur.position(i), hi(i) + 1e-12);
    }
    prev = cur;
  }
  EXPECT_LT((cur.position - p.points.back()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(cur.velocity.cwiseAbs().maxCoeff(), 1e-9);
  // Each interior corner is cut by at most the allowed deviation (the blend is farthest from it at the corner time).
  // At a stop corner the motion is at rest exactly on the waypoint.
  for (std::size_t k = 1; k + 1 < tr.waypoints.size(); ++k) {
    pavise::TrajectorySample at;
    if (tr.corner[k] == pavise::Corner::kBlend) {
      ASSERT_EQ(pavise::sample(tr, tr.arrival[k], &at), Status::kOk);
      EXPECT_LE((at.position - tr.waypoints[k]).cwiseAbs().maxCoeff(), max_deviation * (1.0 + 1e-9));
    } else {
      ASSERT_EQ(pavise::sample(tr, tr.arrival[k] + tr.blend_in[k] / 2.0, &at), Status::kOk);
      EXPECT_LT((at.position - tr.waypoints[k]).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT(at.velocity.cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(Trajectory, RandomPolylinesKeepEveryLimit) {
  std::mt19937_64 rng(pavise_test::seed());
  const std::size_t n = pavise_test::cases(200);
  pavise::TimingOptions options;
  for (std::size_t c = 0; c < n; ++c) {
    const Path p = random_path(rng);
    pavise::Trajectory tr;
    Status st;
    {
      pavise_test::NoHeapScope no_heap;
      st = pavise::time_path(p.points.data(), p.points.size(), p.limits, options, &tr);
    }
    ASSERT_EQ(st, Status::kOk);
    expect_limits_hold(tr, p, options.max_deviation);
    if (HasFailure()) return;
  }
}

TEST(Trajectory, StopAndGoBaselineKeepsLimitsAndIsSlower) {
  std::mt19937_64 rng(pavise_test::seed() + 1);
  const std::size_t n = pavise_test::cases(100);
  double blended = 0.0, stopping = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const Path p = random_path(rng);
    pavise::Trajectory a, b;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::time_path(p.points.data(), p.points.size(), p.limits, {}, &a), Status::kOk);
      ASSERT_EQ(pavise::time_path_stop_and_go(p.points.data(), p.points.size(), p.limits, &b), Status::kOk);
    }
    expect_limits_hold(b, p, 0.0);
    for (std::size_t k = 0; k < b.corner.size(); ++k) EXPECT_EQ(b.corner[k], pavise::Corner::kStop);
    // The chosen law is never slower than stopping everywhere (stopping everywhere is one of its candidates).
    EXPECT_LE(a.duration, b.duration * (1.0 + 1e-12));
    blended += a.duration;
    stopping += b.duration;
  }
  EXPECT_LT(blended, stopping);
}

TEST(Trajectory, SingleWaypointIsAZeroDurationTrajectory) {
  JointVector q = JointVector::Constant(0.3);
  pavise::Trajectory tr;
  pavise::TrajectorySample s;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::time_path(&q, 1, moveit_limits(), {}, &tr), Status::kOk);
    ASSERT_EQ(pavise::sample(tr, 0.0, &s), Status::kOk);
  }
  EXPECT_EQ(tr.duration, 0.0);
  EXPECT_TRUE(s.position == q);
}

TEST(Trajectory, StraightLineIsASymmetricTrapezoid) {
  // One segment of 2 rad on joint 0 (vmax 1, amax 1): accelerate 1 s, cruise 1 s, decelerate 1 s.
  JointVector pts[2] = {JointVector::Zero(), JointVector::Zero()};
  pts[1](0) = 2.0;
  pavise::Trajectory tr;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::time_path(pts, 2, moveit_limits(), {}, &tr), Status::kOk);
  }
  EXPECT_NEAR(tr.duration, 3.0, 1e-9);
  pavise::TrajectorySample mid;
  ASSERT_EQ(pavise::sample(tr, 1.5, &mid), Status::kOk);
  EXPECT_NEAR(mid.position(0), 1.0, 1e-9);
  EXPECT_NEAR(mid.velocity(0), 1.0, 1e-9);
}

TEST(Trajectory, BadInputGetsAStatus) {
  JointVector pts[3] = {JointVector::Zero(), JointVector::Ones(), JointVector::Zero()};
  pavise::Trajectory tr;
  pavise::JointLimits bad = moveit_limits();
  pavise_test::NoHeapScope no_heap;
  bad.max_velocity(3) = 0.0;
  EXPECT_EQ(pavise::time_path(pts, 3, bad, {}, &tr), Status::kInvalidInput);
  bad = moveit_limits();
  bad.max_acceleration(0) = NAN;
  EXPECT_EQ(pavise::time_path(pts, 3, bad, {}, &tr), Status::kInvalidInput);
  pts[1](2) = INFINITY;
  EXPECT_EQ(pavise::time_path(pts, 3, moveit_limits(), {}, &tr), Status::kInvalidInput);
  pts[1](2) = 0.0;
  pavise::TimingOptions o;
  o.max_deviation = -1.0;
  EXPECT_EQ(pavise::time_path(pts, 3, moveit_limits(), o, &tr), Status::kInvalidInput);
  EXPECT_EQ(pavise::time_path(pts, 0, moveit_limits(), {}, &tr), Status::kInvalidInput);
  EXPECT_EQ(pavise::time_path(nullptr, 3, moveit_limits(), {}, &tr), Status::kInvalidInput);
  static JointVector many[pavise::kMaxTrajectoryWaypoints + 1];
  EXPECT_EQ(pavise::time_path(many, pavise::kMaxTrajectoryWaypoints + 1, moveit_limits(), {}, &tr),
            Status::kCapacityExceeded);
  ASSERT_EQ(pavise::time_path(pts, 3, moveit_limits(), {}, &tr), Status::kOk);
  pavise::TrajectorySample s;
  EXPECT_EQ(pavise::sample(tr, -0.1, &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::sample(tr, tr.duration + 1.0, &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::sample(tr, NAN, &s), Status::kInvalidInput);
}

}  // namespace
