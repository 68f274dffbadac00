// Independent verification of replans (host_tools/lib/plan_verify.*): over seeded mid-motion scenarios (a §IV throw
// and its plan, a splice during its motion, a second estimate landing up to 0.3 m from the first,
// host_tools/lib/replan_scenarios.hpp) every accepted replan is verified as the arm would execute it: the current
// plan up to the splice, then the transition, sampled every 2 ms and checked with FCL on the real geometry (+2.5 mm),
// against the joint limits, for position and velocity continuity at the splice, and for the block of the new
// estimate. The share of scenarios with a replan is printed. The verifier is shown to fail on broken splices: a
// velocity jump, a position jump, a transition through a collision, a shield off the new object's path.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/status.hpp>
#include <pavise/tables.hpp>
#include <random>
#include <string>

#include "cases.hpp"
#include "collision_world.hpp"
#include "plan_verify.hpp"
#include "replan_scenarios.hpp"

namespace {

// The default table's own world (for a two-arm table: the other arm at rest at its home's mirror, with its shield),
// with the verification's padding.
const pavise_host::CollisionWorld& world() {
  static const pavise_host::CollisionWorld w(pavise_host::verification_world_options(pavise::default_table()));
  return w;
}

const pavise::Planner& planner() {
  static const pavise::Planner p = [] {
    pavise::Planner out;
    if (out.setup(pavise::default_table()) != pavise::Status::kOk) std::abort();
    return out;
  }();
  return p;
}

pavise::ReplanOptions options_of(const pavise_host::ReplanScenario& s) {
  pavise::ReplanOptions o;
  o.reaction_latency = s.reaction_latency;
  return o;
}

// The first scenario of a seeded sequence with an accepted replan.
struct Accepted {
  pavise_host::ReplanScenario s;
  pavise::Plan plan;
  pavise::Replan replan;
};
const Accepted& first_accepted() {
  static const Accepted* a = [] {
    auto* out = new Accepted;
    pavise_host::ReplanScenarioSampler sampler(planner(), 5);
    for (int i = 0; i < 1000 && !out->replan.has_plan; ++i) {
      out->s = sampler.next(&out->plan);
      planner().replan(out->s.second, pavise::CurrentMotion{&out->plan.trajectory, nullptr, out->plan.arm},
                       out->s.elapsed, options_of(out->s), &out->replan);
    }
    return out;
  }();
  return *a;
}

TEST(ReplanVerification, EveryAcceptedReplanIsCollisionFreeContinuousWithinLimitsAndBlocks) {
  const std::size_t n = pavise_test::cases(3000);
  // The full arc [-alpha, alpha]: on a two-arm table the left half is the left arm's.
  pavise_host::ReplanScenarioOptions so;
  so.throws.azimuth_max = -so.throws.azimuth_min;
  pavise_host::ReplanScenarioSampler sampler(planner(), pavise_test::seed(), so);
  static pavise::Plan plan;
  static pavise::Replan replan, again;
  std::map<std::string, std::size_t> outcomes;
  std::size_t accepted = 0, verified = 0, samples = 0, chained = 0, chained_verified = 0;
  std::size_t by_arm[2] = {0, 0};  // accepted replans of the right and the left arm
  double max_dq = 0.0, max_dv = 0.0, max_shift = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise_host::ReplanScenario s = sampler.next(&plan);
    max_shift = std::fmax(max_shift, s.shift);
    const pavise::CurrentMotion current{&plan.trajectory, nullptr, plan.arm};
    planner().replan(s.second, current, s.elapsed, options_of(s), &replan);
    ++outcomes[pavise::status_name(replan.status)];
    if (!replan.has_plan) continue;
    ++accepted;
    ++by_arm[replan.arm == pavise::Arm::kLeft ? 1 : 0];
    const pavise_host::VerifyResult r = pavise_host::verify_replan(world(), s.second, current, s.elapsed, replan);
    EXPECT_TRUE(r.ok) << "scenario " << i << ": " << r.failure;
    verified += r.ok;
    samples += r.samples;
    max_dq = std::fmax(max_dq, r.splice_position_jump);
    max_dv = std::fmax(max_dv, r.splice_velocity_jump);
    // Every tenth: a replan of the replan, 20 ms into the transition, for the same object (now 20 ms later).
    if (i % 10 != 0) continue;
    pavise::ObjectState later = s.second;
    later.position = pavise_host::object_position(s.second, 0.02);
    later.velocity.z() -= pavise::kGravity * 0.02;
    const pavise::CurrentMotion transition{nullptr, &replan.trajectory, replan.arm};
    const double into = 0.02 - replan.splice_time;  // the transition starts splice_time after the second estimate
    if (into < 0.0) continue;
    planner().replan(later, transition, into, pavise::ReplanOptions{}, &again);
    if (!again.has_plan) continue;
    ++chained;
    const pavise_host::VerifyResult c = pavise_host::verify_replan(world(), later, transition, into, again);
    EXPECT_TRUE(c.ok) << "scenario " << i << " (replan of the replan): " << c.failure;
    chained_verified += c.ok;
  }
  std::printf(
      "replan verification: %zu scenarios (landing shift <= %.3f m), %zu accepted (%.1f %%), %zu verified; "
      "%zu FCL samples; splice jumps <= %.3g rad, %.3g rad/s; replans of a replan %zu, verified %zu\n",
      n, max_shift, accepted, 100.0 * static_cast<double>(accepted) / static_cast<double>(n), verified, samples, max_dq,
      max_dv, chained, chained_verified);
  std::printf("outcomes:");
  for (const auto& [name, count] : outcomes) std::printf(" %s %zu", name.c_str(), count);
  std::printf("\naccepted: right arm %zu, left arm %zu (table %s)\n", by_arm[0], by_arm[1],
              pavise::default_table().name);
  EXPECT_EQ(verified, accepted);
  // On a two-arm table both arms replan (and are verified).
  if (pavise::table_serves_both_arms(pavise::default_table())) {
    EXPECT_GT(by_arm[0], 0u);
    EXPECT_GT(by_arm[1], 0u);
  }
  EXPECT_GT(accepted, n / 2);  // the check is not vacuous: most scenarios get a replan
  EXPECT_GT(chained, 0u);
}

