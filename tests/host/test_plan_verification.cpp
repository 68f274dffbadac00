// Independent verification of plans (host_tools/lib/plan_verify.*), not by the planner's own checks: every plan
// for seeded §IV throws on the default table is sampled every 2 ms and checked with FCL (the URDF's 1 cm padding
// reduced to 2.5 mm: the real geometry with a small margin), against the joint position, velocity and acceleration
// limits, for continuity, and for the block itself (the object's parabola crosses the final shield disc). The
// verifier is shown to fail on plans broken on purpose: a detour through a colliding configuration, a shield moved
// off the object's path, a velocity beyond the limit.
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>
#include <pavise/trajectory.hpp>

#include <gtest/gtest.h>

#include "cases.hpp"
#include "collision_world.hpp"
#include "direct_goals_layout.hpp"
#include "plan_verify.hpp"
#include "throws.hpp"

#include <cstdio>
#include <random>

namespace {

const pavise_host::CollisionWorld& world() {
  static const pavise_host::CollisionWorld w(pavise_host::verification_world_options());
  return w;
}

// A planned throw of the default table (the first one of the seeded sequence that plans).
struct Planned {
  pavise_host::Throw th;
  pavise::Plan plan;
};
const Planned& first_planned() {
  static const Planned p = [] {
    Planned out;
    pavise_host::ThrowSampler sampler(1);
    for (int i = 0; i < 1000; ++i) {
      out.th = sampler.next();
      pavise::plan_block(pavise::default_table(), out.th.start, pavise::PlanOptions{}, &out.plan);
      if (out.plan.has_plan) break;
    }
    return out;
  }();
  return p;
}

TEST(PlanVerification, DefaultTablePlansAreCollisionFreeWithinLimitsAndBlock) {
  const pavise::Table& table = pavise::default_table();
  pavise_host::ThrowSampler sampler(pavise_test::seed());
  const std::size_t n = pavise_test::cases(300);
  static pavise::Plan plan;
  std::size_t verified = 0, samples = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise_host::Throw th = sampler.next();
    pavise::plan_block(table, th.start, pavise::PlanOptions{}, &plan);
    if (!plan.has_plan) continue;
    const pavise_host::VerifyResult r = pavise_host::verify_plan(world(), th.start, plan);
    EXPECT_TRUE(r.ok) << "throw " << i << ": " << r.failure;
    EXPECT_GT(r.samples, 1u);
    verified += r.ok;
    samples += r.samples;
  }
  std::printf("verified %zu plans of %zu throws (%zu trajectory samples checked with FCL)\n", verified, n, samples);
  EXPECT_GT(verified, n / 2);
}

// The paper's method: first candidate, and always the greedy walk to the attractor joined to its stored home path
// (no direct segments): the CTMP machinery itself, verified the same way.
TEST(PlanVerification, PaperMethodPlansAreCollisionFreeWithinLimitsAndBlock) {
  const pavise::Table& table = pavise::default_table();
  pavise_host::ThrowSampler sampler(pavise_test::seed() + 1);
  const std::size_t n = pavise_test::cases(150);
  pavise::PlanOptions paper;
  paper.choice = pavise::Choice::kFirstCandidate;
  paper.direct_segments = false;
  static pavise::Plan plan;
  std::size_t verified = 0, walked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise_host::Throw th = sampler.next();
    pavise::plan_block(table, th.start, paper, &plan);
    if (!plan.has_plan) continue;
    EXPECT_FALSE(plan.direct);
    const pavise_host::VerifyResult r = pavise_host::verify_plan(world(), th.start, plan);
    EXPECT_TRUE(r.ok) << "throw " << i << ": " << r.failure;
    verified += r.ok;
    walked += plan.chain.size() > 1;
  }
  std::printf("paper's method: verified %zu plans of %zu throws, %zu with a greedy walk\n", verified, n, walked);
  EXPECT_GT(walked, 0u);  // the walk really ran
}

TEST(PlanVerification, FailsADetourThroughACollision) {
  const Planned& p = first_planned();
  ASSERT_TRUE(p.plan.has_plan);
  // A colliding configuration from a seeded search, inserted as a waypoint between home and goal.
  std::mt19937_64 rng(7);
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  pavise::JointVector bad = pavise::JointVector::Zero();
  bool found = false;
  for (int k = 0; k < 10000 && !found; ++k) {
    for (int j = 0; j < pavise::kArmJoints; ++j) bad(j) = std::uniform_real_distribution<double>(lo(j), hi(j))(rng);
    found = !world().is_valid(bad);
  }
  ASSERT_TRUE(found);
  const pavise::JointVector w[3] = {p.plan.trajectory.waypoints[0], bad, p.plan.trajectory.waypoints.back()};
  pavise::JointLimits limits{pavise::robot::moveit_max_velocity(), pavise::robot::moveit_max_acceleration()};
  pavise::Plan broken = p.plan;
  ASSERT_EQ(pavise::time_path(w, 3, limits, pavise::TimingOptions{}, &broken.trajectory), pavise::Status::kOk);
  const pavise_host::VerifyResult r = pavise_host::verify_plan(world(), p.th.start, broken);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.collision_free) << r.failure;
  EXPECT_TRUE(r.within_limits);
}

