// The closed-loop evaluation (host_tools/lib/closed_loop.*): the block score against constructed cases (a shield held
// still that the object must hit, one it must miss; a moving shield against a brute-force scan), the chain verifier
// on a correct and a broken splice, and 20 seeded throws through sensor -> policies -> executed chains: zero chains
// failing verification, and the oracle's score equal to plan_verify's independent block check whenever its plan is
// at rest before the crossing.
#include <gtest/gtest.h>

#include <cmath>
#include <pavise/kinematics.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include "closed_loop.hpp"
#include "collision_world.hpp"
#include "plan_verify.hpp"
#include "stereo_sensor.hpp"
#include "throws.hpp"

namespace {

const pavise_host::CollisionWorld& world() {
  static const pavise_host::CollisionWorld w(pavise_host::verification_world_options());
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

// The README's throw: plans ok on the default table.
pavise::ObjectState readme_throw() {
  pavise::ObjectState s;
  s.position = {7.8, -1.6, 0.4};
  s.velocity = {-5.6, 1.1, 6.6};
  return s;
}

// An object whose free flight passes exactly through `target` at time t1, moving with `v1` there.
pavise::ObjectState through(const pavise::Vec3& target, const pavise::Vec3& v1, double t1) {
  pavise::ObjectState s;
  s.velocity = v1 + pavise::Vec3(0.0, 0.0, pavise::kGravity * t1);
  s.position = target - s.velocity * t1 + pavise::Vec3(0.0, 0.0, 0.5 * pavise::kGravity * t1 * t1);
  return s;
}

TEST(ClosedLoop, StillShieldHitAndMiss) {
  pavise_host::ExecutedChain chain;  // never moves: the arm rests at home
  chain.home = planner().home();
  pavise::Pose disc;
  ASSERT_EQ(pavise::shield_pose(chain.home, &disc), pavise::Status::kOk);
  const pavise::Vec3 n = disc.rotation.col(0), in_plane = disc.rotation.col(1);
  const double t1 = 0.8;
  for (double offset : {0.0, 0.05, 0.079, 0.081, 0.11}) {
    // Head-on through the disc plane at t1, `offset` from the centre within the plane.
    const pavise::ObjectState o = through(disc.position + offset * in_plane, -6.0 * n, t1);
    const pavise_host::BlockScore s = pavise_host::score_block(chain, o, 0.5, 1.1);
    EXPECT_EQ(s.blocked, offset < pavise::robot::kShieldRadius) << offset;
    EXPECT_EQ(s.crossings, 1u) << offset;
    EXPECT_NEAR(s.crossing_time, t1, 1e-9) << offset;
    EXPECT_NEAR(s.crossing_distance, offset, 1e-8) << offset;
  }
  // A path that never crosses the plane in the window: no crossing, not blocked.
  const pavise::ObjectState far = through(disc.position + 0.5 * n, -6.0 * in_plane, t1);
  const pavise_host::BlockScore s = pavise_host::score_block(chain, far, 0.5, 1.1);
  EXPECT_FALSE(s.blocked);
  EXPECT_EQ(s.crossings, 0u);
}

TEST(ClosedLoop, MovingShieldAgreesWithBruteForce) {
  // The shield moves along a real plan; objects aimed at where the disc is at mid-motion cross a moving disc.
  pavise::Plan plan;
  ASSERT_EQ(planner().plan(readme_throw(), &plan), pavise::Status::kOk);
  pavise_host::ExecutedChain chain;
  chain.home = planner().home();
  pavise_host::ExecutedMotion m;
  m.start = 0.2;
  m.plan = plan.trajectory;
  chain.motions.push_back(m);
  const double tm = 0.2 + 0.5 * plan.trajectory.duration;
  pavise::TrajectorySample q;
  ASSERT_EQ(chain.sample(tm, &q), pavise::Status::kOk);
  pavise::Pose disc;
  ASSERT_EQ(pavise::shield_pose(q.position, &disc), pavise::Status::kOk);
  int blocked = 0, missed = 0;
  for (double offset : {0.0, 0.03, 0.06, 0.09, 0.15}) {
    const pavise::ObjectState o =
        through(disc.position + offset * disc.rotation.col(2), -5.0 * disc.rotation.col(0), tm);
    const pavise_host::BlockScore s = pavise_host::score_block(chain, o, tm - 0.2, tm + 0.2);
    // Brute force: the sign of the plane distance on a 10 us grid, the crossing by linear interpolation.
    bool bf_blocked = false;
    double prev_t = tm - 0.2, prev_side = 0.0;
    for (int k = 0; k <= 40000; ++k) {
      const double t = tm - 0.2 + 1e-5 * k;
      pavise::TrajectorySample qs;
      pavise::Pose d;
      ASSERT_EQ(chain.sample(t, &qs), pavise::Status::kOk);
      ASSERT_EQ(pavise::shield_pose(qs.position, &d), pavise::Status::kOk);
      const pavise::Vec3 r = pavise_host::object_position(o, t) - d.position;
      const double side = d.rotation.col(0).dot(r);
      if (k > 0 && (side < 0.0) != (prev_side < 0.0)) {
        const double tc = prev_t + (t - prev_t) * prev_side / (prev_side - side);
        const double dist = (pavise_host::object_position(o, tc) - d.position).norm();
        if (dist < pavise::robot::kShieldRadius) {
          bf_blocked = true;
          EXPECT_NEAR(s.crossing_time, tc, 2e-5) << offset;
          EXPECT_NEAR(s.crossing_distance, dist, 1e-3) << offset;
          break;
        }
      }
      prev_t = t;
      prev_side = side;
    }
    EXPECT_EQ(s.blocked, bf_blocked) << offset;
    (s.blocked ? blocked : missed)++;
  }
  EXPECT_GT(blocked, 0);
  EXPECT_GT(missed, 0);
}

TEST(ClosedLoop, ChainVerifierCatchesABrokenSplice) {
  pavise::Plan plan;
  ASSERT_EQ(planner().plan(readme_throw(), &plan), pavise::Status::kOk);
  const double elapsed = 0.3;
  pavise::ObjectState later;
  later.position = pavise_host::object_position(readme_throw(), elapsed);
  later.velocity = readme_throw().velocity - pavise::Vec3(0.0, 0.0, pavise::kGravity * elapsed);
  pavise::Replan rp;
  pavise::ReplanOptions ro;
  ro.reaction_latency = 0.01;
  // A new estimate: the landing moves sideways (the first change, in steps of 2 cm/s, whose landing is covered).
  for (int k = 1; k <= 20 && !rp.has_plan; ++k) {
    pavise::ObjectState e = later;
    e.velocity.y() += 0.02 * k;
    planner().replan(e, pavise::CurrentMotion{&plan.trajectory, nullptr}, elapsed, ro, &rp);
  }
  ASSERT_TRUE(rp.has_plan) << pavise::to_string(rp.status);
  pavise_host::ExecutedChain chain;
  chain.home = planner().home();
  pavise_host::ExecutedMotion a, b;
  a.start = 1.0;
  a.plan = plan.trajectory;
  b.start = 1.0 + elapsed + rp.splice_time;
  b.is_plan = false;
  b.transition = rp.trajectory;
  chain.motions = {a, b};
  const pavise_host::VerifyResult good = pavise_host::verify_chain(world(), chain.pieces());
  EXPECT_TRUE(good.ok) << good.failure;
  EXPECT_LE(good.splice_position_jump, 1e-12);
  // The same transition spliced 20 ms late: the arm is elsewhere by then.
  chain.motions[1].start += 0.02;
  const pavise_host::VerifyResult bad = pavise_host::verify_chain(world(), chain.pieces());
  EXPECT_FALSE(bad.ok);
  EXPECT_FALSE(bad.continuous);
  EXPECT_NE(bad.failure.find("splice"), std::string::npos) << bad.failure;
}

TEST(ClosedLoop, TwentyThrowsVerifiedAndOracleAgreesWithPlanVerify) {
  pavise_host::ClosedLoopOptions o;
  o.throws = 20;
  o.progress = false;
  o.sensor.detection_range = 30.0;  // the whole flight from the §IV start (8 m): the oracle is the paper's pipeline
  pavise_host::ThrowSampler sampler(o.seed);
  std::size_t on_cap = 0, moved = 0, compared = 0;
  for (std::size_t i = 0; i < o.throws; ++i) {
    const pavise_host::Throw th = sampler.next();
    const pavise_host::ClosedLoopThrow r = pavise_host::run_closed_loop_throw(planner(), &world(), th, o);
    if (!r.on_cap) continue;
    ++on_cap;
    for (int p = 0; p < pavise_host::kPolicyCount; ++p) {
      moved += r.policy[p].moved;
      EXPECT_TRUE(r.policy[p].verified) << "throw " << i << " policy " << p << ": " << r.policy[p].verify_failure;
      if (!r.policy[p].moved) {
        EXPECT_FALSE(r.policy[p].in_time);
      }
    }
    // The oracle, independently: its plan re-made from the true state, and plan_verify's static block check on its
    // final configuration. They must agree whenever the shield is at rest before the crossing.
    const pavise_host::PolicyOutcome& a = r.policy[0];
    if (!a.moved) continue;
    pavise::ObjectState at_t0;
    at_t0.position = pavise_host::object_position(th.start, a.start_time);
    at_t0.velocity = th.start.velocity - pavise::Vec3(0.0, 0.0, pavise::kGravity * a.start_time);
    pavise::Plan plan;
    planner().plan(at_t0, &plan);
    ASSERT_TRUE(plan.has_plan);
    const pavise_host::VerifyResult v = pavise_host::verify_plan(world(), at_t0, plan);
    if (a.end_time < a.start_time + v.crossing_time) {  // at rest when the object crosses
      EXPECT_EQ(a.blocked, v.blocks) << "throw " << i << ": " << v.failure;
      if (a.blocked) {
        EXPECT_NEAR(a.crossing_time, a.start_time + v.crossing_time, 1e-6);
      }
      ++compared;
    }
  }
  EXPECT_GE(on_cap, 10u);
  EXPECT_GT(moved, on_cap);  // several policies move on most throws
  EXPECT_GE(compared, 1u);
}

}  // namespace
