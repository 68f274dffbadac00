// The runtime motion check on its own (no FCL; runs natively and under qemu-aarch64): known free and colliding
// configurations, bad input gets a status, the worst-case bounds are counted and hold, the sampling visits both ends
// with steps no shorter than the named bound, trajectory_max_speed bounds the real joint speeds. The comparison with
// the tables' FCL world is tests/host/test_motion_check_fcl.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <pavise/kinematics.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>
#include <pavise/trajectory.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

namespace {

using pavise::JointVector;
using pavise::Status;
namespace mm = pavise::motion_model;

JointVector jv(double a, double b, double c, double d, double e, double f, double g) {
  JointVector q;
  q << a, b, c, d, e, f, g;
  return q;
}

Status check(const JointVector& q, pavise::MotionWork* w = nullptr) {
  pavise_test::NoHeapScope no_heap;
  return pavise::check_configuration(q, w);
}

struct Rng {
  std::uint64_t s;
  double u(double lo, double hi) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  JointVector config() {
    JointVector q;
    for (int j = 0; j < pavise::kArmJoints; ++j) q(j) = u(pavise::pr2::kSoftLower[j], pavise::pr2::kSoftUpper[j]);
    return q;
  }
};

// A straight segment in joint space over t in [0, 1]; records the times it is sampled at.
struct Segment {
  JointVector a, b;
  mutable double times[pavise::kMaxMotionSamples] = {};
  mutable std::uint32_t count = 0;
};
Status segment_sampler(const void* context, double t, JointVector* q) {
  const auto* s = static_cast<const Segment*>(context);
  if (s->count < pavise::kMaxMotionSamples) s->times[s->count++] = t;
  *q = s->a + t * (s->b - s->a);
  return Status::kOk;
}

pavise::MotionCheckResult check_segment(Segment& s, pavise::MotionCheckOptions o = {}) {
  s.count = 0;
  pavise::MotionCheckResult r;
  pavise_test::NoHeapScope no_heap;
  pavise::check_motion(&segment_sampler, &s, 1.0, (s.b - s.a).cwiseAbs(), o, &r);
  return r;
}

TEST(MotionCheck, HomeIsFreeAndKnownCollisionsAreCaught) {
  for (std::size_t i = 0; i < pavise::table_count(); ++i) {
    const JointVector home = pavise::table_home(*pavise::table_at(i));
    EXPECT_EQ(check(home), Status::kOk) << pavise::table_at(i)->name;
  }
  EXPECT_EQ(check(jv(0.5, 0.3, -1.57, -2.1, 0, -0.1, 0)), Status::kInCollision);  // forearm through the torso
  EXPECT_EQ(check(jv(0, -0.35, 0, -1.9, 0, -1.2, 0)), Status::kInCollision);      // shield inside the head
  // The shield's axis points at the left shoulder sphere, which it touches (1.04 mm and 0.10 mm deep: point to
  // cylinder distance). Once missed: the cylinder's support point, computed for a nearly axial direction, left the
  // cylinder and GJK's lower bound with it.
  EXPECT_EQ(check(jv(0.01984896667659708, 0.32026617757582876, -1.1381288811685994, -1.5541289184529958,
                     -0.46455392672491547, -1.67254010497193, -0.55747853344497589)),
            Status::kInCollision);
  EXPECT_EQ(check(jv(0.2700151216347475, 0.24097141191246696, -0.79429060931451945, -1.4398083466204037,
                     -0.69430395640437537, -1.9484265854424563, 2.5384071702931523)),
            Status::kInCollision);
  // The clearance of a free configuration is a proven lower bound, within the cap.
  double c = -1.0;
  std::int32_t pair = 7;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::configuration_clearance(pavise::table_home(pavise::default_table()), 0.05, &c, &pair),
              Status::kOk);
  }
  EXPECT_GT(c, 0.0);
  EXPECT_LE(c, 0.05);
  EXPECT_EQ(pair, -1);
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::configuration_clearance(jv(0.5, 0.3, -1.57, -2.1, 0, -0.1, 0), 0.05, &c, &pair),
              Status::kInCollision);
  }
  ASSERT_GE(pair, 0);
  ASSERT_LT(pair, mm::kPairCount);
}

