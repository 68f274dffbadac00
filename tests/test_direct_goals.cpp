// Direct goal states (docs/tables.md, "Direct goal states"): the committed objects validate and pass their CRC, a
// changed shape or datum is refused, the one-bit lookup agrees with an independent decoding of the documented
// layout, and the planner with them plans no later than without them. The earliest-arrival search with its cheap
// screen is checked against a brute force over every direct candidate (straight segments timed one by one), and
// the screen's per-branch distance bounds against every solution of solve_ik.
#include <pavise/direct_goals.hpp>
#include <pavise/ik.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"
#include "direct_goals_layout.hpp"
#include "protocol_throws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace pavise {
namespace tables {
extern const Table patch_direct;  // gen/regression/table_patch_direct.cpp (host_tools/tables/patch_direct.json)
extern const DirectGoals direct_patch_direct;  // gen/regression/direct_patch_direct.cpp
}  // namespace tables
}  // namespace pavise

namespace {

using pavise::DirectGoals;
using pavise::LatticeState;
using pavise::Status;
using pavise::Table;

const Table& patch() { return pavise::tables::patch_direct; }
const DirectGoals& patch_dg() { return pavise::tables::direct_patch_direct; }

const Table& home_opt() {
  const Table* t = pavise::find_table("home_opt");
  EXPECT_NE(t, nullptr);
  return *t;
}

TEST(DirectGoals, CommittedObjectsValidateAndPassTheirIntegrityCheck) {
  EXPECT_EQ(pavise::validate_direct_goals(patch(), patch_dg()), Status::kOk);
  EXPECT_EQ(pavise::check_direct_goals_integrity(patch(), patch_dg()), Status::kOk);
  const DirectGoals* d = pavise::find_direct_goals(home_opt());
  ASSERT_NE(d, nullptr) << "home_opt ships direct goal states (host_tools/tables/home_opt.json)";
  EXPECT_EQ(pavise::validate_direct_goals(home_opt(), *d), Status::kOk);
  std::uint32_t crc = 0;
  EXPECT_EQ(pavise::check_direct_goals_integrity(home_opt(), *d, &crc), Status::kOk);
  EXPECT_EQ(crc, d->data_crc32);
  EXPECT_EQ(pavise::default_direct_goals(), pavise::find_direct_goals(pavise::default_table()));
  // Tables without them: none found.
  EXPECT_EQ(pavise::find_direct_goals(*pavise::find_table("home_070")), nullptr);
}

TEST(DirectGoals, ShapeChangesAndOtherTablesAreRefused) {
  const DirectGoals& g = patch_dg();
  auto refused = [](const Table& t, const DirectGoals& d) {
    return pavise::validate_direct_goals(t, d) == Status::kTableMismatch;
  };
  DirectGoals d = g;
  d.schema_version += 1;
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.table_crc32 ^= 1u;
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.table_name = "patch";
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.free_min = patch().goal.free_min + 1;  // no longer contains the table's window
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.free_max = patch().spec.axis[pavise::kAxisFree].count;  // past the free axis
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.bit_bytes -= 1;
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.position_code = nullptr;
  EXPECT_TRUE(refused(patch(), d));
  d = g;
  d.free_min = 0;  // 9 x (102 free angles + extras): beyond the planner's candidate capacity
  d.free_max = patch().spec.axis[pavise::kAxisFree].count - 1;
  EXPECT_TRUE(refused(patch(), d));
  EXPECT_TRUE(refused(home_opt(), g));  // another table's
  pavise::Planner planner;
  pavise::PlanOptions o;
  o.direct_goals = &g;
  EXPECT_EQ(planner.setup(home_opt(), o), Status::kTableMismatch);
  EXPECT_FALSE(planner.ready());
}

TEST(DirectGoals, IntegrityFindsAlteredData) {
  const DirectGoals& g = patch_dg();
  std::vector<std::uint8_t> bits(g.bits, g.bits + g.bit_bytes);
  std::vector<std::uint16_t> codes(g.position_code, g.position_code + g.position_count);
  DirectGoals d = g;
  d.bits = bits.data();
  d.position_code = codes.data();
  EXPECT_EQ(pavise::check_direct_goals_integrity(patch(), d), Status::kOk);
  bits[bits.size() / 2] ^= 0x10u;
  std::uint32_t crc = 0;
  EXPECT_EQ(pavise::check_direct_goals_integrity(patch(), d, &crc), Status::kTableCorrupt);
  EXPECT_NE(crc, g.data_crc32);
  bits[bits.size() / 2] ^= 0x10u;
  ASSERT_GE(codes.size(), 2u);
  std::swap(codes[0], codes[1]);  // no longer ascending
  EXPECT_EQ(pavise::check_direct_goals_integrity(patch(), d), Status::kTableMismatch);
}

TEST(DirectGoals, LookupAgreesWithAnIndependentDecodingOfTheLayout) {
  for (const Table* t : {&patch(), &home_opt()}) {
    const DirectGoals* d = t == &patch() ? &patch_dg() : pavise::find_direct_goals(*t);
    ASSERT_NE(d, nullptr);
    const std::vector<pavise_test::DecodedDirectState> all = pavise_test::decode_direct_goals(*t, *d);
    std::size_t set = 0, checked = 0;
    for (std::size_t k = 0; k < all.size(); ++k) {
      if (!all[k].set && k % 7 != 0) continue;  // every set bit, every 7th clear one
      ++checked;
      EXPECT_EQ(pavise::direct_goal_covered(*t, *d, all[k].state), all[k].set) << t->name << " entry " << k;
      set += all[k].set;
    }
    EXPECT_EQ(set, d->state_count) << t->name;
    EXPECT_GT(checked, set);
    // The table's own free angles and those outside the window are never direct goal states.
    LatticeState s = all.front().state;
    for (int fa : {t->goal.free_min, t->goal.free_max, d->free_min - 1, d->free_max + 1}) {
      s.i[pavise::kAxisFree] = static_cast<std::int16_t>(fa);
      EXPECT_FALSE(pavise::direct_goal_covered(*t, *d, s)) << fa;
    }
  }
}

// The time of the straight segment home -> the state's configuration, as the planner builds a direct plan.
double direct_time(const pavise::Planner& p, const LatticeState& s, pavise::Trajectory* scratch) {
  pavise::JointVector q;
  if (pavise::state_joints(p.table()->spec, s, &q) != Status::kOk) return INFINITY;
  const pavise::JointVector w[2] = {p.home(), pavise::robot::unwrap_toward(p.home(), q)};
  if (pavise::time_path(w, 2, p.limits(), p.options().timing, scratch) != Status::kOk) return INFINITY;
  return scratch->duration;
}

TEST(DirectGoals, TheEarliestArrivalSearchMatchesABruteForceAndNeverArrivesLater) {
  pavise::PlanOptions with, without;
  with.both_arms = without.both_arms = false;  // one arm: the brute force below enumerates the right arm's goals
  with.direct_goals = pavise::find_direct_goals(home_opt());
  ASSERT_NE(with.direct_goals, nullptr);
  static pavise::Planner pw, pn;
  ASSERT_EQ(pw.setup(home_opt(), with), Status::kOk);
  ASSERT_EQ(pn.setup(home_opt(), without), Status::kOk);
  static pavise::Plan a, b;
  static pavise::Trajectory scratch;
  pavise_test::ThrowRng rng{7};
  int planned = 0, to_direct_goal = 0, in_time_with = 0, in_time_without = 0, direct_plans = 0, capped = 0;
  for (int i = 0; i < 300; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    pw.plan(o, &a);
    pn.plan(o, &b);
    in_time_with += a.status == Status::kOk;
    in_time_without += b.status == Status::kOk;
    if (!a.has_plan) {
      EXPECT_FALSE(b.has_plan);  // a superset of goals
      continue;
    }
    ++planned;
    if (b.has_plan) {
      EXPECT_LE(a.execution_time, b.execution_time) << "throw " << i;
    }
    to_direct_goal += a.region == pavise::kNoRegion;
    // Brute force: every direct candidate's straight segment timed on its own.
    LatticeState st[pavise::kMaxCandidates];
    const std::size_t n = pw.goal_candidates(a.landing, st, pavise::kMaxCandidates);
    double best = INFINITY;
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t region = 0;
      bool direct = false;
      if (pw.lookup(st[k], &region, &direct) != Status::kOk || !direct) continue;
      best = std::fmin(best, direct_time(pw, st[k], &scratch));
    }
    // The search is exact unless it left direct goal states out at its cap (docs/planner.md, "Earliest arrival").
    if (a.work.left_out > 0) {
      ++capped;
      continue;
    }
    EXPECT_LE(a.execution_time, best) << "throw " << i;
    if (a.direct) {
      ++direct_plans;
      EXPECT_EQ(a.execution_time, best) << "throw " << i << ": a direct plan is the fastest direct candidate";
    }
  }
  EXPECT_GT(planned, 100);
  EXPECT_LT(capped, planned / 10);
  EXPECT_GT(direct_plans, planned / 2);
  EXPECT_GT(to_direct_goal, 0) << "some plans go to a direct goal state";
  EXPECT_GE(in_time_with, in_time_without);
}

