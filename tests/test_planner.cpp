// The runtime planner on the committed default table: the worst-case work bound holds (counted, not timed) over
// every covered goal state and over seeded random throws; no heap; plans are well formed; bad input gets a status.
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"
#include "protocol_throws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

using pavise::Status;

using ThrowGen = pavise_test::ThrowRng;

// Inverse of pavise::extra_order_key (yaw 6 | pitch 6 | x 10 | y 10 | z 10 | roll 6 | free 8), restated here.
pavise::LatticeState from_extra_key(std::uint64_t e) {
  const auto position = [e](int shift) {
    return static_cast<std::int16_t>(static_cast<std::int32_t>((e >> shift) & 0x3FF) - pavise::kKeyPositionBias);
  };
  pavise::LatticeState s;
  s.i[pavise::kAxisYaw] = static_cast<std::int16_t>((e >> 50) & 0x3F);
  s.i[pavise::kAxisPitch] = static_cast<std::int16_t>((e >> 44) & 0x3F);
  s.i[pavise::kAxisX] = position(34);
  s.i[pavise::kAxisY] = position(24);
  s.i[pavise::kAxisZ] = position(14);
  s.i[pavise::kAxisRoll] = static_cast<std::int16_t>((e >> 8) & 0x3F);
  s.i[pavise::kAxisFree] = static_cast<std::int16_t>(e & 0xFF);
  return s;
}

// The worst case of one plan_block call, from the table's proven bounds and the compile-time capacities (a two-arm
// table: the candidates of both arms).
struct Bound {
  std::uint32_t lookups, ik_calls, greedy_steps, timings, heuristic_evals;
};
Bound bound_of(const pavise::Table& t) {
  const std::uint32_t c = static_cast<std::uint32_t>(pavise::table_serves_both_arms(t) ? pavise::kMaxArmCandidates
                                                                                       : pavise::kMaxCandidates);
  const std::uint32_t chain = t.max_chain;
  Bound b{};
  b.lookups = c;
  b.timings = c;
  b.greedy_steps = c * chain;
  b.ik_calls = c * (1 + 1 + chain);  // goal IK for the bound, attractor IK (straight paths), chain states
  b.heuristic_evals = c * chain * static_cast<std::uint32_t>(pavise::kNumPrimitives);
  return b;
}

void expect_within(const pavise::PlanWork& w, const Bound& b) {
  EXPECT_LE(w.lookups, b.lookups);
  EXPECT_LE(w.ik_calls, b.ik_calls);
  EXPECT_LE(w.greedy_steps, b.greedy_steps);
  EXPECT_LE(w.timings, b.timings);
  EXPECT_LE(w.lattice.heuristic_evals, b.heuristic_evals);
}

TEST(Planner, DefaultTableValidates) {
  EXPECT_EQ(pavise::validate_table(pavise::default_table()), Status::kOk);
  for (std::size_t i = 0; i < pavise::table_count(); ++i) {
    EXPECT_EQ(pavise::validate_table(*pavise::table_at(i)), Status::kOk) << pavise::table_at(i)->name;
  }
}