TEST(MotionCheck, BadInputGetsAStatus) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  JointVector q = pavise::table_home(pavise::default_table());
  for (double bad : {nan, inf, -inf, 1e4}) {
    JointVector b = q;
    b(3) = bad;
    EXPECT_EQ(check(b), Status::kInvalidInput) << bad;
  }
  double c = 0.0;
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_EQ(pavise::configuration_clearance(q, 0.05, nullptr), Status::kInvalidInput);
    EXPECT_EQ(pavise::configuration_clearance(q, -0.01, &c), Status::kInvalidInput);
    EXPECT_EQ(pavise::configuration_clearance(q, nan, &c), Status::kInvalidInput);
    EXPECT_EQ(pavise::configuration_clearance(q, 2.0, &c), Status::kInvalidInput);
  }
  static Segment s;
  s.a = s.b = q;
  const JointVector speed = JointVector::Constant(0.1);
  pavise::MotionCheckResult r;
  pavise::MotionCheckOptions o;
  auto run = [&](pavise::MotionSampler f, double duration, const JointVector& v, pavise::MotionCheckOptions opt) {
    pavise_test::NoHeapScope no_heap;
    return pavise::check_motion(f, &s, duration, v, opt, &r);
  };
  EXPECT_EQ(run(&segment_sampler, 1.0, speed, o), Status::kOk);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_EQ(run(nullptr, 1.0, speed, o), Status::kInvalidInput);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  for (double d : {-1.0, nan, inf, pavise::kMaxMotionDuration * 2})
    EXPECT_EQ(run(&segment_sampler, d, speed, o), Status::kInvalidInput) << d;
  for (double v : {-0.1, nan, inf, pavise::kMaxJointSpeed * 2}) {
    JointVector bad = speed;
    bad(2) = v;
    EXPECT_EQ(run(&segment_sampler, 1.0, bad, o), Status::kInvalidInput) << v;
  }
  for (double cap : {-0.1, nan, pavise::kMaxClearanceCap * 2}) {
    pavise::MotionCheckOptions bad;
    bad.clearance_cap = cap;
    EXPECT_EQ(run(&segment_sampler, 1.0, speed, bad), Status::kInvalidInput) << cap;
  }
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_EQ(pavise::check_motion(&segment_sampler, &s, 1.0, speed, o, nullptr), Status::kInvalidInput);
  }
  // The sampler's own status is passed on; a sampler that returns NaN joints is invalid input.
  auto refuse = [](const void*, double, JointVector*) { return Status::kOutsideJointLimits; };
  EXPECT_EQ(run(+refuse, 1.0, speed, o), Status::kOutsideJointLimits);
  auto nan_joints = [](const void*, double, JointVector* out) {
    *out = JointVector::Constant(std::numeric_limits<double>::quiet_NaN());
    return Status::kOk;
  };
  EXPECT_EQ(run(+nan_joints, 1.0, speed, o), Status::kInvalidInput);
  // A malformed trajectory.
  static pavise::Trajectory empty;
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_EQ(pavise::check_trajectory(empty, o, &r), Status::kInvalidInput);
    EXPECT_EQ(pavise::check_trajectory(empty, o, nullptr), Status::kInvalidInput);
  }
}

TEST(MotionCheck, TooLongAMotionIsRefusedBeforeAnySample) {
  JointVector q = pavise::table_home(pavise::default_table());
  static Segment s;
  s.a = s.b = q;
  const JointVector speed = pavise::robot::velocity_limit();
  const double v = pavise::motion_speed_bound(speed);
  // The smallest duration whose worst case no longer fits, and one just short of it.
  const double too_long = (pavise::kMaxMotionSamples - 1) * 2.0 * mm::kMargin / v * (1 + 1e-9);
  ASSERT_GT(pavise::motion_sample_bound(too_long, v), pavise::kMaxMotionSamples);
  ASSERT_LE(pavise::motion_sample_bound(too_long * (1 - 1e-6), v), pavise::kMaxMotionSamples);
  pavise::MotionCheckResult r;
  {
    pavise_test::NoHeapScope no_heap;
    pavise::check_motion(&segment_sampler, &s, too_long, speed, pavise::MotionCheckOptions{}, &r);
  }
  EXPECT_EQ(r.status, Status::kBudgetExhausted);
  EXPECT_EQ(r.work.samples, 0u);
  EXPECT_EQ(r.speed_bound, v);
  EXPECT_GT(r.sample_bound, pavise::kMaxMotionSamples);
  EXPECT_EQ(s.count, 0u);
  {
    pavise_test::NoHeapScope no_heap;
    pavise::check_motion(&segment_sampler, &s, too_long * (1 - 1e-6), speed, pavise::MotionCheckOptions{}, &r);
  }
  EXPECT_EQ(r.status, Status::kOk);  // a resting arm at home: free, sampled far fewer times than the bound
  EXPECT_LE(r.work.samples, r.sample_bound);
}

