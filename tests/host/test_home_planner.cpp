// Home planner (host_tools/lib/home_planner.*): straight segments, RRTConnect paths verified against the collision
// world at (and below) its 1 cm motion bound, goal unwrapping on the continuous joints, determinism (repeat, threads,
// a second process), input errors, and the time-based baseline. Random pair statistics: run with --cases=N.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <pavise/robot.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cases.hpp"
#include "collision_world.hpp"
#include "home_planner.hpp"

namespace {

using pavise_host::ArmConfig;
using pavise_host::CollisionWorld;
using pavise_host::HomePath;
using pavise_host::HomePathStatus;
using pavise_host::PlannerOptions;

const CollisionWorld& world() {
  static const CollisionWorld w{[] {
    pavise_host::CollisionWorldOptions o;
    o.acm_source = pavise_host::AcmSource::kFile;
    return o;
  }()};
  return w;
}

bool same_bits(const ArmConfig& a, const ArmConfig& b) {
  for (int j = 0; j < pavise_host::kArmJoints; ++j) {
    if (std::memcmp(&a(j), &b(j), sizeof(double)) != 0) return false;
  }
  return true;
}

ArmConfig random_valid(std::uint64_t& st) {
  const CollisionWorld& w = world();
  for (int k = 0; k < 10000; ++k) {
    const ArmConfig q = pavise_host::sample_config(st, w.lower_limits(), w.upper_limits());
    if (w.is_valid(q)) return q;
  }
  ADD_FAILURE() << "no valid configuration sampled";
  return ArmConfig::Zero();
}

struct Pair {
  ArmConfig start, goal;
};

//! The first seeded random pair of valid configurations whose straight segment collides (after unwrapping).
Pair colliding_pair(std::uint64_t salt) {
  std::uint64_t st = pavise_test::seed() ^ salt;
  for (int k = 0; k < 1000; ++k) {
    const ArmConfig a = random_valid(st), b = random_valid(st);
    if (!world().is_segment_valid(a, pavise_host::unwrap_goal(a, b))) return {a, b};
  }
  ADD_FAILURE() << "no colliding pair found";
  return {};
}

//! Between-state touches of the padded model found by a 4x denser re-check (informational, not a failure: the 1 cm
//! bound only promises that no point moves more than 1 cm between checked states, and the URDF padding is 1 cm).
struct DenseStats {
  std::size_t segments = 0, touching = 0;
  double deepest = 0.0;  //!< largest penetration of the padded model at a dense state [m]
};

//! Independent check of a returned path: exact end points, soft limits on non-continuous joints, and every segment
//! valid at every state t = i/N (all of them, in order), N recomputed here from the joint reach and the resolution.
void expect_verified(const HomePath& p, const ArmConfig& start, DenseStats* dense = nullptr) {
  const CollisionWorld& w = world();
  ASSERT_TRUE(p.ok()) << to_string(p.status);
  ASSERT_GE(p.waypoints.size(), 2u);
  EXPECT_TRUE(same_bits(p.waypoints.front(), start));
  EXPECT_TRUE(same_bits(p.waypoints.back(), p.goal_unwrapped));
  double len = 0.0;
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) {
    const ArmConfig& q = p.waypoints[i];
    for (int j = 0; j < pavise_host::kArmJoints; ++j) {
      if (pavise::robot::is_continuous(j)) continue;
      EXPECT_GE(q(j), w.lower_limits()(j));
      EXPECT_LE(q(j), w.upper_limits()(j));
    }
    if (i == 0) continue;
    const ArmConfig& a = p.waypoints[i - 1];
    EXPECT_FALSE(same_bits(a, q)) << "repeated waypoint " << i;
    len += (q - a).norm();
    const pavise_host::SegmentReport r = w.check_segment(a, q, true);
    EXPECT_TRUE(r.valid) << "segment " << i;
    double bound = 0.0;
    for (int j = 0; j < pavise_host::kArmJoints; ++j) bound += std::fabs(q(j) - a(j)) * w.joint_reach()(j);
    const int n = std::max(1, static_cast<int>(std::ceil(bound / w.options().motion_resolution)));
    EXPECT_EQ(n, r.steps);
    EXPECT_LE(bound / n, w.options().motion_resolution * (1.0 + 1e-12));
    const ArmConfig d = q - a;
    for (int s = 0; s <= n; ++s) {
      const ArmConfig x = s == n ? q : ArmConfig(a + d * (static_cast<double>(s) / static_cast<double>(n)));
      EXPECT_TRUE(w.is_valid(x)) << "segment " << i << " state " << s << "/" << n;
    }
    if (dense == nullptr) continue;
    ++dense->segments;
    bool touched = false;
    for (int s = 0; s <= 4 * n; ++s) {
      const ArmConfig x = a + d * (static_cast<double>(s) / static_cast<double>(4 * n));
      if (w.is_valid(x)) continue;
      touched = true;
      dense->deepest = std::max(dense->deepest, -w.min_distance(x));
    }
    if (touched) ++dense->touching;
  }
  EXPECT_NEAR(len, p.length, 1e-9);
}