// The table codecs (ctmp/table_index.hpp) against their restatements in this file: every stored extra key and
// position code decodes to the state the restatement gives, and encoding it again gives the stored value back.
TEST(Planner, CodecsAgreeWithTheirRestatementAndRoundTrip) {
  const pavise::Table& t = pavise::default_table();
  for (std::uint32_t k = 0; k < t.extra_count; ++k) {
    const pavise::LatticeState s = pavise::extra_key_state(t.extra_key[k]);
    ASSERT_EQ(s, from_extra_key(t.extra_key[k])) << k;
    ASSERT_EQ(pavise::extra_order_key(s), t.extra_key[k]) << k;
    ASSERT_EQ(pavise::extra_pose_prefix(t.extra_key[k]), t.extra_key[k] >> 14) << k;
  }
  const pavise::LatticeAxis& ay = t.spec.axis[pavise::kAxisY];
  const pavise::LatticeAxis& az = t.spec.axis[pavise::kAxisZ];
  for (std::uint32_t k = 0; k < t.state_count; k += 97) {
    const std::int32_t code = t.position_code[k];
    pavise::LatticeState s;
    pavise::position_from_code(t.spec, t.position_code[k], &s);
    ASSERT_EQ(s.i[pavise::kAxisZ], az.min_index + code % az.count);
    ASSERT_EQ(s.i[pavise::kAxisY], ay.min_index + (code / az.count) % ay.count);
    ASSERT_EQ(s.i[pavise::kAxisX], t.spec.axis[pavise::kAxisX].min_index + code / az.count / ay.count);
    ASSERT_EQ(pavise::position_code(t.spec, s), t.position_code[k]);
    const std::uint16_t w = t.state_region[k];
    ASSERT_EQ(pavise::region_word(pavise::region_of_word(w), pavise::direct_of_word(w)), w);
  }
  for (std::int32_t r = -1; r <= pavise::kRollMaskBits; ++r) {
    const std::uint64_t mask = 0x8000000000000005ull;  // rolls 0, 2 and 63
    const bool has = r == 0 || r == 2 || r == 63;
    EXPECT_EQ(pavise::roll_mask_has(mask, r), has) << r;
    EXPECT_EQ(pavise::roll_mask_rank(mask, r), has ? (r == 0 ? 0 : r == 2 ? 1 : 2) : -1) << r;
  }
  EXPECT_EQ(pavise::roll_mask_count(0x8000000000000005ull), 3);
}

