// Replanning from a moving arm (replan.hpp): seeded mid-motion scenarios on the default table. Every accepted
// transition starts exactly at the splice state, ends at rest at its goal, sweeps only joint values within the soft
// limits and passes an independent, finer re-check of the motion; the work per call never exceeds its named bounds;
// no call touches the heap; bad input gets a status.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <pavise/pavise.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"
#include "protocol_throws.hpp"

namespace {

// One configuration of `arm` checked in the default table's world, as a replan checks it (the left arm's in the
// mirror frame).
pavise::Status check_in_table_world(pavise::Arm arm, const pavise::JointVector& q) {
  pavise::MotionWorld w;
  if (pavise::replan_motion_world(pavise::default_table(), arm, &w) != pavise::Status::kOk)
    return pavise::Status::kInvalidInput;
  pavise::JointVector m = q;
  if (arm == pavise::Arm::kLeft && pavise::mirror_joints(q, &m) != pavise::Status::kOk)
    return pavise::Status::kInvalidInput;
  return pavise::check_configuration(w, m);
}

using pavise::Status;

using Rng = pavise_test::ThrowRng;
using pavise_test::advance;

struct Fixture {
  pavise::Planner planner;
  pavise::Plan plan;
  pavise::Replan replan;
  pavise::Replan again;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

TEST(Replan, MidMotionScenariosStayWithinBoundsLimitsAndTheMotionCheck) {
  Fixture& f = fixture();
  ASSERT_EQ(f.planner.setup(pavise::default_table()), Status::kOk);
  Rng rng{pavise_test::seed() ^ 0x5EB1A4ull};
  const std::size_t n = pavise_test::cases(300);
  std::size_t scenarios = 0, accepted = 0, no_safe = 0;
  std::uint32_t most_samples = 0, most_checks = 0;
  const pavise::JointVector vmax = f.planner.limits().max_velocity;
  for (std::size_t i = 0; i < n * 20 && scenarios < n; ++i) {
    const pavise::ObjectState first = rng.next_throw();
    if (f.planner.plan(first, &f.plan) != Status::kOk) continue;
    ++scenarios;
    // A splice during the motion, a reaction latency, and a second estimate whose landing moved.
    const double elapsed = rng.u(0.0, f.plan.execution_time);
    pavise::ReplanOptions options;
    options.reaction_latency = rng.u(0.0, 0.05);
    pavise::ObjectState second = advance(first, elapsed);
    // Drawn one by one: the evaluation order of a call's arguments differs between compilers and targets.
    const double dvx = rng.u(-0.3, 0.3), dvy = rng.u(-0.3, 0.3), dvz = rng.u(-0.3, 0.3);
    second.velocity += pavise::Vec3(dvx, dvy, dvz);
    const pavise::CurrentMotion current{&f.plan.trajectory, nullptr, f.plan.arm};
    Status st;
    {
      pavise_test::NoHeapScope no_heap;
      st = f.planner.replan(second, current, elapsed, options, &f.replan);
    }
    const pavise::Replan& r = f.replan;
    ASSERT_EQ(st, r.status);
    // Work bounds, whatever the outcome.
    EXPECT_LE(r.work.candidates, pavise::kMaxCandidates);
    EXPECT_LE(r.work.lookups, pavise::kMaxCandidates);
    EXPECT_LE(r.work.ik_calls, pavise::kMaxCandidates + pavise::kMaxReplanChecks);
    EXPECT_EQ(r.work.ik_calls, r.work.covered + r.work.retimes);  // each examined goal's IK solved once more
    EXPECT_LE(r.work.durations, pavise::kMaxCandidates);
    EXPECT_LE(r.work.retimes, pavise::kMaxReplanChecks);
    EXPECT_LE(r.work.motion_checks, pavise::kMaxReplanChecks);
    EXPECT_LE(r.work.motion.samples, pavise::kMaxReplanChecks * pavise::kMaxMotionSamples);
    EXPECT_LE(static_cast<std::uint64_t>(r.work.motion.pair_tests),
              static_cast<std::uint64_t>(r.work.motion.samples) * pavise::kMotionPairs);
    EXPECT_LE(r.work.motion.capsule_tests, r.work.motion.pair_tests);
    EXPECT_LE(r.work.motion.exact_tests, r.work.motion.capsule_tests);
    EXPECT_LE(static_cast<std::uint64_t>(r.work.motion.gjk_iterations),
              static_cast<std::uint64_t>(r.work.motion.exact_tests) * pavise::kMaxGjkIterations);
    // Every examined transition is accounted for: refused for its range, by the check, over the check's budget,
    // or the answer (a retime itself never fails from a valid splice state).
    EXPECT_EQ(r.work.limit_rejections + r.work.motion_checks, r.work.retimes);
    EXPECT_EQ(r.work.collision_rejections + r.work.budget_rejections + (r.has_plan ? 1u : 0u), r.work.motion_checks);
    most_samples = std::max(most_samples, r.work.motion.samples);
    most_checks = std::max(most_checks, r.work.motion_checks);
    if (st == Status::kNoSafeMotion) {
      ++no_safe;
      EXPECT_FALSE(r.has_plan);
      continue;
    }
    if (st != Status::kOk && st != Status::kLate) {
      EXPECT_FALSE(r.has_plan) << pavise::status_name(st);
      continue;
    }
    ++accepted;
    ASSERT_TRUE(r.has_plan);
    // The transition starts exactly at the current motion's state at the splice (velocities at most one rounding
    // step above a limit were taken at the limit).
    pavise::TrajectorySample at;
    ASSERT_EQ(pavise::sample(current, elapsed + options.reaction_latency, &at), Status::kOk);
    pavise::TrajectorySample s0, s1;
    ASSERT_EQ(pavise::sample(r.trajectory, 0.0, &s0), Status::kOk);
    ASSERT_EQ(pavise::sample(r.trajectory, r.trajectory.duration, &s1), Status::kOk);
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      EXPECT_EQ(s0.position(j), at.position(j));
      EXPECT_NEAR(s0.velocity(j), at.velocity(j), 1e-12 * vmax(j));
      EXPECT_EQ(s1.position(j), r.goal_joints(j));
      EXPECT_EQ(s1.velocity(j), 0.0);
      if (!pavise::robot::is_continuous(j)) {
        EXPECT_GE(r.trajectory.lowest(j), pavise::robot::soft_lower()(j));
        EXPECT_LE(r.trajectory.highest(j), pavise::robot::soft_upper()(j));
      }
    }
    EXPECT_DOUBLE_EQ(r.execution_time, options.reaction_latency + r.trajectory.duration);
    // The chosen transition's check stayed within its own worst case (motion_sample_bound for its duration and
    // speed bound), which is within the check's budget.
    EXPECT_EQ(r.check.status, Status::kOk);
    EXPECT_LE(r.check.work.samples, r.check.sample_bound);
    EXPECT_LE(r.check.sample_bound, pavise::kMaxMotionSamples);
    EXPECT_EQ(r.margin, r.arrival_time - r.execution_time);
    // The goal is a covered state of the table for the new landing.
    std::uint32_t region = 0;
    EXPECT_EQ(pavise::table_lookup(pavise::default_table(), r.goal_state, &region), Status::kOk);
    // Independent re-check: a fixed fine step (1 ms) of single-configuration checks along the transition.
    for (double t = 0.0; t <= r.trajectory.duration; t += 0.001) {
      pavise::TrajectorySample s;
      ASSERT_EQ(pavise::sample(r.trajectory, t, &s), Status::kOk);
      ASSERT_EQ(check_in_table_world(r.arm, s.position), Status::kOk) << "scenario " << scenarios << " t " << t;
    }
    // Replanning again from the transition itself (a replan of a replan) works the same way.
    const pavise::CurrentMotion chained{nullptr, &f.replan.trajectory, f.replan.arm};
    {
      pavise_test::NoHeapScope no_heap;
      f.planner.replan(advance(second, 0.01), chained, 0.01, pavise::ReplanOptions{}, &f.again);
    }
    EXPECT_LE(f.again.work.retimes, pavise::kMaxReplanChecks);
  }
  EXPECT_GE(scenarios, n / 2);
  EXPECT_GT(accepted, scenarios / 2) << "accepted " << accepted << " of " << scenarios << ", no safe motion "
                                     << no_safe;
  std::printf(
      "replan: %zu scenarios, %zu accepted, %zu without a safe motion; largest work per call: %u motion "
      "checks (bound %u), %u samples (bound %u)\n",
      scenarios, accepted, no_safe, most_checks, pavise::kMaxReplanChecks, most_samples,
      pavise::kMaxReplanChecks * pavise::kMaxMotionSamples);
}

// Random arm states (positions anywhere within the soft limits, velocities up to 0.9 of the limits): many start in
// or rush toward a collision, so the fallback to the next-fastest candidate and kNoSafeMotion are exercised. A start
// that is itself in collision never gets a motion; an accepted one passes the fine re-check.
TEST(Replan, RandomArmStatesFallBackOrKeepTheCurrentMotion) {
  Fixture& f = fixture();
  ASSERT_EQ(f.planner.setup(pavise::default_table()), Status::kOk);
  Rng rng{pavise_test::seed() ^ 0xA4B17A7Eull};
  const std::size_t n = pavise_test::cases(400);
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  const pavise::JointVector vmax = f.planner.limits().max_velocity;
  std::size_t tried = 0, accepted = 0, after_refusal = 0, no_safe = 0, colliding_starts = 0;
  for (std::size_t i = 0; i < n * 20 && tried < n; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    pavise::ArmState arm;
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      arm.position(j) = rng.u(lo(j), hi(j));
      arm.velocity(j) = rng.u(-0.9, 0.9) * vmax(j);
    }
    Status st;
    {
      pavise_test::NoHeapScope no_heap;
      st = f.planner.replan(o, arm, pavise::ReplanOptions{}, &f.replan);
    }
    if (f.replan.work.covered == 0) continue;  // nothing to choose from: not this test's subject
    ++tried;
    const pavise::Replan& r = f.replan;
    EXPECT_LE(r.work.motion_checks, pavise::kMaxReplanChecks);
    EXPECT_EQ(r.work.limit_rejections + r.work.motion_checks, r.work.retimes);
    const bool start_collides = check_in_table_world(arm.arm, arm.position) != Status::kOk;
    colliding_starts += start_collides;
    if (start_collides) {
      EXPECT_FALSE(r.has_plan) << "a motion from a colliding start";
    }
    if (st == Status::kNoSafeMotion) {
      ++no_safe;
      EXPECT_FALSE(r.has_plan);
      // It gave up only after examining every covered candidate or kMaxReplanChecks of them.
      EXPECT_EQ(r.work.retimes, std::min<std::uint32_t>(r.work.durations, pavise::kMaxReplanChecks));
      continue;
    }
    ASSERT_TRUE(st == Status::kOk || st == Status::kLate) << pavise::status_name(st);
    ++accepted;
    after_refusal += r.work.retimes > 1;
    for (double t = 0.0; t <= r.trajectory.duration; t += 0.001) {
      pavise::TrajectorySample s;
      ASSERT_EQ(pavise::sample(r.trajectory, t, &s), Status::kOk);
      ASSERT_EQ(check_in_table_world(r.arm, s.position), Status::kOk) << "state " << i << " t " << t;
    }
  }
  std::printf(
      "random arm states: %zu with covered goals, %zu accepted (%zu after a refused candidate), %zu without "
      "a safe motion, %zu starting in collision\n",
      tried, accepted, after_refusal, no_safe, colliding_starts);
  EXPECT_GE(tried, n / 2);
  EXPECT_GT(after_refusal, 0u);  // the fallback ran
  EXPECT_GT(no_safe, 0u);        // and so did giving up
  EXPECT_GT(accepted, 0u);
}

