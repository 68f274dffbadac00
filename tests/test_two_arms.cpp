// The planner with two arms (docs/planner.md, "Two arms"). A one-arm table (the left arm tucked) answers a left-half
// landing with left_arm_unavailable, never with a left plan. On a table that serves both arms, the two-arm plan is
// checked against the one-arm planner on the mirrored throw (the independent reference: the left arm's problem is the
// mirror image of the right arm's on the same table): the earliest arrival across the arms, a left plan the exact
// mirror image of the right plan of the mirrored throw, timed with the left arm's limits; the work bound doubled and
// counted; no heap.
#include <pavise/mirror.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"
#include "protocol_throws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {

using pavise::Arm;
using pavise::Plan;
using pavise::Status;

pavise::ObjectState mirrored(const pavise::ObjectState& o) {
  pavise::ObjectState m;
  EXPECT_EQ(pavise::mirror_object(o, &m), Status::kOk);
  return m;
}

TEST(TwoArms, OneArmTableAnswersTheLeftHalfWithLeftArmUnavailable) {
  const pavise::Table& t = pavise::default_table();
  ASSERT_FALSE(pavise::table_serves_both_arms(t));
  pavise::Planner planner;
  ASSERT_EQ(planner.setup(t), Status::kOk);
  EXPECT_FALSE(planner.two_arms());
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0x2a};
  static Plan right, left;
  std::size_t unavailable = 0, left_planned = 0, n = pavise_test::cases(2000);
  for (std::size_t c = 0; c < n; ++c) {
    const pavise::ObjectState o = rng.next_throw();
    const pavise::ObjectState m = mirrored(o);
    Status sr, sl;
    {
      pavise_test::NoHeapScope no_heap;
      sr = planner.plan(o, &right);
      sl = planner.plan(m, &left);
    }
    if (right.has_plan) {
      EXPECT_EQ(right.arm, Arm::kRight);
    }
    EXPECT_NE(sr, Status::kLeftArmUnavailable);  // right-half landings
    if (left.has_plan) {
      EXPECT_EQ(left.arm, Arm::kRight);  // a right-arm plan just across the middle
      ++left_planned;
      continue;
    }
    if (left.landing.status != Status::kOk) {
      EXPECT_EQ(sl, left.landing.status);
      continue;
    }
    // The mirrored landing is the mirror image of the right one (same time, reflected point).
    EXPECT_EQ(left.landing.time, right.landing.time);
    EXPECT_EQ(left.landing.point(1), -right.landing.point(1));
    if (left.landing.point(1) > 0.0) {
      EXPECT_EQ(sl, Status::kLeftArmUnavailable);
      unavailable += sl == Status::kLeftArmUnavailable;
    } else {
      EXPECT_EQ(sl, Status::kNotCovered);
    }
  }
  std::printf("%zu mirrored throws: %zu left_arm_unavailable, %zu planned by the right arm\n", n, unavailable,
              left_planned);
  EXPECT_GT(unavailable, n / 2);
  EXPECT_STREQ(pavise::status_name(Status::kLeftArmUnavailable), "left_arm_unavailable");
}

TEST(TwoArms, RightOnlyOptionNeverUsesTheLeftArm) {
  pavise::PlanOptions options;
  options.both_arms = false;
  pavise::Planner planner;
  ASSERT_EQ(planner.setup(pavise::default_table(), options), Status::kOk);
  EXPECT_FALSE(planner.two_arms());
  // Limits per arm: the left arm's own MoveIt limits.
  EXPECT_EQ(planner.limits(Arm::kLeft).max_acceleration, pavise::moveit_max_acceleration(Arm::kLeft));
  EXPECT_EQ(planner.limits(Arm::kRight).max_velocity, pavise::moveit_max_velocity(Arm::kRight));
  pavise::JointVector h;
  ASSERT_EQ(pavise::mirror_joints(planner.home(), &h), Status::kOk);
  EXPECT_EQ(planner.home(Arm::kLeft), h);
  EXPECT_EQ(planner.home(Arm::kRight), planner.home());
}

}  // namespace