// Every covered goal state of the default table: the walk reaches the attractor within the region's bound, and
// that bound within the table's.
TEST(Planner, EveryCoveredStateWalksWithinItsBound) {
  const pavise::Table& t = pavise::default_table();
  pavise::TableGoal region;
  ASSERT_EQ(pavise::table_goal(t, &region), Status::kOk);
  const pavise::Heuristic h = pavise::table_heuristic(t);
  const std::int32_t n_pitch = t.goal.pitch_max - t.goal.pitch_min + 1, n_free = t.goal.free_max - t.goal.free_min + 1;
  const pavise::LatticeAxis& ay = t.spec.axis[pavise::kAxisY];
  const pavise::LatticeAxis& az = t.spec.axis[pavise::kAxisZ];
  std::size_t walked = 0, longest = 0;
  pavise::GreedyChain chain;
  for (std::uint32_t cell = 0; cell < t.cell_count; ++cell) {
    // Decode the cell: ((yaw_off * n_pitch + pitch_off) * n_roll + roll_rank) * n_free + free_off, one roll here.
    ASSERT_EQ(t.goal.roll_mask, 1u) << "the decoding below assumes the single roll 0";
    const std::int32_t free_off = static_cast<std::int32_t>(cell) % n_free;
    const std::int32_t pitch_off = (static_cast<std::int32_t>(cell) / n_free) % n_pitch;
    const std::int32_t yaw_off = static_cast<std::int32_t>(cell) / n_free / n_pitch;
    for (std::uint32_t k = t.cell_begin[cell]; k < t.cell_begin[cell + 1]; ++k) {
      const std::int32_t code = t.position_code[k];
      pavise::LatticeState s;
      s.i[pavise::kAxisZ] = static_cast<std::int16_t>(az.min_index + code % az.count);
      s.i[pavise::kAxisY] = static_cast<std::int16_t>(ay.min_index + (code / az.count) % ay.count);
      s.i[pavise::kAxisX] =
          static_cast<std::int16_t>(t.spec.axis[pavise::kAxisX].min_index + code / az.count / ay.count);
      s.i[pavise::kAxisRoll] = 0;
      s.i[pavise::kAxisPitch] = static_cast<std::int16_t>(t.goal.pitch_min + pitch_off);
      s.i[pavise::kAxisYaw] =
          static_cast<std::int16_t>((t.goal.yaw_first + yaw_off) % t.spec.axis[pavise::kAxisYaw].count);
      s.i[pavise::kAxisFree] = static_cast<std::int16_t>(t.goal.free_min + free_off);
      std::uint32_t r = 0;
      Status walk;
      {
        pavise_test::NoHeapScope no_heap;
        ASSERT_EQ(pavise::table_lookup(t, s, &r), Status::kOk);
        ASSERT_EQ(r, static_cast<std::uint32_t>(t.state_region[k] & 0x7FFFu));
        walk = pavise::greedy_walk(t.spec, h, region.predicate(), s,
                                   pavise::LatticeState::from_key(t.regions[r].attractor), t.regions[r].chain_bound,
                                   &chain);
      }
      ASSERT_EQ(walk, Status::kOk);
      ASSERT_LE(chain.size() - 1, t.regions[r].chain_bound);
      ASSERT_LE(t.regions[r].chain_bound, t.max_chain);
      longest = std::max(longest, chain.size() - 1);
      ++walked;
    }
  }
  // The extra goal states (free angles outside the window): every covered one walks the same way.
  std::size_t extra_walked = 0;
  for (std::uint32_t k = 0; k < t.extra_count; ++k) {
    const pavise::LatticeState s = from_extra_key(t.extra_key[k]);
    ASSERT_EQ(pavise::extra_order_key(s), t.extra_key[k]);
    ASSERT_LT(pavise::table_cell(t, s), 0) << "an extra goal state lies outside the window";
    std::uint32_t r = 0, first = 0;
    Status found, walk = Status::kOk;
    std::uint32_t n_pose = 0;
    {
      pavise_test::NoHeapScope no_heap;
      EXPECT_TRUE(pavise::table_goal_contains(region, s));
      n_pose = pavise::table_extra_states(t, s, &first);
      found = pavise::table_lookup(t, s, &r);
      if (found == Status::kOk) {
        walk = pavise::greedy_walk(t.spec, h, region.predicate(), s,
                                   pavise::LatticeState::from_key(t.regions[r].attractor), t.regions[r].chain_bound,
                                   &chain);
      }
    }
    // table_extra_states of its own pose lists it.
    ASSERT_GE(n_pose, 1u);
    ASSERT_LE(n_pose, t.max_extra_per_pose);
    ASSERT_TRUE(k >= first && k < first + n_pose);
    if (t.extra_region[k] == pavise::kExtraNotCovered) {
      EXPECT_EQ(found, Status::kNotCovered);
      continue;
    }
    ASSERT_EQ(found, Status::kOk);
    ASSERT_EQ(walk, Status::kOk);
    ASSERT_LE(chain.size() - 1, t.regions[r].chain_bound);
    longest = std::max(longest, chain.size() - 1);
    ++extra_walked;
  }
  std::printf("walked %zu window states and %zu extra goal states (of %u)\n", walked, extra_walked, t.extra_count);
  EXPECT_EQ(walked, t.state_count);
  EXPECT_EQ(longest, t.max_chain);
}