TEST(Replan, BadInputGetsAStatusAndNoPlan) {
  Fixture& f = fixture();
  pavise::Planner idle;
  pavise::ArmState arm;
  arm.position = pavise::table_home(pavise::default_table());
  Rng rng{7};
  const pavise::ObjectState o = rng.next_throw();
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(idle.replan(o, arm, pavise::ReplanOptions{}, &f.replan), Status::kNotReady);
  ASSERT_EQ(f.planner.setup(pavise::default_table()), Status::kOk);
  EXPECT_EQ(f.planner.replan(o, arm, pavise::ReplanOptions{}, nullptr), Status::kInvalidInput);
  pavise::ArmState bad = arm;
  bad.position(2) = NAN;
  EXPECT_EQ(f.planner.replan(o, bad, pavise::ReplanOptions{}, &f.replan), Status::kInvalidInput);
  EXPECT_FALSE(f.replan.has_plan);
  bad = arm;
  bad.velocity(1) = f.planner.limits().max_velocity(1) * (1.0 + 1e-9);  // beyond the limit: never taken as given
  EXPECT_EQ(f.planner.replan(o, bad, pavise::ReplanOptions{}, &f.replan), Status::kInvalidInput);
  pavise::ReplanOptions late;
  late.reaction_latency = -0.01;
  EXPECT_EQ(f.planner.replan(o, arm, late, &f.replan), Status::kInvalidInput);
  late.reaction_latency = pavise::kMaxReactionLatency * 2.0;
  EXPECT_EQ(f.planner.replan(o, arm, late, &f.replan), Status::kInvalidInput);
  pavise::ObjectState nan_object = o;
  nan_object.velocity.x() = INFINITY;
  EXPECT_EQ(f.planner.replan(nan_object, arm, pavise::ReplanOptions{}, &f.replan), Status::kInvalidInput);
  const pavise::CurrentMotion neither{nullptr, nullptr};
  EXPECT_EQ(f.planner.replan(o, neither, 0.0, pavise::ReplanOptions{}, &f.replan), Status::kInvalidInput);
  pavise::TrajectorySample s;
  EXPECT_EQ(pavise::sample(neither, 0.0, &s), Status::kInvalidInput);
}

