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
#include <map>
#include <string>

namespace pavise {
namespace tables {
extern const Table patch_mirror;  // gen/regression/table_patch_mirror.cpp (host_tools/tables/patch_mirror.json)
}  // namespace tables
}  // namespace pavise

namespace {

using pavise::Arm;
using pavise::Plan;
using pavise::Status;

// Equal limits for both arms (the right arm's MoveIt limits as custom limits): then the left arm's problem is exactly
// the right arm's on the mirrored throw.
pavise::PlanOptions equal_limits() {
  pavise::PlanOptions o;
  o.limit_profile = pavise::LimitProfile::kCustom;
  o.limits.max_velocity = pavise::moveit_max_velocity(Arm::kRight);
  o.limits.max_acceleration = pavise::moveit_max_acceleration(Arm::kRight);
  return o;
}

pavise::ObjectState mirrored(const pavise::ObjectState& o) {
  pavise::ObjectState m;
  EXPECT_EQ(pavise::mirror_object(o, &m), Status::kOk);
  return m;
}

// The paper's one-arm table (the left arm tucked).
const pavise::Table& one_arm_table() {
  const pavise::Table* t = pavise::find_table("home_070");
  EXPECT_NE(t, nullptr);
  return *t;
}

TEST(TwoArms, OneArmTableAnswersTheLeftHalfWithLeftArmUnavailable) {
  const pavise::Table& t = one_arm_table();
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

// The generated two-arm table (its world rests the left arm at the mirror image of its home, with its shield):
// home_opt, the optimised home.
const pavise::Table& two_arm_table() {
  const pavise::Table* t = pavise::find_table("home_opt");
  EXPECT_NE(t, nullptr);
  return *t;
}

struct TwoArmFixture {
  const pavise::Table& table = two_arm_table();
  pavise::Planner both, right_only;
  Plan p, r1, q1;  // two-arm plan of a throw; right-only plans of the throw and of its mirror image
};

TEST(TwoArms, EarliestArrivalAcrossArmsAndLeftPlansMirrorRightOnes) {
  static TwoArmFixture f;
  ASSERT_TRUE(pavise::table_serves_both_arms(f.table));
  const pavise::PlanOptions same = equal_limits();
  pavise::PlanOptions one = same;
  one.both_arms = false;
  ASSERT_EQ(f.both.setup(f.table, same), Status::kOk);
  ASSERT_EQ(f.right_only.setup(f.table, one), Status::kOk);
  ASSERT_TRUE(f.both.two_arms());
  ASSERT_FALSE(f.right_only.two_arms());
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0x2b};
  const std::size_t n = pavise_test::cases(3000);
  std::size_t left_plans = 0, right_plans = 0, both_candidates = 0;
  for (std::size_t c = 0; c < 2 * n; ++c) {
    // Right-half throws and their mirror images (the left half), alternately.
    const pavise::ObjectState base = rng.next_throw();
    const pavise::ObjectState o = c % 2 ? mirrored(base) : base;
    const pavise::ObjectState m = mirrored(o);
    {
      pavise_test::NoHeapScope no_heap;
      f.both.plan(o, &f.p);
      f.right_only.plan(o, &f.r1);
      f.right_only.plan(m, &f.q1);  // the left arm's problem, in the table's frame
    }
    const Plan& p = f.p;
    // Work: the sum of the two one-arm searches' enumeration, within twice the one-arm bound.
    EXPECT_LE(p.work.lookups, pavise::kMaxArmCandidates);
    EXPECT_LE(p.work.candidates, pavise::kMaxArmCandidates);
    if (p.landing.status == Status::kOk) {
      EXPECT_EQ(p.work.candidates, f.r1.work.candidates + f.q1.work.candidates);
      EXPECT_EQ(p.work.covered, f.r1.work.covered + f.q1.work.covered);
      both_candidates += f.r1.work.covered > 0 && f.q1.work.covered > 0;
    }
    if (!f.r1.has_plan && !f.q1.has_plan) {
      EXPECT_FALSE(p.has_plan);
      if (p.landing.status == Status::kOk) {
        EXPECT_EQ(p.status, Status::kNotCovered);
      }
      continue;
    }
    ASSERT_TRUE(p.has_plan);
    const bool left_wins =
        !f.r1.has_plan || (f.q1.has_plan && f.q1.execution_time < f.r1.execution_time);  // ties: the right arm
    EXPECT_EQ(p.arm, left_wins ? Arm::kLeft : Arm::kRight);
    const Plan& ref = left_wins ? f.q1 : f.r1;
    EXPECT_EQ(p.execution_time, ref.execution_time);
    EXPECT_EQ(p.margin, p.arrival_time - p.execution_time);
    EXPECT_EQ(p.goal_state.key(), ref.goal_state.key());
    EXPECT_EQ(p.candidate, ref.candidate);
    EXPECT_EQ(p.status, p.margin >= 0.0 ? Status::kOk : Status::kLate);
    if (left_wins) {
      ++left_plans;
      pavise::Trajectory expect;
      ASSERT_EQ(pavise::mirror_trajectory(ref.trajectory, &expect), Status::kOk);
      ASSERT_EQ(p.trajectory.waypoints.size(), expect.waypoints.size());
      for (std::size_t k = 0; k < expect.waypoints.size(); ++k)
        EXPECT_EQ(p.trajectory.waypoints[k], expect.waypoints[k]);
      EXPECT_EQ(p.trajectory.waypoints[0], f.both.home(Arm::kLeft));
      pavise::JointVector g;
      ASSERT_EQ(pavise::mirror_joints(ref.goal_joints, &g), Status::kOk);
      EXPECT_EQ(p.goal_joints, g);
      // The goal pose is the left arm's shield at the goal joints (up to the lattice's cell-centre rounding, as
      // for the right arm), and the mirror image of the table state's pose.
      pavise::Pose s;
      ASSERT_EQ(pavise::shield_pose(Arm::kLeft, p.goal_joints, &s), Status::kOk);
      EXPECT_LE((s.position - p.goal_pose.position).norm(), 1e-6);
      pavise::Pose rp;
      ASSERT_EQ(pavise::mirror_pose(ref.goal_pose, &rp), Status::kOk);
      EXPECT_EQ(rp.position, p.goal_pose.position);
    } else {
      ++right_plans;
      EXPECT_EQ(p.trajectory.duration, ref.trajectory.duration);
      EXPECT_EQ(p.goal_joints, ref.goal_joints);
    }
  }
  std::printf("%zu throws (half mirrored): %zu left-arm plans, %zu right-arm plans, %zu with candidates of both arms\n",
              2 * n, left_plans, right_plans, both_candidates);
  EXPECT_GT(left_plans, n / 2);
  EXPECT_GT(right_plans, n / 2);
}

TEST(TwoArms, LeftPlansUseTheLeftArmsLimits) {
  static TwoArmFixture f;
  ASSERT_EQ(f.both.setup(f.table), Status::kOk);  // MoveIt limits: each arm its own
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0x2c};
  const pavise::JointLimits& ll = f.both.limits(Arm::kLeft);
  EXPECT_EQ(ll.max_acceleration, pavise::moveit_max_acceleration(Arm::kLeft));
  std::size_t left = 0;
  static pavise::Trajectory retimed;
  for (std::size_t c = 0; c < pavise_test::cases(1000); ++c) {
    const pavise::ObjectState o = mirrored(rng.next_throw());
    {
      pavise_test::NoHeapScope no_heap;
      f.both.plan(o, &f.p);
    }
    if (!f.p.has_plan || f.p.arm != Arm::kLeft) continue;
    ++left;
    // Reference: the left waypoints timed directly with the left arm's limits.
    const auto& w = f.p.trajectory.waypoints;
    ASSERT_EQ(pavise::time_path(&w[0], w.size(), ll, pavise::TimingOptions{}, &retimed), Status::kOk);
    EXPECT_EQ(retimed.duration, f.p.trajectory.duration);
    for (double t = 0.0; t <= f.p.trajectory.duration; t += 0.01) {
      pavise::TrajectorySample s;
      ASSERT_EQ(pavise::sample(f.p.trajectory, t, &s), Status::kOk);
      for (int j = 0; j < 7; ++j) {
        EXPECT_LE(std::fabs(s.velocity(j)), ll.max_velocity(j) * (1 + 1e-9));
        EXPECT_LE(std::fabs(s.acceleration(j)), ll.max_acceleration(j) * (1 + 1e-9));
      }
    }
  }
  std::printf("%zu left-arm plans timed with the left limits\n", left);
  EXPECT_GT(left, pavise_test::cases(1000) / 2);
}