TEST(ReplanVerification, FailsAVelocityJumpAtTheSplice) {
  const Accepted& a = first_accepted();
  ASSERT_TRUE(a.replan.has_plan);
  const pavise::CurrentMotion current{&a.plan.trajectory, nullptr, a.plan.arm};
  ASSERT_TRUE(pavise_host::verify_replan(world(), a.s.second, current, a.s.elapsed, a.replan).ok);
  ASSERT_GT(a.replan.start.velocity.cwiseAbs().maxCoeff(), 0.05);  // the arm was moving at the splice
  // The same goal from the splice position, but from rest: the velocity jumps at the splice.
  pavise::Replan broken = a.replan;
  ASSERT_EQ(pavise::retime(a.replan.start.position, pavise::JointVector::Zero(), a.replan.goal_joints,
                           planner().limits(), &broken.trajectory),
            pavise::Status::kOk);
  const pavise_host::VerifyResult r = pavise_host::verify_replan(world(), a.s.second, current, a.s.elapsed, broken);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.continuous) << r.failure;
  EXPECT_NE(r.failure.find("velocity jumps at the splice"), std::string::npos) << r.failure;
  EXPECT_EQ(r.splice_position_jump, 0.0);
  EXPECT_GT(r.splice_velocity_jump, 0.05);
}

TEST(ReplanVerification, FailsAPositionJumpAtTheSplice) {
  const Accepted& a = first_accepted();
  ASSERT_TRUE(a.replan.has_plan);
  const pavise::CurrentMotion current{&a.plan.trajectory, nullptr, a.plan.arm};
  // The transition as planned, but spliced 50 ms later on the current motion: it starts where the arm was earlier.
  const pavise_host::VerifyResult r =
      pavise_host::verify_replan(world(), a.s.second, current, a.s.elapsed + 0.05, a.replan);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.continuous) << r.failure;
  EXPECT_GT(r.splice_position_jump, 1e-4);
}

TEST(ReplanVerification, FailsATransitionThroughACollision) {
  const Accepted& a = first_accepted();
  ASSERT_TRUE(a.replan.has_plan);
  const pavise::CurrentMotion current{&a.plan.trajectory, nullptr, a.plan.arm};
  // A colliding configuration within the soft limits from a seeded search, made the transition's goal: the motion
  // from the splice state runs into it (continuous at the splice, within the limits).
  std::mt19937_64 rng(7);
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  pavise::JointVector bad = pavise::JointVector::Zero();
  bool found = false;
  for (int k = 0; k < 10000 && !found; ++k) {
    for (int j = 0; j < pavise::kArmJoints; ++j) bad(j) = std::uniform_real_distribution<double>(lo(j), hi(j))(rng);
    found = !world().is_valid(bad);
  }
  ASSERT_TRUE(found);
  pavise::Replan broken = a.replan;
  ASSERT_EQ(pavise::retime(a.replan.start.position, a.replan.start.velocity,
                           pavise::robot::unwrap_toward(a.replan.start.position, bad), planner().limits(),
                           &broken.trajectory),
            pavise::Status::kOk);
  const pavise_host::VerifyResult r = pavise_host::verify_replan(world(), a.s.second, current, a.s.elapsed, broken);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.collision_free) << r.failure;
  EXPECT_TRUE(r.continuous) << r.failure;
  // The runtime motion check refuses the same transition.
  pavise::MotionCheckResult check;
  const pavise::MotionSampler sampler = [](const void* c, double t, pavise::JointVector* q) {
    pavise::TrajectorySample s;
    const pavise::Status st = pavise::sample(*static_cast<const pavise::RetimedTrajectory*>(c), t, &s);
    *q = s.position;
    return st;
  };
  EXPECT_EQ(pavise::check_motion(sampler, &broken.trajectory, broken.trajectory.duration, broken.trajectory.peak_speed,
                                 pavise::MotionCheckOptions{}, &check),
            pavise::Status::kInCollision);
}

TEST(ReplanVerification, FailsAShieldOffTheNewObjectsPath) {
  const Accepted& a = first_accepted();
  ASSERT_TRUE(a.replan.has_plan);
  const pavise::CurrentMotion current{&a.plan.trajectory, nullptr, a.plan.arm};
  pavise::ObjectState shifted = a.s.second;
  shifted.position.y() += 0.3;
  const pavise_host::VerifyResult r = pavise_host::verify_replan(world(), shifted, current, a.s.elapsed, a.replan);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.blocks) << r.failure;
  EXPECT_TRUE(r.collision_free && r.continuous && r.within_limits);
}

TEST(ReplanVerification, AReplanWithoutATransitionFailsWithAReason) {
  const Accepted& a = first_accepted();
  pavise::Replan none;
  const pavise_host::VerifyResult r = pavise_host::verify_replan(
      world(), a.s.second, pavise::CurrentMotion{&a.plan.trajectory, nullptr, a.plan.arm}, a.s.elapsed, none);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.failure.empty());
}

}  // namespace