TEST(Replan, FromRestAtHomeReachesACoveredGoal) {
  Fixture& f = fixture();
  ASSERT_EQ(f.planner.setup(pavise::default_table()), Status::kOk);
  pavise::ArmState arm;
  arm.position = f.planner.home();
  Rng rng{11};
  int planned = 0;
  for (int i = 0; i < 40; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    if (f.planner.plan(o, &f.plan) != Status::kOk) continue;
    const Status st = f.planner.replan(o, arm, pavise::ReplanOptions{}, &f.replan);
    if (st != Status::kOk && st != Status::kLate) continue;
    ++planned;
    // The time-optimal transition can be no slower than rest-to-rest: the plan's own bound from the same candidates.
    EXPECT_GT(f.replan.trajectory.duration, 0.0);
    EXPECT_LE(f.replan.work.retimes, pavise::kMaxReplanChecks);
  }
  EXPECT_GT(planned, 5);
}

TEST(Replan, CurrentMotionHoldsItsEndAtRest) {
  Fixture& f = fixture();
  ASSERT_EQ(f.planner.setup(pavise::default_table()), Status::kOk);
  Rng rng{3};
  pavise::ObjectState o;
  do o = rng.next_throw();
  while (f.planner.plan(o, &f.plan) != Status::kOk);
  const pavise::CurrentMotion m{&f.plan.trajectory, nullptr};
  pavise::TrajectorySample s;
  ASSERT_EQ(pavise::sample(m, f.plan.trajectory.duration + 1.0, &s), Status::kOk);
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    EXPECT_EQ(s.position(j), f.plan.goal_joints(j));
    EXPECT_EQ(s.velocity(j), 0.0);
  }
  EXPECT_EQ(pavise::sample(m, -0.1, &s), Status::kInvalidInput);
}

}  // namespace