TEST(TwoArms, LeftReplanIsTheMirroredRightReplan) {
  static TwoArmFixture f;
  const pavise::PlanOptions same = equal_limits();
  pavise::PlanOptions one = same;
  one.both_arms = false;
  ASSERT_EQ(f.both.setup(f.table, same), Status::kOk);
  ASSERT_EQ(f.right_only.setup(f.table, one), Status::kOk);
  static pavise::Replan left, right;
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0x2d};
  std::size_t compared = 0, accepted = 0, differ = 0;
  std::map<std::string, std::size_t> by_status;
  for (std::size_t c = 0; c < pavise_test::cases(300); ++c) {
    const pavise::ObjectState o = mirrored(rng.next_throw());
    f.both.plan(o, &f.p);
    if (!f.p.has_plan || f.p.arm != Arm::kLeft) continue;
    // Mid-motion, a new estimate: 5 cm off in y.
    const double elapsed = 0.3 * f.p.execution_time;
    pavise::ObjectState next = pavise_test::advance(o, elapsed);
    next.velocity(1) += 0.05 / std::fmax(f.p.arrival_time - elapsed, 0.1);
    const pavise::CurrentMotion cur{&f.p.trajectory, nullptr, Arm::kLeft};
    pavise::Trajectory mirrored_path;
    ASSERT_EQ(pavise::mirror_trajectory(f.p.trajectory, &mirrored_path), Status::kOk);
    const pavise::CurrentMotion cur_r{&mirrored_path, nullptr, Arm::kRight};
    Status sl, sr;
    {
      pavise_test::NoHeapScope no_heap;
      sl = f.both.replan(next, cur, elapsed, pavise::ReplanOptions{}, &left);
      sr = f.right_only.replan(mirrored(next), cur_r, elapsed, pavise::ReplanOptions{}, &right);
    }
    ++compared;
    // Everything before the motion check is the mirrored right replan's, exactly.
    EXPECT_EQ(left.landing.status, right.landing.status);
    EXPECT_EQ(left.work.candidates, right.work.candidates);
    EXPECT_EQ(left.work.covered, right.work.covered);
    EXPECT_EQ(left.work.durations, right.work.durations);
    EXPECT_LE(left.work.lookups, pavise::kMaxCandidates);
    EXPECT_LE(left.work.retimes, pavise::kMaxReplanChecks);
    // The left arm's check runs in the mirror frame on the images of the true primitives; the right replan of the
    // mirrored throw checks the right arm's own. The two differ by the four boxes that are 1 mm off their mirror
    // images, so the checks' samples may differ, and near a contact even their answers.
    if (sl != sr || left.candidate != right.candidate) {
      ++differ;
      continue;
    }
    EXPECT_NE(sl, Status::kMotionModelMismatch);
    ++by_status[pavise::status_name(sl)];
    if (!left.has_plan) continue;
    ++accepted;
    EXPECT_EQ(left.arm, Arm::kLeft);
    EXPECT_EQ(left.check.status, Status::kOk);
    EXPECT_EQ(left.goal_state.key(), right.goal_state.key());
    pavise::JointVector g;
    ASSERT_EQ(pavise::mirror_joints(right.goal_joints, &g), Status::kOk);
    EXPECT_EQ(left.goal_joints, g);
    EXPECT_EQ(left.trajectory.duration, right.trajectory.duration);
    for (int k = 0; k <= 10; ++k) {
      const double t = left.trajectory.duration * k / 10.0;
      pavise::TrajectorySample a, b;
      ASSERT_EQ(pavise::sample(left.trajectory, t, &a), Status::kOk);
      ASSERT_EQ(pavise::sample(right.trajectory, t, &b), Status::kOk);
      pavise::JointVector mb;
      ASSERT_EQ(pavise::mirror_joints(b.position, &mb), Status::kOk);
      EXPECT_EQ(a.position, mb);
    }
  }
  std::printf(
      "%zu left replans compared with the mirrored right replans: %zu accepted alike, %zu differ (the 1 mm "
      "boxes)\n",
      compared, accepted, differ);
  for (const auto& kv : by_status) std::printf("  %s: %zu\n", kv.first.c_str(), kv.second);
  EXPECT_GT(compared, 20u);
  EXPECT_GT(accepted, compared / 2);
  EXPECT_LE(differ, compared / 10);
  // A one-arm planner refuses to move the left arm.
  pavise::Planner one_arm;
  ASSERT_EQ(one_arm.setup(one_arm_table()), Status::kOk);
  pavise::ArmState st;
  st.position = one_arm.home(Arm::kLeft);
  st.arm = Arm::kLeft;
  EXPECT_EQ(one_arm.replan(rng.next_throw(), st, pavise::ReplanOptions{}, &left), Status::kLeftArmUnavailable);
}