// The planner tries the extra goal states: for each one, a throw landing in its cell from its direction gets it
// among the candidates, and the candidate count stays within kMaxCandidates.
TEST(Planner, ExtraGoalStatesAreCandidates) {
  const pavise::Table& t = pavise::default_table();
  pavise::TableGoal goal;
  ASSERT_EQ(pavise::table_goal(t, &goal), Status::kOk);
  for (std::uint32_t k = 0; k < t.extra_count; ++k) {
    const pavise::LatticeState s = from_extra_key(t.extra_key[k]);
    // Its free-angle neighbours belong to G_S only if they are in the window or listed themselves.
    for (int df = -1; df <= 1; df += 2) {
      pavise::LatticeState o = s;
      o.i[pavise::kAxisFree] = static_cast<std::int16_t>(o.i[pavise::kAxisFree] + df);
      if (!pavise::state_in_spec(t.spec, o)) continue;
      bool listed = false;
      for (std::uint32_t j = 0; j < t.extra_count; ++j) listed = listed || t.extra_key[j] == pavise::extra_order_key(o);
      const bool window = pavise::table_cell(t, o) >= 0 && pavise::cap_goal_contains(goal.cap, o);
      EXPECT_EQ(pavise::table_goal_contains(goal, o), listed || window);
      std::uint32_t r = 0;
      if (!listed && !window) {
        EXPECT_EQ(pavise::table_lookup(t, o, &r), Status::kNotCovered);
      }
    }
    pavise::Pose pose;
    double fa = 0.0;
    ASSERT_EQ(pavise::state_to_pose(t.spec, s, &pose, &fa), Status::kOk);
    pavise::LandingPrediction l;
    l.status = Status::kOk;
    l.has_landing = true;
    l.on_cap = true;
    l.point = pose.position;
    l.velocity = -pose.rotation.col(0);
    pavise::LatticeState cand[pavise::kMaxCandidates];
    std::size_t n = 0;
    {
      pavise_test::NoHeapScope no_heap;
      n = pavise::goal_candidates(t, l, cand, pavise::kMaxCandidates);
    }
    ASSERT_LE(n, pavise::kMaxCandidates);
    bool listed = false;
    for (std::size_t i = 0; i < n; ++i) listed = listed || cand[i] == s;
    EXPECT_TRUE(listed) << "extra goal state " << k << " is not among the candidates of its own landing";
  }
}

