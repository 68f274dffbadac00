// Independent verification of plans, not by the planner's own checks: every plan for seeded §IV throws on the
// default table is sampled densely in time and checked with FCL (the URDF's 1 cm padding reduced to 2.5 mm, i.e.
// the real geometry with a small margin), against the joint position, velocity and acceleration limits, for
// continuity, and for the block itself: the object's parabola crosses the final shield disc.
#include <pavise/kinematics.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include <gtest/gtest.h>

#include "cases.hpp"
#include "collision_world.hpp"
#include "throws.hpp"

#include <cmath>
#include <cstdio>

namespace {

constexpr double kSampleStep = 0.002;  // [s]: at <= 1.5 rad/s no joint moves more than 3 mrad between samples

pavise::Vec3 object_at(const pavise::ObjectState& o, double t) {
  return o.position + o.velocity * t - pavise::Vec3(0.0, 0.0, 0.5 * pavise::kGravity * t * t);
}

TEST(PlanVerification, DefaultTablePlansAreCollisionFreeWithinLimitsAndBlock) {
  pavise_host::CollisionWorldOptions opt;
  opt.padding = -0.0075;  // [m] of the URDF's 0.01 padding
  const pavise_host::CollisionWorld world(opt);
  const pavise::Table& table = pavise::default_table();
  const pavise::JointVector vmax = pavise::robot::moveit_max_velocity(), amax = pavise::robot::moveit_max_acceleration();
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  pavise_host::ThrowSampler sampler(pavise_test::seed());
  const std::size_t n = pavise_test::cases(300);
  static pavise::Plan plan;
  std::size_t verified = 0, samples = 0, blocked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise_host::Throw th = sampler.next();
    pavise::plan_block(table, th.start, pavise::PlanOptions{}, &plan);
    if (!plan.has_plan) continue;
    const pavise::Trajectory& tr = plan.trajectory;
    pavise::TrajectorySample prev, cur;
    ASSERT_EQ(pavise::sample(tr, 0.0, prev), pavise::Status::kOk);
    for (double t = 0.0;; t += kSampleStep) {
      const double tt = std::fmin(t, tr.duration);
      ASSERT_EQ(pavise::sample(tr, tt, cur), pavise::Status::kOk);
      ++samples;
      ASSERT_TRUE(world.is_valid(cur.position)) << "throw " << i << " collides at t = " << tt;
      for (int j = 0; j < pavise::kArmJoints; ++j) {
        if (!pavise::robot::is_continuous(j)) {
          ASSERT_GE(cur.position(j), lo(j) - 1e-9);
          ASSERT_LE(cur.position(j), hi(j) + 1e-9);
        }
        ASSERT_LE(std::fabs(cur.velocity(j)), vmax(j) * (1 + 1e-9));
        ASSERT_LE(std::fabs(cur.acceleration(j)), amax(j) * (1 + 1e-9));
        // Continuity: no joint moves further than its velocity limit allows between two samples.
        ASSERT_LE(std::fabs(cur.position(j) - prev.position(j)), vmax(j) * kSampleStep * (1 + 1e-9) + 1e-12);
      }
      prev = cur;
      if (tt >= tr.duration) break;
    }
    // The block: the final shield pose (FK of the executed end configuration) is where the object crosses.
    pavise::Pose shield;
    ASSERT_EQ(pavise::shield_pose(tr.waypoints.back(), shield), pavise::Status::kOk);
    const pavise::Vec3 nrm = shield.rotation.col(0);
    // Signed distance of the object to the disc plane; find its sign change nearest the landing time by bisection.
    auto side = [&](double t) { return nrm.dot(object_at(th.start, t) - shield.position); };
    double a = std::fmax(0.0, plan.landing.time - 0.3), b = plan.landing.time + 0.3;
    ASSERT_LT(side(a) * side(b), 0.0) << "throw " << i << ": the object does not cross the shield plane near landing";
    for (int k = 0; k < 200; ++k) {
      const double m = 0.5 * (a + b);
      (side(a) * side(m) <= 0.0 ? b : a) = m;
    }
    const double crossing = (object_at(th.start, 0.5 * (a + b)) - shield.position).norm();
    EXPECT_LT(crossing, pavise::robot::kShieldRadius) << "throw " << i << " passes " << crossing << " m from the centre";
    blocked += crossing < pavise::robot::kShieldRadius;
    ++verified;
  }
  std::printf("verified %zu plans of %zu throws (%zu trajectory samples checked with FCL); the disc is across the "
              "object's path in %zu\n", verified, n, samples, blocked);
  EXPECT_GT(verified, n / 2);
}

}  // namespace
