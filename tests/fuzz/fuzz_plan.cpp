// plan_block on every committed table with decoded throws (fuzz_input.hpp) and any options. Stops the fuzzer on a
// crash, a sanitizer report, or a plan that breaks the contract of planner.hpp: the status agrees with the landing
// prediction, a plan starts at the table's home and ends at a goal whose forward kinematics is the goal pose in
// the landing cell, its times are finite and consistent, the work stays within the table's proven bound, and a
// validated table never reports budget_exhausted or capacity_exceeded.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/mirror.hpp>
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

pavise::Plan g_plan;

bool valid_input(const pavise::ObjectState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.position.norm() <= pavise::kMaxPositionNorm &&
         s.velocity.norm() <= pavise::kMaxSpeed;
}

// The worst case of one call (tests/test_planner.cpp, docs/planner.md): a two-arm table examines the candidates of
// both arms.
void require_within_bound(const pavise::Table& t, const pavise::PlanWork& w) {
  const std::uint32_t c = static_cast<std::uint32_t>(pavise::table_serves_both_arms(t) ? pavise::kMaxArmCandidates
                                                                                       : pavise::kMaxCandidates);
  const std::uint32_t chain = t.max_chain;
  // Offsets: per arm kMaxOffsetExpansions poses of <= kMaxCandidates free angles, each a lookup, <= 1 IK, <= 1 timing.
  const std::uint32_t o = 2 * static_cast<std::uint32_t>(pavise::kMaxOffsetExpansions * pavise::kMaxCandidates);
  require(w.candidates <= c && w.lookups <= c + o && w.timings <= c + o);
  require(w.offset_expansions <= 2 * pavise::kMaxOffsetExpansions);
  require(w.greedy_steps <= c * chain);
  require(w.ik_calls <= c * (2 + chain) + o);
  require(w.lattice.heuristic_evals <= c * chain * static_cast<std::uint32_t>(pavise::kNumPrimitives));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pavise_fuzz::Reader in(data, size);
  const pavise::ObjectState s = pavise_fuzz::read_object(in);
  const std::uint8_t flags = in.byte();
  pavise::PlanOptions opt;
  if ((flags & 1u) != 0) opt.choice = pavise::Choice::kFirstCandidate;
  if ((flags & 2u) != 0) opt.direct_segments = false;
  // Mostly the default table; every committed table now and then.
  const std::size_t n_tables = pavise::table_count();
  const pavise::Table& t =
      (flags >> 2) % 4u == 3u ? *pavise::table_at((flags >> 4) % n_tables) : pavise::default_table();
  // Now and then the default table with its direct goal states and shield-centre offsets (the host tools' setting).
  if ((flags & 0xC3u) == 0x80u && &t == &pavise::default_table()) {
    opt.direct_goals = pavise::default_direct_goals();
    opt.shield_offset = pavise::kMaxShieldOffset;
  }

  const Status st = pavise::plan_block(t, s, opt, &g_plan);
  require(st == g_plan.status);
  require(g_plan.has_plan == (st == Status::kOk || st == Status::kLate));
  require(st != Status::kBudgetExhausted && st != Status::kCapacityExceeded && st != Status::kTableMismatch);
  if (!valid_input(s)) {
    require(st == Status::kInvalidInput);
    return 0;
  }
  require(st != Status::kInvalidInput);
  require_within_bound(t, g_plan.work);

  // The plan's landing is predict_landing's, bit for bit.
  const pavise::LandingPrediction l = pavise::predict_landing(s);
  require(g_plan.landing.status == l.status && g_plan.landing.time == l.time && g_plan.landing.point == l.point);
  if (l.status != Status::kOk) {
    require(st == l.status);  // nothing to block: misses_sphere, outside_cap, starts_inside
    return 0;
  }
  if (!g_plan.has_plan) {
    require(st == Status::kNotCovered || st == Status::kLeftArmUnavailable);
    return 0;
  }
  const pavise::Trajectory& tr = g_plan.trajectory;
  require(tr.waypoints.size() >= 2);
  for (const pavise::JointVector& q : tr.waypoints) require(q.allFinite());
  // A left-arm plan (two-arm tables) starts at the left arm's home, the mirror image of the table's.
  pavise::JointVector home = pavise::table_home(t);
  if (g_plan.arm == pavise::Arm::kLeft) require(pavise::mirror_joints(pavise::table_home(t), &home) == Status::kOk);
  require(tr.waypoints[0] == home);
  require(tr.waypoints[tr.waypoints.size() - 1] == g_plan.goal_joints);
  require(std::isfinite(g_plan.execution_time) && g_plan.execution_time > 0.0);
  require(tr.duration == g_plan.execution_time);
  // A centred goal arrives by the landing time; an offset goal by its disc plane's crossing, within 2 cm of the
  // sphere (a shell cell) and so within a few ms of it at any speed that reaches the cap.
  require(g_plan.offset >= 0.0 && g_plan.offset <= pavise::kMaxShieldOffset);
  if (g_plan.offset > 0.0) {
    require(std::isfinite(g_plan.arrival_time) && std::fabs(g_plan.arrival_time - l.time) <= 0.5);
  } else {
    require(g_plan.arrival_time == l.time);
  }
  require(std::fabs(g_plan.margin - (g_plan.arrival_time - g_plan.execution_time)) <= 1e-12);
  require((st == Status::kLate) == (g_plan.margin < 0.0));
  // Independent check of the goal: its forward kinematics is the goal pose, which lies in the landing's cell (a
  // centred goal) or whose disc the landing's tangent line crosses Plan::offset from its centre (an offset goal).
  pavise::Pose fk;
  require(pavise::shield_pose(g_plan.arm, g_plan.goal_joints, &fk) == Status::kOk);
  require((fk.position - g_plan.goal_pose.position).norm() < 1e-9);
  require((fk.rotation - g_plan.goal_pose.rotation).cwiseAbs().maxCoeff() < 1e-9);
  if (g_plan.offset == 0.0) {
    require((g_plan.goal_pose.position - l.point).norm() < 0.0174);  // half a cell diagonal (docs/tables.md)
    return 0;
  }
  // An offset goal: the landing's tangent line crosses its disc plane Plan::offset from the centre (<= 4 cm).
  const pavise::Vec3 n = fk.rotation.col(0);
  const double nv = n.dot(l.velocity);
  require(nv < 0.0);
  const double tau = n.dot(fk.position - l.point) / nv;
  const double miss = (l.point + tau * l.velocity - fk.position).norm();
  require(std::fabs(miss - g_plan.offset) <= 1e-9 && miss <= pavise::kMaxShieldOffset);
  require(std::fabs(g_plan.arrival_time - (l.time + tau)) <= 1e-9);
  return 0;
}