TEST(Planner, RandomThrowsStayWithinTheWorkBoundWithoutHeap) {
  const pavise::Table& t = pavise::default_table();
  const Bound b = bound_of(t);
  ThrowGen gen{pavise_test::seed()};
  const std::size_t n = pavise_test::cases(100000);
  static pavise::Plan plan;
  std::size_t planned = 0, late = 0, not_covered = 0, outside = 0;
  pavise::PlanWork worst{};
  for (std::size_t i = 0; i < n; ++i) {
    const pavise::ObjectState o = gen.next_throw();
    Status st;
    {
      pavise_test::NoHeapScope no_heap;
      st = pavise::plan_block(t, o, {}, &plan);
    }
    expect_within(plan.work, b);
    worst.ik_calls = std::max(worst.ik_calls, plan.work.ik_calls);
    worst.greedy_steps = std::max(worst.greedy_steps, plan.work.greedy_steps);
    if (st == Status::kOk || st == Status::kLate) {
      ++planned;
      late += st == Status::kLate;
      ASSERT_TRUE(plan.has_plan);
      ASSERT_GE(plan.trajectory.waypoints.size(), 2u);
      // Starts at home, ends at the goal's joints, whose FK is the goal cell's shield pose.
      for (int j = 0; j < pavise::kArmJoints; ++j) EXPECT_EQ(plan.trajectory.waypoints[0](j), t.home_joints[j]);
      pavise::Pose fk;
      ASSERT_EQ(pavise::shield_pose(plan.goal_joints, &fk), Status::kOk);
      EXPECT_LT((fk.position - plan.goal_pose.position).norm(), 1e-9);
      EXPECT_LT((fk.rotation - plan.goal_pose.rotation).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_NEAR(plan.margin, plan.arrival_time - plan.execution_time, 1e-12);
      EXPECT_EQ(st == Status::kLate, plan.margin < 0.0);
      if (!plan.direct) {
        EXPECT_EQ(plan.chain.back().key(), t.regions[plan.region].attractor);
      }
      // The goal cell holds the landing point (the shield centre is within half a cell diagonal of it).
      EXPECT_LT((plan.goal_pose.position - plan.landing.point).norm(), 0.0174);
    } else if (st == Status::kNotCovered) {
      ++not_covered;
    } else {
      EXPECT_TRUE(st == Status::kOutsideCap || st == Status::kMissesSphere) << pavise::status_name(st);
      ++outside;
    }
    if (HasFailure()) return;
  }
  std::printf(
      "throws %zu: planned %zu (late %zu), not covered %zu, no landing on the cap %zu; worst ik %u, steps %u "
      "(bounds %u, %u)\n",
      n, planned, late, not_covered, outside, worst.ik_calls, worst.greedy_steps, b.ik_calls, b.greedy_steps);
  EXPECT_GT(planned, n / 2);
}

TEST(Planner, BadInputGetsAStatusAndNoPlan) {
  const pavise::Table& t = pavise::default_table();
  static pavise::Plan plan;
  pavise_test::NoHeapScope no_heap;
  auto run = [&](pavise::Vec3 p, pavise::Vec3 v) {
    pavise::ObjectState o;
    o.position = p;
    o.velocity = v;
    const Status st = pavise::plan_block(t, o, {}, &plan);
    EXPECT_FALSE(plan.has_plan);
    return st;
  };
  EXPECT_EQ(run({NAN, 0, 1}, {-5, 0, 0}), Status::kInvalidInput);
  EXPECT_EQ(run({8, 0, 1}, {-INFINITY, 0, 0}), Status::kInvalidInput);
  EXPECT_EQ(run({1e9, 0, 1}, {-5, 0, 0}), Status::kInvalidInput);
  EXPECT_EQ(run({8, 0, 1}, {-5e6, 0, 0}), Status::kInvalidInput);
  EXPECT_EQ(run({0.0, 0.0, 0.9}, {1, 0, 0}), Status::kStartsInside);
  EXPECT_EQ(run({8, 0, 1}, {5, 0, 0}), Status::kMissesSphere);
  EXPECT_EQ(pavise::plan_block(t, pavise::ObjectState{}, {}, nullptr), Status::kInvalidInput);
  pavise::Table other = t;
  other.urdf_hash ^= 1u;
  pavise::ObjectState o;
  o.position = {8, -0.5, 1.5};
  o.velocity = {-7, 0.4, 3};
  EXPECT_EQ(pavise::plan_block(other, o, {}, &plan), Status::kTableMismatch);
  other = t;
  other.schema_version += 1;
  EXPECT_EQ(pavise::plan_block(other, o, {}, &plan), Status::kTableMismatch);
}

// pavise's choice is never later than the paper's first-candidate choice on the same throw.
TEST(Planner, EarliestArrivalIsNeverLaterThanFirstCandidate) {
  const pavise::Table& t = pavise::default_table();
  ThrowGen gen{pavise_test::seed() + 7};
  static pavise::Plan a, b;
  pavise::PlanOptions first;
  first.choice = pavise::Choice::kFirstCandidate;
  const std::size_t n = pavise_test::cases(2000);
  double sum_a = 0, sum_b = 0;
  std::size_t planned = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise::ObjectState o = gen.next_throw();
    pavise::plan_block(t, o, {}, &a);
    pavise::plan_block(t, o, first, &b);
    ASSERT_EQ(a.has_plan, b.has_plan);
    if (!a.has_plan) continue;
    EXPECT_LE(a.execution_time, b.execution_time + 1e-12);
    sum_a += a.execution_time;
    sum_b += b.execution_time;
    ++planned;
  }
  ASSERT_GT(planned, 0u);
  const double m = static_cast<double>(planned);
  std::printf("mean execution time over %zu plans: earliest-arrival %.4f s, first-candidate %.4f s\n", planned,
              sum_a / m, sum_b / m);
}

