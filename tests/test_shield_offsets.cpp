// Shield-centre offsets (docs/planner.md, "Shield-centre offsets"): the committed offset bounds are lower bounds of
// what they bound (recomputed from the runtime's lookups, IK and timing law), the offset poses are exactly those of
// an independent enumeration of the documented rule, the planner with offsets returns the fastest direct plan over
// centred and offset goals (a brute force that times every straight segment), and setup refuses what the bounds
// cannot serve.
#include <pavise/direct_goals.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"
#include "protocol_throws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <vector>

namespace {

using pavise::DirectGoals;
using pavise::LatticeState;
using pavise::Status;
using pavise::Table;

const Table& home_opt() {
  const Table* t = pavise::find_table("home_opt");
  EXPECT_NE(t, nullptr);
  return *t;
}

const DirectGoals& dg() {
  const DirectGoals* d = pavise::find_direct_goals(home_opt());
  EXPECT_NE(d, nullptr);
  return *d;
}

pavise::JointLimits bound_limits(const DirectGoals& d) {
  pavise::JointLimits l;
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    l.max_velocity(j) = d.offset_max_velocity[j];
    l.max_acceleration(j) = d.offset_max_acceleration[j];
  }
  return l;
}

pavise::PlanOptions offset_options(double radius = pavise::kMaxShieldOffset) {
  pavise::PlanOptions o;
  o.direct_goals = &dg();
  o.shield_offset = radius;
  return o;
}

// A state's group and position, decoded from the layout as documented (not through the runtime's helpers).
std::int64_t entry_of(const Table& t, const DirectGoals& d, const LatticeState& s) {
  const pavise::TableGoalRegion& g = t.goal;
  const int yaw_count = t.spec.axis[pavise::kAxisYaw].count;
  const int dy = ((s.i[pavise::kAxisYaw] - g.yaw_first) % yaw_count + yaw_count) % yaw_count;
  if (dy >= g.yaw_length || s.i[pavise::kAxisPitch] < g.pitch_min || s.i[pavise::kAxisPitch] > g.pitch_max) return -1;
  const int rank = pavise::roll_mask_rank(g.roll_mask, s.i[pavise::kAxisRoll]);
  if (rank < 0) return -1;
  const std::int64_t group =
      (static_cast<std::int64_t>(dy) * (g.pitch_max - g.pitch_min + 1) + (s.i[pavise::kAxisPitch] - g.pitch_min)) *
          pavise::roll_mask_count(g.roll_mask) +
      rank;
  const std::uint32_t code = pavise::position_code(t.spec, s);
  for (std::uint32_t i = 0; i < d.position_count; ++i) {
    if (d.position_code[i] == code) return group * d.position_count + i;
  }
  return -1;
}