TEST(DirectGoals, PlanningIsHeapFreeAndItsWorkBounded) {
  pavise::PlanOptions o;
  o.direct_goals = pavise::find_direct_goals(home_opt());
  static pavise::Planner p;
  ASSERT_EQ(p.setup(home_opt(), o), Status::kOk);
  static pavise::Plan plan;
  pavise_test::ThrowRng rng{11};
  std::uint32_t most_candidates = 0;
  for (int i = 0; i < 200; ++i) {
    const pavise::ObjectState obj = rng.next_throw();
    {
      pavise_test::NoHeapScope no_heap;
      p.plan(obj, &plan);
    }
    const pavise::PlanWork& w = plan.work;
    EXPECT_LE(w.candidates, pavise::kMaxArmCandidates);
    EXPECT_LE(w.covered, w.lookups);
    EXPECT_LE(w.arm_screens, w.covered);  // one screen per covered candidate
    // Goal IK: at most one per screened candidate and kMaxGoalSolves in all, plus the examined plans' own (the goal
    // of a direct plan; the attractor and chain states of a region's).
    const std::uint32_t per_plan = home_opt().max_chain + 2;
    EXPECT_LE(w.ik_calls, w.arm_screens + per_plan * w.timings);
    if (w.candidates > most_candidates) most_candidates = w.candidates;
  }
  EXPECT_GT(most_candidates, 54u) << "the widened window is in use";
}