TEST(MotionCheck, BoundsAreNamedAndConsistent) {
  EXPECT_EQ(pavise::kMotionPairs,
            static_cast<std::uint32_t>(mm::kPairCount > mm::kTwoArmPairCount ? mm::kPairCount : mm::kTwoArmPairCount));
  EXPECT_EQ(pavise::kMaxMotionPairTests, static_cast<std::uint64_t>(pavise::kMaxMotionSamples) * pavise::kMotionPairs);
  JointVector v = JointVector::Zero();
  EXPECT_EQ(pavise::motion_speed_bound(v), 0.0);
  // Pair speeds never exceed the generator's whole-arm bound sum_j R_j |v_j|, and each joint contributes.
  double sum = 0.0;
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    v(j) = 0.5 + j;
    sum += mm::kJointReach[j] * (0.5 + j);
    JointVector one = JointVector::Zero();
    one(j) = 1.0;
    EXPECT_GT(pavise::motion_speed_bound(one), 0.0) << j;
    EXPECT_LE(pavise::motion_speed_bound(one), mm::kJointReach[j]) << j;
  }
  EXPECT_LE(pavise::motion_speed_bound(v), sum);
  EXPECT_GT(pavise::motion_speed_bound(v), 0.5 * sum);
  EXPECT_EQ(pavise::motion_sample_bound(0.0, 5.0), 2u);
  EXPECT_EQ(pavise::motion_sample_bound(1.0, 0.0), 2u);
  EXPECT_EQ(pavise::motion_sample_bound(1.0, 2.0 * mm::kMargin * 10.0), 12u);
  EXPECT_EQ(pavise::motion_sample_bound(-1.0, 1.0), 0xFFFFFFFFu);
}

TEST(MotionCheck, SamplingCoversBothEndsWithBoundedSteps) {
  // Over random segments: the first sample at 0, the last at the end (unless a collision stopped it), increasing
  // times, every step but the last at least 2 margin / V, and the counted work within the named bounds.
  Rng rng{pavise_test::seed() ^ 0x51};
  const std::size_t n = pavise_test::cases(400);
  static Segment s;
  std::size_t free = 0;
  for (std::size_t i = 0; i < n; ++i) {
    s.a = rng.config();
    const double span = i % 4 == 0 ? 1.0 : 0.2;
    for (int j = 0; j < pavise::kArmJoints; ++j)
      s.b(j) =
          std::fmin(std::fmax(s.a(j) + rng.u(-span, span), pavise::pr2::kSoftLower[j]), pavise::pr2::kSoftUpper[j]);
    const pavise::MotionCheckResult r = check_segment(s);
    ASSERT_TRUE(r.status == Status::kOk || r.status == Status::kInCollision) << pavise::to_string(r.status);
    ASSERT_EQ(r.work.samples, s.count);
    ASSERT_LE(r.work.samples, r.sample_bound);
    ASSERT_LE(r.sample_bound, pavise::kMaxMotionSamples);
    ASSERT_LE(r.work.pair_tests, static_cast<std::uint64_t>(r.work.samples) * pavise::kMotionPairs);
    ASSERT_LE(r.work.gjk_iterations, static_cast<std::uint64_t>(r.work.exact_tests) * pavise::kMaxGjkIterations);
    ASSERT_LE(r.work.exact_tests, r.work.capsule_tests);
    ASSERT_GE(s.count, 1u);
    EXPECT_EQ(s.times[0], 0.0);
    const double min_step = 2.0 * mm::kMargin / r.speed_bound;
    for (std::uint32_t k = 1; k < s.count; ++k) {
      ASSERT_GT(s.times[k], s.times[k - 1]);
      if (k + 1 < s.count || r.status == Status::kInCollision) {
        ASSERT_GE(s.times[k] - s.times[k - 1], min_step * (1 - 1e-12));
      }
    }
    if (r.status == Status::kOk) {
      ++free;
      EXPECT_EQ(s.times[s.count - 1], 1.0);
      EXPECT_GE(r.min_clearance, 0.0);
    } else {
      // The reported sample is the last one taken, and it collides on its own.
      EXPECT_EQ(r.collision_time, s.times[s.count - 1]);
      EXPECT_EQ(check(s.a + r.collision_time * (s.b - s.a)), Status::kInCollision);
      EXPECT_GE(r.pair, 0);
    }
    // Deterministic: the same answer and the same samples again.
    const std::uint32_t count = s.count;
    const pavise::MotionCheckResult again = check_segment(s);
    EXPECT_EQ(again.status, r.status);
    EXPECT_EQ(again.work.samples, r.work.samples);
    EXPECT_EQ(s.count, count);
  }
  EXPECT_GT(free, n / 10);
  EXPECT_LT(free, n);
}