void expect_goal_unwrapped(const ArmConfig& start, const ArmConfig& goal, const ArmConfig& gu) {
  for (int j = 0; j < pavise_host::kArmJoints; ++j) {
    if (!pavise::robot::is_continuous(j)) {
      EXPECT_EQ(gu(j), goal(j));
      continue;
    }
    const double turns = (goal(j) - gu(j)) / pavise::robot::kTwoPi;
    EXPECT_NEAR(turns, std::round(turns), 1e-12);
    EXPECT_LE(std::fabs(gu(j) - start(j)), pavise::robot::kPi + 1e-12);
  }
}

TEST(HomePlanner, FreeStraightSegmentGivesTwoWaypoints) {
  std::uint64_t st = pavise_test::seed() ^ 0x51;
  int found = 0;
  for (int k = 0; k < 200 && found < 5; ++k) {
    const ArmConfig a = random_valid(st);
    ArmConfig b = a;
    b(1) += 0.05;
    b(3) -= 0.05;
    b(6) += 0.3;
    if (b(1) > world().upper_limits()(1) || b(3) < world().lower_limits()(3)) continue;
    if (!world().is_segment_valid(a, b)) continue;
    ++found;
    const HomePath p = pavise_host::plan_joint_path(world(), a, b);
    expect_verified(p, a);
    EXPECT_TRUE(p.straight);
    ASSERT_EQ(p.waypoints.size(), 2u);
    EXPECT_TRUE(same_bits(p.waypoints[1], b));
    EXPECT_EQ(p.iterations, 0u);
    EXPECT_EQ(p.raw_waypoints, 0u);
  }
  EXPECT_EQ(found, 5);
}

TEST(HomePlanner, CollidingStraightSegmentGetsVerifiedPath) {
  for (std::uint64_t salt : {0x61u, 0x62u, 0x63u}) {
    const Pair c = colliding_pair(salt);
    const HomePath p = pavise_host::plan_joint_path(world(), c.start, c.goal);
    expect_verified(p, c.start);
    expect_goal_unwrapped(c.start, c.goal, p.goal_unwrapped);
    EXPECT_FALSE(p.straight);
    EXPECT_GE(p.waypoints.size(), 3u);  // the straight segment collides
    EXPECT_GT(p.iterations, 0u);
    EXPECT_GT(p.raw_waypoints, 0u);
    EXPECT_GT(p.collision_checks, 0u);
  }
}