TEST(DirectGoals, WithoutDirectSegmentsTheyAreIgnored) {
  pavise::PlanOptions with, without;
  with.direct_segments = without.direct_segments = false;  // the paper's path
  with.direct_goals = pavise::find_direct_goals(home_opt());
  static pavise::Planner pw, pn;
  ASSERT_EQ(pw.setup(home_opt(), with), Status::kOk);
  ASSERT_EQ(pn.setup(home_opt(), without), Status::kOk);
  EXPECT_EQ(pw.direct_goals(), nullptr);
  static pavise::Plan a, b;
  pavise_test::ThrowRng rng{3};
  for (int i = 0; i < 40; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    pw.plan(o, &a);
    pn.plan(o, &b);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.execution_time, b.execution_time);
    EXPECT_EQ(a.goal_state, b.goal_state);
  }
}

// The screen's bounds: for random shield poses in reach and random free angles and references, every solution of
// solve_ik has joints 0, 1 and 3 at least the bounds of one branch away from the reference; no branches => no
// solution.
TEST(DirectGoals, ScreenBoundsHoldForEverySolutionOfTheIk) {
  pavise_test::ThrowRng rng{5};
  int with_solutions = 0;
  for (int i = 0; i < 20000; ++i) {
    pavise::Pose shield;
    shield.position = pavise::Vec3(rng.u(0.45, 1.0), rng.u(-0.7, 0.1), rng.u(0.3, 1.6));
    shield.rotation = pavise::rotation_zyx(rng.u(-3.1, 3.1), rng.u(-1.4, 1.4), rng.u(-1.2, 0.6));
    const double fa = rng.u(-3.7, 0.6);
    const double ref[4] = {rng.u(-2.2, 0.7), rng.u(-0.5, 1.3), 0.0, rng.u(-2.3, 0.0)};
    pavise::IkSolutions all;
    const Status s = pavise::solve_ik(shield, fa, &all);
    pavise::IkArmDistanceBounds b;
    ASSERT_EQ(
        pavise::ik_arm_distance_bounds(pavise::wrist_in_torso_from_shield(shield), fa, pavise::ik_reference(ref), &b),
        Status::kOk);
    if (b.count == 0) {
      EXPECT_NE(s, Status::kOk) << "case " << i;
    }
    if (s != Status::kOk) continue;
    ++with_solutions;
    if (!b.exact) continue;  // near a fold: the planner uses the free angle's term only
    for (std::size_t k = 0; k < all.solutions.size(); ++k) {
      const pavise::JointVector& q = all.solutions[k];
      bool some_branch = false;
      for (std::size_t br = 0; br < b.count; ++br) {
        some_branch = some_branch || (b.d[br][0] <= std::fabs(q(0) - ref[0]) &&
                                      b.d[br][1] <= std::fabs(q(1) - ref[1]) && b.d[br][2] <= std::fabs(q(3) - ref[3]));
      }
      EXPECT_TRUE(some_branch) << "case " << i << " solution " << k;
    }
  }
  EXPECT_GT(with_solutions, 2000);
}

}  // namespace