TEST(MotionCheck, AStationaryMotionIsTheConfigurationCheck) {
  Rng rng{pavise_test::seed() ^ 0x52};
  static Segment s;
  for (std::size_t i = 0; i < pavise_test::cases(300); ++i) {
    s.a = s.b = rng.config();
    pavise::MotionCheckResult r;
    {
      pavise_test::NoHeapScope no_heap;
      pavise::check_motion(&segment_sampler, &s, 2.0, JointVector::Zero(), pavise::MotionCheckOptions{}, &r);
    }
    EXPECT_EQ(r.status, check(s.a));
    EXPECT_LE(r.work.samples, 2u);
  }
}

TEST(MotionCheck, TrajectoryMaxSpeedBoundsPlannedTrajectories) {
  // The speed bound check_trajectory relies on: no joint of a time_path trajectory moves faster than its largest
  // cruise velocity (dense sampling of planned trajectories), and the check of a plan ends with a definite answer.
  const pavise::Table& t = pavise::default_table();
  Rng rng{pavise_test::seed() ^ 0x53};
  static pavise::Trajectory tr;
  const pavise::JointMap jm = pavise::ik_joint_map_of(t.spec);
  std::size_t accepted = 0, checked = 0;
  for (std::size_t i = 0; i < pavise_test::cases(60); ++i) {
    // A random covered-region attractor path: home -> a random stored waypoint chain is enough to exercise blends.
    const std::uint32_t region = static_cast<std::uint32_t>(rng.u(0.0, t.region_count - 1e-9));
    const pavise::TableRegion& reg = t.regions[region];
    JointVector pts[pavise::kMaxTrajectoryWaypoints];
    std::size_t count = 0;
    pts[count++] = pavise::table_home(t);
    for (std::uint32_t k = 0; k < reg.path_count && count < pavise::kMaxTrajectoryWaypoints; ++k) {
      for (int j = 0; j < pavise::kArmJoints; ++j) pts[count](j) = t.waypoints[(reg.path_first + k) * 7 + j];
      ++count;
    }
    if (count < 2) {  // a straight stored path: home -> the attractor's configuration, the short way
      JointVector q;
      if (jm.fn(jm.context, pavise::LatticeState::from_key(reg.attractor), &q) != Status::kOk) continue;
      pts[count++] = pavise::robot::unwrap_toward(pts[0], q);
    }
    pavise::JointLimits lim{pavise::robot::moveit_max_velocity(), pavise::robot::moveit_max_acceleration()};
    ASSERT_EQ(pavise::time_path(pts, count, lim, pavise::TimingOptions{}, &tr), Status::kOk);
    JointVector vmax;
    pavise::MotionCheckResult r;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::trajectory_max_speed(tr, &vmax), Status::kOk);
      pavise::check_trajectory(tr, pavise::MotionCheckOptions{}, &r);
    }
    for (int j = 0; j < pavise::kArmJoints; ++j) ASSERT_LE(vmax(j), lim.max_velocity(j) * (1 + 1e-12));
    for (double time = 0.0; time <= tr.duration; time += tr.duration / 2000.0) {
      pavise::TrajectorySample smp;
      ASSERT_EQ(pavise::sample(tr, time, &smp), Status::kOk);
      for (int j = 0; j < pavise::kArmJoints; ++j) ASSERT_LE(std::fabs(smp.velocity(j)), vmax(j) * (1 + 1e-12) + 1e-15);
    }
    ASSERT_TRUE(r.status == Status::kOk || r.status == Status::kInCollision) << pavise::to_string(r.status);
    EXPECT_LE(r.work.samples, r.sample_bound);
    ++checked;
    accepted += r.status == Status::kOk;
  }
  EXPECT_GT(checked, 0u);
  // Stored home paths were verified free by the generator: the runtime accepts nearly all of them.
  EXPECT_GE(accepted * 10, checked * 9);
}

}  // namespace