TEST(HomePlanner, ContinuousJointsTakeTheShortWay) {
  const ArmConfig a = (ArmConfig() << -0.4, 0.6, 0.0, -2.05, 3.0, -0.1, -3.0).finished();
  const ArmConfig b = (ArmConfig() << -0.4, 0.6, 0.0, -2.05, -3.0, -0.1, 3.0).finished();
  ASSERT_TRUE(world().is_valid(a));
  const ArmConfig gu = pavise_host::unwrap_goal(a, b);
  EXPECT_NEAR(gu(4), 2.0 * pavise::robot::kPi - 3.0, 1e-15);
  EXPECT_NEAR(gu(6), -2.0 * pavise::robot::kPi + 3.0, 1e-15);
  expect_goal_unwrapped(a, b, gu);
  const HomePath p = pavise_host::plan_joint_path(world(), a, b);
  expect_verified(p, a);
  EXPECT_TRUE(same_bits(p.goal_unwrapped, gu));
  EXPECT_LT(p.length, 0.6);  // 2 x (2 pi - 6) = 0.57 the short way, 12 the long way
  // No turn needed: the goal is returned bit for bit.
  EXPECT_TRUE(same_bits(pavise_host::unwrap_goal(a, a), a));
  PlannerOptions keep;
  keep.unwrap_continuous = false;
  const HomePath q = pavise_host::plan_joint_path(world(), a, b, keep);
  ASSERT_TRUE(q.ok());
  EXPECT_TRUE(same_bits(q.goal_unwrapped, b));
  EXPECT_GT(q.length, 8.0);
}

std::uint64_t digest_of(const HomePath& p) {
  // Everything deterministic goes in: path bits and the work counters.
  std::uint64_t h = pavise_host::path_digest(p.waypoints);
  h ^= p.iterations * 0x9E3779B97F4A7C15ULL;
  h ^= p.collision_checks * 0xC2B2AE3D27D4EB4FULL;
  h ^= static_cast<std::uint64_t>(p.raw_waypoints) << 48;
  return h;
}