TEST(TwoArms, GeneratedMirroredHomeTableServesBothHalves) {
  // A table generated with the left arm resting at the mirror image of an off-centre home (shield at y = -0.15),
  // over a patch up to the middle of the cap: landings near y = 0 are served by the arm of their half, and the plan
  // is the earliest arrival across both arms (the one-arm planner on the throw and on its mirror image is the
  // reference).
  const pavise::Table& t = pavise::tables::patch_mirror;
  ASSERT_TRUE(pavise::table_serves_both_arms(t));
  static pavise::Planner both, one;
  const pavise::PlanOptions same = equal_limits();
  pavise::PlanOptions right_only = same;
  right_only.both_arms = false;
  ASSERT_EQ(both.setup(t, same), Status::kOk);
  ASSERT_EQ(one.setup(t, right_only), Status::kOk);
  ASSERT_TRUE(both.two_arms());
  static Plan p, r1, q1;
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0x2e};
  std::size_t compete = 0, left = 0, right = 0, n = 0;
  for (std::size_t c = 0; c < pavise_test::cases(20000); ++c) {
    // Throws aimed across the middle: a start 8 m out, azimuth in [-0.12, 0.12], the protocol's speeds and heights.
    pavise::ObjectState o = rng.next_throw();
    const double az = rng.u(-0.12, 0.12);
    const double ca = std::cos(az), sa = std::sin(az);
    const pavise::Vec3 p0 = o.position, v0 = o.velocity;
    const double r0 = std::hypot(p0(0), p0(1)), rv = std::hypot(v0(0), v0(1));
    o.position = pavise::Vec3(r0 * ca, r0 * sa, p0(2));
    o.velocity = pavise::Vec3(-rv * ca, -rv * sa, v0(2));
    {
      pavise_test::NoHeapScope no_heap;
      both.plan(o, &p);
      one.plan(o, &r1);
      one.plan(mirrored(o), &q1);
    }
    if (p.landing.status != Status::kOk) continue;
    ++n;
    EXPECT_LE(p.work.lookups, pavise::kMaxArmCandidates);
    compete += r1.work.covered > 0 && q1.work.covered > 0;
    if (!r1.has_plan && !q1.has_plan) {
      EXPECT_FALSE(p.has_plan);
      continue;
    }
    ASSERT_TRUE(p.has_plan);
    const bool left_wins = !r1.has_plan || (q1.has_plan && q1.execution_time < r1.execution_time);
    EXPECT_EQ(p.arm, left_wins ? Arm::kLeft : Arm::kRight);
    EXPECT_EQ(p.execution_time, left_wins ? q1.execution_time : r1.execution_time);
    (left_wins ? left : right) += 1;
  }
  std::printf(
      "patch_mirror, %zu landings near the middle: %zu with candidates of both arms, %zu left, %zu right plans\n", n,
      compete, left, right);
  // The generated goal region keeps lattice cells with centre y < 0 only, so each landing cell belongs to one half
  // and only one arm's candidates are covered: the arms split the cap at y = 0 (docs/planner.md, "Two arms").
  EXPECT_EQ(compete, 0u);
  EXPECT_GT(left, 0u);
  EXPECT_GT(right, 0u);
}

}  // namespace