TEST(PlanVerification, FailsAShieldOffTheObjectsPath) {
  const Planned& p = first_planned();
  ASSERT_TRUE(p.plan.has_plan);
  ASSERT_TRUE(pavise_host::verify_plan(world(), p.th.start, p.plan).blocks);
  // The same plan against an object shifted 0.3 m sideways: the disc is no longer across its path.
  pavise::ObjectState shifted = p.th.start;
  shifted.position.y() += 0.3;
  const pavise_host::VerifyResult r = pavise_host::verify_plan(world(), shifted, p.plan);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.blocks) << r.failure;
}

TEST(PlanVerification, FailsATrajectoryTooFastForTheLimits) {
  const Planned& p = first_planned();
  ASSERT_TRUE(p.plan.has_plan);
  // Timed with twice the MoveIt limits, checked against the MoveIt limits.
  pavise::JointLimits fast{2.0 * pavise::robot::moveit_max_velocity(), 4.0 * pavise::robot::moveit_max_acceleration()};
  pavise::Plan broken = p.plan;
  const pavise::Trajectory& t = p.plan.trajectory;
  ASSERT_EQ(
      pavise::time_path(t.waypoints.begin(), t.waypoints.size(), fast, pavise::TimingOptions{}, &broken.trajectory),
      pavise::Status::kOk);
  const pavise_host::VerifyResult r = pavise_host::verify_plan(world(), p.th.start, broken);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.within_limits) << r.failure;
}

TEST(PlanVerification, AnEmptyPlanFailsWithAReason) {
  pavise::Plan none;
  const pavise_host::VerifyResult r = pavise_host::verify_plan(world(), first_planned().th.start, none);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.failure.empty());
}

}  // namespace

// The default table with its direct goal states (the product's goal set), both arms: every plan verified the same
// way, in the world the table was verified in, and some of them go to direct goal states.
TEST(PlanVerification, DirectGoalStatePlansAreCollisionFreeWithinLimitsAndBlock) {
  const pavise::Table& table = pavise::default_table();
  pavise::PlanOptions o;
  o.direct_goals = pavise::find_direct_goals(table);
  ASSERT_NE(o.direct_goals, nullptr);
  static const pavise_host::CollisionWorld w(pavise_host::verification_world_options(table));
  pavise_host::ThrowDistribution full;
  full.azimuth_max = -full.azimuth_min;  // both halves of the cap: both arms
  pavise_host::ThrowSampler sampler(pavise_test::seed(), full);
  const std::size_t n = pavise_test::cases(300);
  static pavise::Plan plan;
  std::size_t verified = 0, to_direct_goal = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise_host::Throw th = sampler.next();
    pavise::plan_block(table, th.start, o, &plan);
    if (!plan.has_plan) continue;
    const pavise_host::VerifyResult r = pavise_host::verify_plan(w, th.start, plan);
    EXPECT_TRUE(r.ok) << "throw " << i << ": " << r.failure;
    verified += r.ok;
    to_direct_goal += plan.region == pavise::kNoRegion;
  }
  std::printf("verified %zu plans of %zu throws, %zu to direct goal states\n", verified, n, to_direct_goal);
  EXPECT_GT(verified, n / 2);
  EXPECT_GT(to_direct_goal, n / 20);
}

// Direct goal states sampled from the default table's bitsets (every 997th set bit): the straight segment home ->
// the state's configuration checked with FCL at 2 mm, twice as fine as the generator's proof, in the verification
// world (the real geometry with 2.5 mm margin instead of the 1 cm padding).
TEST(PlanVerification, SampledDirectGoalStateSegmentsAreCollisionFreeAtFineResolution) {
  const pavise::Table& t = pavise::default_table();
  const pavise::DirectGoals* d = pavise::find_direct_goals(t);
  ASSERT_NE(d, nullptr);
  pavise_host::CollisionWorldOptions wo = pavise_host::verification_world_options(t);
  wo.motion_resolution = 0.002;
  const pavise_host::CollisionWorld w(wo);
  const pavise::JointVector home = pavise::table_home(t);
  std::size_t set = 0, checked = 0;
  for (const pavise_test::DecodedDirectState& e : pavise_test::decode_direct_goals(t, *d)) {
    if (!e.set || set++ % 997 != 0) continue;
    pavise::JointVector q;
    ASSERT_EQ(pavise::state_joints(t.spec, e.state, &q), pavise::Status::kOk);
    const pavise_host::SegmentReport r = w.check_segment(home, pavise::robot::unwrap_toward(home, q), true);
    EXPECT_TRUE(r.valid) << "direct goal state " << e.state.key();
    ++checked;
  }
  std::printf("%zu of %zu direct goal states checked at 2 mm\n", checked, set);
  EXPECT_EQ(set, d->state_count);
  EXPECT_GT(checked, 1000u);
}