TEST(HomePlanner, RepeatedAndConcurrentCallsAreBitIdentical) {
  const Pair c = colliding_pair(0x71);
  const HomePath ref = pavise_host::plan_joint_path(world(), c.start, c.goal);
  ASSERT_TRUE(ref.ok());
  ASSERT_FALSE(ref.straight);
  const std::uint64_t d = digest_of(ref);
  EXPECT_EQ(digest_of(pavise_host::plan_joint_path(world(), c.start, c.goal)), d);

  constexpr int kThreads = 4;
  std::vector<std::uint64_t> got(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::uint64_t h = 0;
      for (int r = 0; r < 2; ++r) h ^= digest_of(pavise_host::plan_joint_path(world(), c.start, c.goal)) + r;
      got[static_cast<std::size_t>(t)] = h;
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(got[static_cast<std::size_t>(t)], d ^ (d + 1)) << "thread " << t;

  // The seed is really used: another seed gives another RRTConnect path (and is itself reproducible).
  PlannerOptions o2;
  o2.seed = 2;
  const HomePath other = pavise_host::plan_joint_path(world(), c.start, c.goal, o2);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(digest_of(other), d);
  EXPECT_EQ(digest_of(pavise_host::plan_joint_path(world(), c.start, c.goal, o2)), digest_of(other));
}

constexpr const char* kDigestEnv = "PAVISE_HOME_PLANNER_DIGEST_FILE";

// Child side of SecondProcessGivesSameDigest: only active when the parent sets the environment variable.
TEST(HomePlannerChild, WriteDigest) {
  const char* out = std::getenv(kDigestEnv);
  if (out == nullptr) GTEST_SKIP() << "run by HomePlanner.SecondProcessGivesSameDigest";
  const Pair c = colliding_pair(0x71);
  std::ofstream(out) << digest_of(pavise_host::plan_joint_path(world(), c.start, c.goal)) << "\n";
}

TEST(HomePlanner, SecondProcessGivesSameDigest) {
  if (std::getenv(kDigestEnv) != nullptr) GTEST_SKIP() << "child process";
  const Pair c = colliding_pair(0x71);
  const std::uint64_t d = digest_of(pavise_host::plan_joint_path(world(), c.start, c.goal));
  char exe[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  ASSERT_GT(n, 0);
  const std::string file = testing::TempDir() + "home_planner_digest_" + std::to_string(getpid()) + ".txt";
  std::remove(file.c_str());
  const std::string cmd =
      std::string(kDigestEnv) + "='" + file + "' '" + exe +
      "' --gtest_filter=HomePlannerChild.WriteDigest --seed=" + std::to_string(pavise_test::seed()) +
      " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::uint64_t child = 0;
  std::ifstream(file) >> child;
  std::remove(file.c_str());
  EXPECT_EQ(child, d);
}

TEST(HomePlanner, InvalidInputsFailCleanly) {
  const CollisionWorld& w = world();
  const Pair c = colliding_pair(0x81);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto status = [&](const ArmConfig& a, const ArmConfig& b, const PlannerOptions& o = {}) {
    const HomePath p = pavise_host::plan_joint_path(w, a, b, o);
    EXPECT_TRUE(p.waypoints.empty() || p.ok());
    return p.status;
  };
  ArmConfig bad = c.start;
  bad(2) = nan;
  EXPECT_EQ(status(bad, c.goal), HomePathStatus::kInvalidInput);
  EXPECT_EQ(status(c.start, bad), HomePathStatus::kInvalidInput);
  bad = c.goal;
  bad(6) = inf;
  EXPECT_EQ(status(c.start, bad), HomePathStatus::kInvalidInput);
  bad = c.start;
  bad(1) = w.upper_limits()(1) + 1e-9;  // outside the soft limits: not clamped
  EXPECT_EQ(status(bad, c.goal), HomePathStatus::kInvalidInput);
  bad = c.start;
  bad(4) = 1e6;  // continuous, but absurd
  EXPECT_EQ(status(bad, c.goal), HomePathStatus::kInvalidInput);
  PlannerOptions o;
  o.range = nan;
  EXPECT_EQ(status(c.start, c.goal, o), HomePathStatus::kInvalidInput);

  std::uint64_t st = pavise_test::seed() ^ 0x82;
  ArmConfig hit = ArmConfig::Zero();
  for (int k = 0; k < 1000; ++k) {
    hit = pavise_host::sample_config(st, w.lower_limits(), w.upper_limits());
    if (!w.is_valid(hit)) break;
  }
  ASSERT_FALSE(w.is_valid(hit));
  EXPECT_EQ(status(hit, c.goal), HomePathStatus::kStartInCollision);
  EXPECT_EQ(status(c.start, hit), HomePathStatus::kGoalInCollision);

  // Deterministic failure: no iterations left.
  PlannerOptions none;
  none.max_iterations = 0;
  EXPECT_EQ(status(c.start, c.goal, none), HomePathStatus::kNoPath);
  // The wall-clock cap is reported as its own status (1 ns: always hit before the first iteration ends).
  PlannerOptions capped;
  capped.time_cap = 1e-9;
  EXPECT_EQ(status(c.start, c.goal, capped), HomePathStatus::kTimeCap);

  pavise_host::BaselineResult b = pavise_host::rrt_connect_baseline(w, c.start, bad);
  EXPECT_EQ(b.status, HomePathStatus::kInvalidInput);
  b = pavise_host::rrt_connect_baseline(w, hit, c.goal);
  EXPECT_EQ(b.status, HomePathStatus::kStartInCollision);
}

TEST(HomePlanner, BaselineFindsVerifiedPaths) {
  const CollisionWorld& w = world();
  for (std::uint64_t salt : {0x91u, 0x92u}) {
    const Pair c = colliding_pair(salt);
    PlannerOptions o;
    o.time_cap = 30.0;
    const pavise_host::BaselineResult b = pavise_host::rrt_connect_baseline(w, c.start, c.goal, o);
    ASSERT_EQ(b.status, HomePathStatus::kOk);
    const ArmConfig gu = pavise_host::unwrap_goal(c.start, c.goal);
    for (const auto* path : {&b.raw_path, &b.simplified_path}) {
      ASSERT_GE(path->size(), 3u);
      EXPECT_TRUE(same_bits(path->front(), c.start));
      EXPECT_TRUE(same_bits(path->back(), gu));
      for (std::size_t i = 1; i < path->size(); ++i) EXPECT_TRUE(w.is_segment_valid((*path)[i - 1], (*path)[i]));
    }
    EXPECT_LE(b.simplified_length, b.raw_length + 1e-9);
    EXPECT_GT(b.first_solution_us, 0.0);
    EXPECT_GE(b.with_shortcut_us, b.first_solution_us);
    std::printf(
        "baseline: first solution %.0f us (setup %.0f), with shortcut %.0f us, %zu -> %zu waypoints, "
        "length %.3f -> %.3f rad\n",
        b.first_solution_us, b.setup_us, b.with_shortcut_us, b.raw_waypoints, b.simplified_waypoints, b.raw_length,
        b.simplified_length);
  }
}

std::string timing(std::vector<double> v) {
  if (v.empty()) return "n 0";
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  char buf[160];
  std::snprintf(buf, sizeof buf, "n %zu mean %.0f us, median %.0f us, max %.0f us", v.size(),
                sum / static_cast<double>(v.size()), v[v.size() / 2], v.back());
  return buf;
}

// Every random valid pair plans and verifies; prints how many needed RRTConnect and how long they took, and the
// online baseline on the same pairs (figures: test_home_planner --gtest_filter=HomePlanner.RandomPairs --cases=N).
TEST(HomePlanner, RandomPairs) {
  const std::size_t n = pavise_test::cases(60);
  std::uint64_t st = pavise_test::seed() ^ 0xA1;
  std::size_t rrt = 0;
  double sum_us = 0.0, max_us = 0.0, sum_wp = 0.0, sum_it = 0.0, straight_us = 0.0;
  std::uint64_t max_it = 0;
  DenseStats dense;
  std::vector<double> base_first, base_short, base_first_rrt, base_short_rrt;
  for (std::size_t k = 0; k < n; ++k) {
    const ArmConfig a = random_valid(st), b = random_valid(st);
    const HomePath p = pavise_host::plan_joint_path(world(), a, b);
    PlannerOptions bo;
    bo.time_cap = 10.0;
    const pavise_host::BaselineResult base = pavise_host::rrt_connect_baseline(world(), a, b, bo);
    EXPECT_EQ(base.status, HomePathStatus::kOk);
    base_first.push_back(base.first_solution_us);
    base_short.push_back(base.with_shortcut_us);
    if (!p.straight) {
      base_first_rrt.push_back(base.first_solution_us);
      base_short_rrt.push_back(base.with_shortcut_us);
    }
    expect_verified(p, a, &dense);
    expect_goal_unwrapped(a, b, p.goal_unwrapped);
    if (p.straight) {
      straight_us += p.planning_time_us;
      continue;
    }
    ++rrt;
    sum_us += p.planning_time_us;
    max_us = std::max(max_us, p.planning_time_us);
    sum_wp += static_cast<double>(p.waypoints.size());
    sum_it += static_cast<double>(p.iterations);
    max_it = std::max(max_it, p.iterations);
  }
  const double m = rrt > 0 ? static_cast<double>(rrt) : 1.0;
  std::printf(
      "random valid pairs: %zu, straight %zu (mean %.0f us), RRTConnect %zu (%.1f %%): time mean %.0f us, "
      "max %.0f us; waypoints mean %.2f; iterations mean %.1f, max %llu\n",
      n, n - rrt, straight_us / std::max<double>(1.0, static_cast<double>(n - rrt)), rrt,
      100.0 * static_cast<double>(rrt) / static_cast<double>(n), sum_us / m, max_us, sum_wp / m, sum_it / m,
      static_cast<unsigned long long>(max_it));
  std::printf("baseline RRTConnect, all pairs: first solution %s; with shortcut %s\n", timing(base_first).c_str(),
              timing(base_short).c_str());
  std::printf("baseline RRTConnect, pairs needing RRT: first solution %s; with shortcut %s\n",
              timing(base_first_rrt).c_str(), timing(base_short_rrt).c_str());
  std::printf("4x dense re-check: %zu of %zu segments touch the padded model between checked states, deepest %.2f mm\n",
              dense.touching, dense.segments, 1e3 * dense.deepest);
}

}  // namespace