TEST(TwoArms, ReplansOfEitherArmOnTheGeneratedTwoArmTable) {
  // Mid-motion replans on the generated mirrored-home table: the motion check follows the table's world (the other
  // arm at rest at its home's mirror, with its shield), so both arms replan; a left replan's check runs in the mirror
  // frame on the images of the true primitives. tests/host/test_replan_verification checks such replans with FCL.
  const pavise::Table& t = pavise::tables::patch_mirror;
  static pavise::Planner both;
  ASSERT_EQ(both.setup(t), Status::kOk);
  ASSERT_TRUE(both.two_arms());
  static Plan p;
  static pavise::Replan r;
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0x2f};
  std::size_t tried[2] = {0, 0}, replanned[2] = {0, 0};
  std::map<std::string, std::size_t> by_status[2];
  for (std::size_t c = 0; c < pavise_test::cases(3000); ++c) {
    pavise::ObjectState o = rng.next_throw();
    const double az = rng.u(-0.12, 0.12);
    const double ca = std::cos(az), sa = std::sin(az);
    const pavise::Vec3 p0 = o.position, v0 = o.velocity;
    const double r0 = std::hypot(p0(0), p0(1)), rv = std::hypot(v0(0), v0(1));
    o.position = pavise::Vec3(r0 * ca, r0 * sa, p0(2));
    o.velocity = pavise::Vec3(-rv * ca, -rv * sa, v0(2));
    both.plan(o, &p);
    if (!p.has_plan) continue;
    // Mid-motion, a new estimate 3 cm off in y.
    const double elapsed = 0.3 * p.execution_time;
    pavise::ObjectState next = pavise_test::advance(o, elapsed);
    next.velocity(1) += 0.03 / std::fmax(p.arrival_time - elapsed, 0.1);
    const int a = p.arm == Arm::kLeft ? 1 : 0;
    ++tried[a];
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = both.replan(next, pavise::CurrentMotion{&p.trajectory, nullptr, p.arm}, elapsed, pavise::ReplanOptions{}, &r);
    }
    EXPECT_NE(s, Status::kMotionModelMismatch);
    ++by_status[a][pavise::status_name(s)];
    EXPECT_EQ(r.arm, p.arm);
    EXPECT_LE(r.work.retimes, pavise::kMaxReplanChecks);
    if (!r.has_plan) continue;
    ++replanned[a];
    EXPECT_EQ(r.check.status, Status::kOk);
    pavise::Pose shield;
    ASSERT_EQ(pavise::shield_pose(r.arm, r.goal_joints, &shield), Status::kOk);
    EXPECT_LT((shield.position - r.goal_pose.position).norm(), 1e-9);
  }
  std::printf("replans on the two-arm patch: right %zu of %zu, left %zu of %zu\n", replanned[0], tried[0], replanned[1],
              tried[1]);
  for (int a = 0; a < 2; ++a)
    for (const auto& kv : by_status[a])
      std::printf("  %s arm %s: %zu\n", a ? "left" : "right", kv.first.c_str(), kv.second);
  EXPECT_GT(replanned[0], tried[0] / 2);
  EXPECT_GT(replanned[1], tried[1] / 2);
  EXPECT_GT(tried[1], 20u);
}