// Limit profiles: the names, the numbers (restated from the PR2 MoveIt joint_limits.yaml and the URDF's velocity
// limits, 0.6 x the alpha-tested values), and bad input refused with a status, nothing clamped.
TEST(Planner, LimitProfilesParseAndRefuseBadInput) {
  pavise_test::NoHeapScope no_heap;
  for (const pavise::LimitProfile p :
       {pavise::LimitProfile::kMoveIt, pavise::LimitProfile::kUrdf, pavise::LimitProfile::kCustom}) {
    pavise::LimitProfile back = pavise::LimitProfile::kCustom;
    if (p == back) back = pavise::LimitProfile::kMoveIt;
    ASSERT_EQ(pavise::limit_profile_from_name(pavise::to_string(p), &back), Status::kOk);
    EXPECT_EQ(back, p);
  }
  EXPECT_STREQ(pavise::to_string(pavise::LimitProfile::kMoveIt), "moveit");
  EXPECT_STREQ(pavise::to_string(pavise::LimitProfile::kUrdf), "urdf");
  EXPECT_STREQ(pavise::to_string(static_cast<pavise::LimitProfile>(9)), "unknown");
  char long_name[200];
  for (char& c : long_name) c = 'm';
  long_name[199] = '\0';
  for (const char* bad : {"MoveIt", "", "moveit ", "urd", "urdfx", "unknown", static_cast<const char*>(long_name)}) {
    pavise::LimitProfile out = pavise::LimitProfile::kUrdf;
    EXPECT_EQ(pavise::limit_profile_from_name(bad, &out), Status::kInvalidInput) << bad;
    EXPECT_EQ(out, pavise::LimitProfile::kUrdf) << "untouched on failure";
  }
  pavise::LimitProfile out = pavise::LimitProfile::kMoveIt;
  EXPECT_EQ(pavise::limit_profile_from_name(nullptr, &out), Status::kInvalidInput);
  EXPECT_EQ(pavise::limit_profile_from_name("moveit", nullptr), Status::kInvalidInput);

  const double moveit_v[7] = {1.0, 1.0, 1.5, 1.5, 1.5, 1.5, 1.123352};
  const double moveit_a[7] = {1.0, 1.0, 2.0, 2.0, 5.0, 5.0, 5.0};
  const double urdf_v[7] = {0.6 * 3.48, 0.6 * 3.47, 0.6 * 5.45, 0.6 * 5.5, 0.6 * 6.0, 0.6 * 5.13, 0.6 * 6.0};
  pavise::JointLimits m{}, u{};
  ASSERT_EQ(pavise::limit_profile_limits(pavise::LimitProfile::kMoveIt, &m), Status::kOk);
  ASSERT_EQ(pavise::limit_profile_limits(pavise::LimitProfile::kUrdf, &u), Status::kOk);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(m.max_velocity(j), moveit_v[j]) << j;
    EXPECT_EQ(m.max_acceleration(j), moveit_a[j]) << j;
    EXPECT_NEAR(u.max_velocity(j), urdf_v[j], 1e-12) << j;
    EXPECT_EQ(u.max_acceleration(j), moveit_a[j]) << j;  // the URDF has no acceleration limits
  }
  pavise::JointLimits untouched = m;
  EXPECT_EQ(pavise::limit_profile_limits(pavise::LimitProfile::kCustom, &untouched), Status::kInvalidInput);
  EXPECT_EQ(untouched.max_velocity, m.max_velocity);
  EXPECT_EQ(pavise::limit_profile_limits(static_cast<pavise::LimitProfile>(3), &untouched), Status::kInvalidInput);
  EXPECT_EQ(pavise::limit_profile_limits(pavise::LimitProfile::kMoveIt, nullptr), Status::kInvalidInput);

  // Setup refuses a profile outside the enum and bad custom limits (zero, negative, NaN, Inf): no clamping.
  static pavise::Planner planner;
  const pavise::Table& t = pavise::default_table();
  pavise::PlanOptions o;
  o.limit_profile = static_cast<pavise::LimitProfile>(7);
  EXPECT_EQ(planner.setup(t, o), Status::kInvalidInput);
  EXPECT_FALSE(planner.ready());
  for (const double bad : {0.0, -1.0, static_cast<double>(NAN), static_cast<double>(INFINITY), 1e-320}) {
    for (int which = 0; which < 2; ++which) {
      o = pavise::PlanOptions{};
      o.limit_profile = pavise::LimitProfile::kCustom;
      o.limits = m;
      (which == 0 ? o.limits.max_velocity : o.limits.max_acceleration)(3) = bad;
      const Status st = planner.setup(t, o);
      if (bad == 1e-320) {  // positive and finite: accepted as given, not raised to anything
        ASSERT_EQ(st, Status::kOk);
        EXPECT_EQ((which == 0 ? planner.limits().max_velocity : planner.limits().max_acceleration)(3), bad);
      } else {
        EXPECT_EQ(st, Status::kInvalidInput) << bad << " " << which;
        EXPECT_FALSE(planner.ready());
      }
    }
  }
  // The named profile wins over whatever PlanOptions::limits holds.
  o = pavise::PlanOptions{};
  o.limit_profile = pavise::LimitProfile::kUrdf;
  o.limits.max_velocity.setConstant(NAN);
  o.limits.max_acceleration.setConstant(NAN);
  ASSERT_EQ(planner.setup(t, o), Status::kOk);
  EXPECT_EQ(planner.limits().max_velocity, u.max_velocity);
}