TEST(ShieldOffsets, CommittedBoundsAreLowerBoundsOfTheDirectPlansTheyBound) {
  static pavise::Planner p;
  pavise::PlanOptions o;
  o.direct_goals = &dg();
  ASSERT_EQ(p.setup(home_opt(), o), Status::kOk);
  const DirectGoals& d = dg();
  ASSERT_GT(d.offset_bound_count, 0u);
  ASSERT_GT(d.offset_bound_quantum, 0.0);
  const pavise::JointLimits lim = bound_limits(d);
  // The bounds are the right arm's (the table's frame); the left arm's MoveIt wrist roll is faster: its factor is
  // the ratio of the two velocity limits.
  pavise::JointLimits right, left;
  ASSERT_EQ(pavise::limit_profile_limits(pavise::LimitProfile::kMoveIt, pavise::Arm::kRight, &right), Status::kOk);
  ASSERT_EQ(pavise::limit_profile_limits(pavise::LimitProfile::kMoveIt, pavise::Arm::kLeft, &left), Status::kOk);
  EXPECT_EQ(pavise::offset_bound_scale(d, right), 1.0);
  EXPECT_EQ(pavise::offset_bound_scale(d, left), right.max_velocity(6) / left.max_velocity(6));
  EXPECT_EQ(p.pose_bound_scale(pavise::Arm::kLeft), pavise::offset_bound_scale(d, left));
  // Every k-th position of every group: the least exact bound over its direct states, against the stored byte.
  const pavise::TableGoalRegion& g = home_opt().goal;
  const std::size_t stride = 29;  // every 29th position: about 100 positions x every group
  int checked = 0, with_plans = 0, below_cap = 0;
  for (std::uint32_t i = 0; i < d.position_count; i += static_cast<std::uint32_t>(stride)) {
    for (int dy = 0; dy < g.yaw_length; ++dy) {
      for (int pitch = g.pitch_min; pitch <= g.pitch_max; ++pitch) {
        LatticeState s;
        pavise::position_from_code(home_opt().spec, d.position_code[i], &s);
        s.i[pavise::kAxisYaw] =
            static_cast<std::int16_t>((g.yaw_first + dy) % home_opt().spec.axis[pavise::kAxisYaw].count);
        s.i[pavise::kAxisPitch] = static_cast<std::int16_t>(pitch);
        s.i[pavise::kAxisRoll] = 0;
        ASSERT_TRUE(pavise::roll_mask_has(g.roll_mask, 0));
        double least = INFINITY;
        for (int fa = d.free_min; fa <= d.free_max; ++fa) {
          s.i[pavise::kAxisFree] = static_cast<std::int16_t>(fa);
          std::uint32_t region = 0;
          bool direct = false;
          if (p.lookup(s, &region, &direct) != Status::kOk || !direct) continue;
          pavise::JointVector q;
          ASSERT_EQ(pavise::state_joints(home_opt().spec, s, &q), Status::kOk);
          least =
              std::fmin(least, pavise::segment_time_bound(p.home(), pavise::robot::unwrap_toward(p.home(), q), lim));
        }
        const std::int64_t e = entry_of(home_opt(), d, s);
        ASSERT_GE(e, 0);
        const std::uint8_t stored = d.offset_bound[e];
        ++checked;
        if (!std::isfinite(least)) {
          EXPECT_EQ(stored, pavise::kNoOffsetBound) << "a pose without direct plans has no bound";
          continue;
        }
        ++with_plans;
        ASSERT_NE(stored, pavise::kNoOffsetBound);
        EXPECT_LE(stored * d.offset_bound_quantum, least);
        // Rounded down, not further, below the cap one under the marker (2.54 s: beyond every on-cap flight).
        const double cap = (pavise::kNoOffsetBound - 1) * d.offset_bound_quantum;
        if (least < cap) {
          EXPECT_GT((stored + 1) * d.offset_bound_quantum, least);
          ++below_cap;
        } else {
          EXPECT_EQ(stored, pavise::kNoOffsetBound - 1);
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(with_plans, checked / 4);
  EXPECT_GT(below_cap, with_plans * 9 / 10);
}

// The documented rule, written out: cells within +-kOffsetReach of the landing cell but it, listed, each candidate
// orientation of the landing (as goal_candidates gives them: the centred candidates' orientations) facing the
// object, the tangent line's crossing of the disc plane within the radius of the centre, a bound below max_bound.
std::map<std::uint64_t, pavise::OffsetPose> independent_poses(const pavise::Planner& p,
                                                              const pavise::LandingPrediction& l, double radius,
                                                              double max_bound) {
  std::map<std::uint64_t, pavise::OffsetPose> out;
  const Table& t = *p.table();
  const DirectGoals& d = dg();
  LatticeState cand[pavise::kMaxCandidates];
  const std::size_t n = p.goal_candidates(l, cand, pavise::kMaxCandidates);
  if (n == 0) return out;
  for (int dx = -pavise::kOffsetReach; dx <= pavise::kOffsetReach; ++dx)
    for (int dy = -pavise::kOffsetReach; dy <= pavise::kOffsetReach; ++dy)
      for (int dz = -pavise::kOffsetReach; dz <= pavise::kOffsetReach; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        for (std::size_t k = 0; k < n; ++k) {
          LatticeState s = cand[k];
          s.i[pavise::kAxisX] = static_cast<std::int16_t>(s.i[pavise::kAxisX] + dx);
          s.i[pavise::kAxisY] = static_cast<std::int16_t>(s.i[pavise::kAxisY] + dy);
          s.i[pavise::kAxisZ] = static_cast<std::int16_t>(s.i[pavise::kAxisZ] + dz);
          s.i[pavise::kAxisFree] = static_cast<std::int16_t>(d.free_min);
          if (!pavise::state_in_spec(t.spec, s)) continue;
          pavise::Pose pose;
          double fa = 0.0;
          if (pavise::state_to_pose(t.spec, s, &pose, &fa) != Status::kOk) continue;
          const pavise::Vec3 nrm = pose.rotation.col(0);
          const double nv = nrm.dot(l.velocity);
          if (!(nv < 0.0)) continue;
          const double tau = nrm.dot(pose.position - l.point) / nv;
          const double off = (l.point + tau * l.velocity - pose.position).norm();
          if (off > radius) continue;
          const std::int64_t e = entry_of(t, d, s);
          if (e < 0 || d.offset_bound[e] == pavise::kNoOffsetBound) continue;
          const double bound = d.offset_bound[e] * d.offset_bound_quantum;
          if (!(bound < max_bound)) continue;
          out[s.key()] = pavise::OffsetPose{s, bound, l.time + tau, off};
        }
      }
  return out;
}

TEST(ShieldOffsets, OffsetPosesAreThoseOfTheDocumentedRule) {
  static pavise::Planner p;
  ASSERT_EQ(p.setup(home_opt(), offset_options()), Status::kOk);
  pavise_test::ThrowRng rng{21};
  static pavise::OffsetPose poses[4096];
  int landings = 0, total = 0;
  for (int i = 0; i < static_cast<int>(pavise_test::cases(200)); ++i) {
    const pavise::ObjectState o = rng.next_throw();
    const pavise::LandingPrediction l = pavise::predict_landing(o, p.goal().cap.params.surface);
    if (!l.has_landing) continue;
    const double max_bound = i % 2 == 0 ? INFINITY : 0.9;
    const std::size_t n = pavise::offset_goal_poses(home_opt(), dg(), l, 0.04, max_bound, poses, 4096);
    ASSERT_LE(n, 4096u);
    const auto expected = independent_poses(p, l, 0.04, max_bound);
    ++landings;
    total += static_cast<int>(n);
    ASSERT_EQ(n, expected.size()) << "throw " << i;
    for (std::size_t k = 0; k < n; ++k) {
      const auto it = expected.find(poses[k].state.key());
      ASSERT_NE(it, expected.end()) << "throw " << i;
      EXPECT_EQ(poses[k].bound, it->second.bound);
      EXPECT_NEAR(poses[k].crossing_time, it->second.crossing_time, 1e-12);
      EXPECT_NEAR(poses[k].offset, it->second.offset, 1e-12);
      EXPECT_LE(poses[k].offset, 0.04);
    }
  }
  EXPECT_GT(landings, 50);
  EXPECT_GT(total, landings * 10) << "offsets exist around most landings";
}

double direct_time(const pavise::Planner& p, pavise::Arm arm, const LatticeState& s, pavise::Trajectory* scratch) {
  pavise::JointVector q;
  if (pavise::state_joints(p.table()->spec, s, &q) != Status::kOk) return INFINITY;
  const pavise::JointVector w[2] = {p.home(), pavise::robot::unwrap_toward(p.home(), q)};
  if (pavise::time_path(w, 2, p.limits(arm), p.options().timing, scratch) != Status::kOk) return INFINITY;
  return scratch->duration;
}

// For the MoveIt limits (the bounds' own) and for faster ones (the bounds scaled, offset_bound_scale).
class FastestPlan : public ::testing::TestWithParam<bool> {};

TEST_P(FastestPlan, OverCentredAndOffsetGoals) {
  pavise::PlanOptions with = offset_options(), without = offset_options(0.0);
  with.both_arms = without.both_arms = false;  // the brute force enumerates the right arm's goals
  if (GetParam()) {
    pavise::JointLimits fast = bound_limits(dg());
    fast.max_velocity *= 1.2;
    fast.max_acceleration *= 2.0;
    with.limit_profile = without.limit_profile = pavise::LimitProfile::kCustom;
    with.limits = without.limits = fast;
  }
  static pavise::Planner pw, pn;
  ASSERT_EQ(pw.setup(home_opt(), with), Status::kOk);
  ASSERT_EQ(pn.setup(home_opt(), without), Status::kOk);
  static pavise::Plan a, b;
  static pavise::Trajectory scratch;
  static pavise::OffsetPose poses[4096];
  pavise_test::ThrowRng rng{7};
  int planned = 0, offset_plans = 0, in_time_with = 0, in_time_without = 0, capped = 0, exact = 0;
  double worst_gap = 0.0;
  for (int i = 0; i < static_cast<int>(pavise_test::cases(300)); ++i) {
    const pavise::ObjectState o = rng.next_throw();
    {
      pavise_test::NoHeapScope no_heap;
      pw.plan(o, &a);
    }
    pn.plan(o, &b);
    in_time_with += a.status == Status::kOk;
    in_time_without += b.status == Status::kOk;
    EXPECT_LE(a.work.offset_expansions, pavise::kMaxOffsetExpansions);
    if (b.has_plan) {
      ASSERT_TRUE(a.has_plan);
      EXPECT_LE(a.execution_time, b.execution_time) << "throw " << i;
    }
    if (!a.has_plan) continue;
    ++planned;
    if (a.offset > 0.0) {
      ++offset_plans;
      EXPECT_TRUE(a.direct);
      EXPECT_EQ(a.candidate, pavise::kOffsetGoalCandidate);
      EXPECT_LE(a.offset, pavise::kMaxShieldOffset);
      EXPECT_NEAR(a.arrival_time, a.landing.time, 0.02) << "the crossing is near the landing";
      EXPECT_EQ(a.margin, a.arrival_time - a.execution_time);
    }
    // Brute force over the centred plan and every offset pose's direct states.
    double best = b.has_plan ? b.execution_time : INFINITY;
    const std::size_t n = pavise::offset_goal_poses(home_opt(), dg(), a.landing, 0.04, INFINITY, poses, 4096);
    ASSERT_LE(n, 4096u);
    for (std::size_t k = 0; k < n; ++k) {
      for (int fa = dg().free_min; fa <= dg().free_max; ++fa) {
        LatticeState s = poses[k].state;
        s.i[pavise::kAxisFree] = static_cast<std::int16_t>(fa);
        std::uint32_t region = 0;
        bool direct = false;
        if (pw.lookup(s, &region, &direct) != Status::kOk || !direct) continue;
        best = std::fmin(best, direct_time(pw, pavise::Arm::kRight, s, &scratch));
      }
    }
    if (a.work.left_out > 0) {  // the search stopped at its caps: a valid plan, maybe not the fastest
      ++capped;
      EXPECT_GE(a.execution_time, best);
      continue;
    }
    ++exact;
    // The fastest within one quantum of the bounds (docs/planner.md), and never slower than the centred plan.
    EXPECT_LE(a.execution_time, best + dg().offset_bound_quantum) << "throw " << i;
    EXPECT_GE(a.execution_time, best) << "throw " << i;
    worst_gap = std::fmax(worst_gap, a.execution_time - best);
  }
  EXPECT_GT(planned, static_cast<int>(pavise_test::cases(100)));
  EXPECT_GT(offset_plans, planned / 10) << "offsets win often";
  // The scaled bounds of faster limits are looser (by 1/sqrt(2) here): more poses tie, more reach the cap.
  EXPECT_LT(capped, GetParam() ? planned / 4 : planned / 20);
  EXPECT_GT(in_time_with, in_time_without);
  std::printf("%d planned, %d to offset goals, %d capped, %d within a quantum (worst %.4f s)\n", planned, offset_plans,
              capped, exact, worst_gap);
  if (GetParam()) {
    EXPECT_LT(pw.pose_bound_scale(pavise::Arm::kRight), 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(ShieldOffsets, FastestPlan, ::testing::Values(false, true));

TEST(ShieldOffsets, SetupRefusesWhatTheBoundsCannotServe) {
  static pavise::Planner p;
  EXPECT_EQ(p.setup(home_opt(), offset_options()), Status::kOk);
  EXPECT_EQ(p.setup(home_opt(), offset_options(0.0)), Status::kOk);
  for (const double r :
       {-0.01, pavise::kMaxShieldOffset * 1.01, 0.5, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    EXPECT_EQ(p.setup(home_opt(), offset_options(r)), Status::kInvalidInput) << r;
    EXPECT_FALSE(p.ready());
  }
  pavise::PlanOptions o = offset_options();
  o.direct_goals = nullptr;  // no bounds
  EXPECT_EQ(p.setup(home_opt(), o), Status::kInvalidInput);
  o = offset_options();
  o.choice = pavise::Choice::kFirstCandidate;
  EXPECT_EQ(p.setup(home_opt(), o), Status::kInvalidInput);
  o = offset_options();
  o.direct_segments = false;  // direct goal states unused: no bounds
  EXPECT_EQ(p.setup(home_opt(), o), Status::kInvalidInput);
  // Limits faster than the bounds' on one joint: the bounds are scaled, so they stay lower bounds.
  o = offset_options();
  o.limit_profile = pavise::LimitProfile::kCustom;
  o.limits = bound_limits(dg());
  EXPECT_EQ(p.setup(home_opt(), o), Status::kOk);
  EXPECT_EQ(p.pose_bound_scale(pavise::Arm::kRight), 1.0);
  o.limits.max_acceleration(3) *= 4.0;
  EXPECT_EQ(p.setup(home_opt(), o), Status::kOk);
  EXPECT_EQ(p.pose_bound_scale(pavise::Arm::kRight), 0.5);
  // A table without direct goal states' bounds (the paper's homes have none).
  o = offset_options();
  o.direct_goals = nullptr;
  EXPECT_EQ(p.setup(*pavise::find_table("home_070"), o), Status::kInvalidInput);
}

}  // namespace