// Plans under each profile: a custom profile with the URDF numbers gives bit-identical plans to the named one, and
// every plan's duration is the timing law's on its own waypoints with the profile's limits (an independent timing).
TEST(Planner, LimitProfilesTimePlansWithTheirLimits) {
  const pavise::Table& t = pavise::default_table();
  static pavise::Planner moveit, urdf, custom;
  pavise::PlanOptions o;
  ASSERT_EQ(moveit.setup(t, o), Status::kOk);
  o.limit_profile = pavise::LimitProfile::kUrdf;
  ASSERT_EQ(urdf.setup(t, o), Status::kOk);
  o.limit_profile = pavise::LimitProfile::kCustom;
  o.limits = urdf.limits();
  ASSERT_EQ(custom.setup(t, o), Status::kOk);
  static pavise::Plan a, b, c;
  static pavise::Trajectory ref;
  ThrowGen gen{pavise_test::seed() + 11};
  const std::size_t n = pavise_test::cases(500);
  std::size_t planned = 0, faster = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise::ObjectState obj = gen.next_throw();
    {
      pavise_test::NoHeapScope no_heap;
      moveit.plan(obj, &a);
      urdf.plan(obj, &b);
      custom.plan(obj, &c);
    }
    ASSERT_EQ(b.status, c.status);
    ASSERT_EQ(b.has_plan, a.has_plan);  // coverage does not depend on the limits
    if (!b.has_plan) continue;
    ++planned;
    EXPECT_EQ(b.execution_time, c.execution_time);
    EXPECT_EQ(b.goal_joints, c.goal_joints);
    ASSERT_EQ(pavise::time_path(b.trajectory.waypoints.begin(), b.trajectory.waypoints.size(), urdf.limits(), {}, &ref),
              Status::kOk);
    EXPECT_EQ(ref.duration, b.execution_time);
    ASSERT_EQ(
        pavise::time_path(a.trajectory.waypoints.begin(), a.trajectory.waypoints.size(), moveit.limits(), {}, &ref),
        Status::kOk);
    EXPECT_EQ(ref.duration, a.execution_time);
    faster += b.execution_time < a.execution_time;
  }
  ASSERT_GT(planned, n / 4);
  EXPECT_GT(faster, 0u);  // the URDF velocities are higher: some plans must get faster
  std::printf("%zu plans, %zu faster under the URDF velocities\n", planned, faster);
}

}  // namespace
