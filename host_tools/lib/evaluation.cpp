#include "evaluation.hpp"

#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/ctmp/lattice.hpp>
#include <pavise/ik.hpp>
#include <pavise/robot.hpp>
#include <pavise/trajectory.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "collision_world.hpp"
#include "home_optimizer.hpp"
#include "home_planner.hpp"
#include "kdl_ik.hpp"
#include "plan_verify.hpp"
#include "progress.hpp"
#include "svg_plot.hpp"
#include "table_serialise.hpp"

namespace pavise_host {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::uint64_t g_sink = 0;  // keeps timed calls from being optimised away

template <class F>
double median_us(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const Clock::time_point t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double joint_path_length(const pavise::Trajectory& t) {
  double l = 0.0;
  for (std::size_t k = 1; k < t.waypoints.size(); ++k) l += (t.waypoints[k] - t.waypoints[k - 1]).norm();
  return l;
}

// The greedy part of a plan's path: its last `steps` segments (the chain attractor -> goal is appended last).
double greedy_part_length(const pavise::Trajectory& t, std::size_t steps) {
  const std::size_t n = t.waypoints.size();
  double l = 0.0;
  for (std::size_t k = n > steps ? n - steps : 1; k < n; ++k) l += (t.waypoints[k] - t.waypoints[k - 1]).norm();
  return l;
}

// The path at the velocity limits with no blends and no acceleration limit (ThrowRecord::pm_velocity_s).
double velocity_limited_s(const pavise::Trajectory& t, const pavise::JointLimits& limits) {
  double s = 0.0;
  for (std::size_t k = 1; k < t.waypoints.size(); ++k)
    s += ((t.waypoints[k] - t.waypoints[k - 1]).cwiseAbs().cwiseQuotient(limits.max_velocity)).maxCoeff();
  return s;
}

// Everything a throw's measurements share: the table, its G_S and heuristic, the limits of the chosen profile.
struct ThrowSetup {
  const pavise::Table& table;
  const EvaluationOptions& o;
  const pavise::ObjectState& obj;
  pavise::TableGoal region;  //!< G_S of the table (cap window + extra goal states): plan_block's predicate
  pavise::Heuristic h;
  pavise::JointLimits limits;
};

// pavise's plan (earliest arrival) and its query: what finds the subregions (landing prediction, candidates,
// lookups), through the public API.
void measure_plan(const ThrowSetup& t, ThrowRecord& r, pavise::Plan& plan) {
  const pavise::PlanOptions po = t.o.plan_options(t.table);
  r.plan_us = median_us(t.o.timing_repeats, [&] { pavise::plan_block(t.table, t.obj, po, &plan); });
  r.status = plan.status;
  r.arm = plan.arm;
  r.left_half = plan.landing.has_landing && plan.landing.point(1) > 0.0;
  r.on_cap = plan.landing.has_landing && plan.landing.on_cap;
  r.covered =
      r.on_cap && plan.status != pavise::Status::kNotCovered && plan.status != pavise::Status::kLeftArmUnavailable;
  r.planned = plan.has_plan;
  r.in_time = plan.status == pavise::Status::kOk;
  r.arrival_s = plan.landing.time;
  static pavise::Planner query;  // the same goal set as the plan (direct goal states included)
  if (query.setup(t.table, po) != pavise::Status::kOk) throw std::runtime_error("the table does not set up");
  r.query_us = median_us(t.o.timing_repeats, [&] {
    const pavise::LandingPrediction l = pavise::predict_landing(t.obj, t.region.cap.params.surface);
    pavise::LatticeState st[pavise::kMaxCandidates];
    const std::size_t n = query.goal_candidates(l, st, pavise::kMaxCandidates);
    std::uint64_t acc = n;
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t reg = 0;
      acc += query.lookup(st[k], &reg) == pavise::Status::kOk ? reg : 0u;
    }
    g_sink = g_sink + acc;
  });
}

// Verification checks the limits of the profile the plans were timed with.
VerifyOptions verify_options(const EvaluationOptions& o) {
  VerifyOptions v;
  v.limit_profile = o.limits.profile;
  v.custom_limits = o.limits.limits;
  return v;
}

// The greedy walk of the chosen goal to its attractor and the timing of the joined path, on their own.
double walk_timing_us(const ThrowSetup& t, const pavise::Plan& p) {
  // A direct plan has no walk (and a direct goal state no subregion: p.region is kNoRegion).
  const pavise::TableRegion* reg = p.direct ? nullptr : &t.table.regions[p.region];
  const pavise::GoalPredicate goal = t.region.predicate();
  return median_us(t.o.timing_repeats, [&] {
    static pavise::GreedyChain chain;
    static pavise::Trajectory timed;
    if (reg != nullptr) {
      pavise::greedy_walk(t.table.spec, t.h, goal, p.goal_state, pavise::LatticeState::from_key(reg->attractor),
                          reg->chain_bound, &chain);
    }
    pavise::time_path(p.trajectory.waypoints.begin(), p.trajectory.waypoints.size(), t.limits, pavise::TimingOptions{},
                      &timed);
    g_sink = g_sink + chain.size();
  });
}

// The paper's method: the first candidate that plans, always the greedy walk joined to the stored home path.
void measure_paper_method(const ThrowSetup& t, const CollisionWorld& verify_world, ThrowRecord& r) {
  static pavise::Plan pm;
  pavise::PlanOptions po = t.o.plan_options(t.table);
  po.choice = pavise::Choice::kFirstCandidate;
  po.direct_segments = false;
  po.shield_offset = 0.0;  // the paper's goal: centred
  r.pm_plan_us = median_us(t.o.timing_repeats, [&] { pavise::plan_block(t.table, t.obj, po, &pm); });
  r.pm_planned = pm.has_plan;
  if (!pm.has_plan) return;
  r.pm_in_time = pm.status == pavise::Status::kOk;
  r.pm_greedy_steps = static_cast<std::uint32_t>(pm.chain.size() - 1);
  r.pm_search_us = r.pm_plan_us - r.query_us;  // the same landing, candidates and lookups as pavise's plan
  r.pm_walk_timing_us = walk_timing_us(t, pm);
  r.pm_execution_s = pm.execution_time;
  r.pm_velocity_s = velocity_limited_s(pm.trajectory, t.limits);
  r.pm_path_length = joint_path_length(pm.trajectory);
  r.pm_greedy_length = greedy_part_length(pm.trajectory, r.pm_greedy_steps);
  r.pm_extra_length = r.pm_path_length - (pm.goal_joints - pm.trajectory.waypoints[0]).norm();
  if (t.o.verify) r.pm_verified = verify_plan(verify_world, t.obj, pm, verify_options(t.o)).ok;
}

void measure_first_candidate(const ThrowSetup& t, ThrowRecord& r) {
  static pavise::Plan fc;  // ~10 KiB: off the stack, as a controller would keep it
  pavise::PlanOptions po = t.o.plan_options(t.table);
  po.choice = pavise::Choice::kFirstCandidate;
  po.shield_offset = 0.0;  // offsets extend the earliest-arrival search only
  r.fc_plan_us = median_us(t.o.timing_repeats, [&] { pavise::plan_block(t.table, t.obj, po, &fc); });
  r.fc_status = fc.status;
  r.fc_planned = fc.has_plan;
  r.fc_in_time = fc.status == pavise::Status::kOk;
  r.fc_execution_s = fc.execution_time;
}

void measure_ompl(const ThrowSetup& t, const CollisionWorld& planning_world, const pavise::Plan& plan, ThrowRecord& r) {
  PlannerOptions po;
  po.seed = static_cast<std::uint32_t>(r.index + 1);
  po.time_cap = t.o.ompl_time_cap;
  // A left plan's problem in the planning world is its mirror image (the right arm's).
  pavise::JointVector goal = plan.goal_joints;
  if (plan.arm == pavise::Arm::kLeft) pavise::mirror_joints(plan.goal_joints, &goal);
  const BaselineResult b = rrt_connect_baseline(planning_world, pavise::table_home(t.table), goal, po);
  r.ompl_run = true;
  r.ompl_solved = b.status == HomePathStatus::kOk;
  r.ompl_first_us = b.first_solution_us;
  r.ompl_shortcut_us = b.with_shortcut_us;
  r.ompl_length = b.simplified_length;
  r.ompl_setup_us = b.setup_us;
}

// The ceiling: every (orientation, roll, free angle) of the landing's cell with an IK solution, fastest first; the
// first one whose goal and straight segment from home are collision free.
void measure_ceiling(const ThrowSetup& t, const CollisionWorld& planning_world, const pavise::Plan& plan,
                     ThrowRecord& r) {
  const pavise::JointVector home = pavise::table_home(t.table);
  pavise::LatticeState st[pavise::kMaxCandidates];
  const std::size_t n = pavise::goal_candidates(t.table, plan.landing, st, pavise::kMaxCandidates);
  std::vector<std::pair<double, pavise::JointVector>> options;
  std::vector<std::uint64_t> seen;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t orientation = (static_cast<std::uint64_t>(st[k].i[pavise::kAxisYaw]) << 8) |
                                      static_cast<std::uint64_t>(st[k].i[pavise::kAxisPitch]);
    if (std::find(seen.begin(), seen.end(), orientation) != seen.end()) continue;
    seen.push_back(orientation);
    for (std::int16_t roll = 0; roll < static_cast<std::int16_t>(t.table.spec.axis[pavise::kAxisRoll].count); ++roll) {
      for (std::int16_t fa = 0; fa < static_cast<std::int16_t>(t.table.spec.axis[pavise::kAxisFree].count); ++fa) {
        pavise::LatticeState x = st[k];
        x.i[pavise::kAxisRoll] = roll;
        x.i[pavise::kAxisFree] = fa;
        pavise::JointVector q;
        if (pavise::state_joints(t.table.spec, x, &q) != pavise::Status::kOk) continue;
        q = pavise::robot::unwrap_toward(home, q);
        const pavise::JointVector w[2] = {home, q};
        static pavise::Trajectory timed;
        if (pavise::time_path(w, 2, t.limits, pavise::TimingOptions{}, &timed) != pavise::Status::kOk) continue;
        options.emplace_back(timed.duration, q);
      }
    }
  }
  std::sort(options.begin(), options.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& c : options) {
    if (planning_world.is_valid(c.second) && planning_world.is_segment_valid(home, c.second)) {
      r.ceiling_found = true;
      r.ceiling_execution_s = c.first;
      break;
    }
  }
}

// Goal generation: the joint configuration of every candidate pose of this landing, analytic IK vs KDL.
void measure_goal_ik(const ThrowSetup& t, const KdlIk& kdl, const pavise::Plan& plan, ThrowRecord& r) {
  pavise::LatticeState st[pavise::kMaxCandidates];
  const std::size_t n = pavise::goal_candidates(t.table, plan.landing, st, pavise::kMaxCandidates);
  std::vector<pavise::Pose> poses(n);
  std::vector<double> free(n);
  for (std::size_t k = 0; k < n; ++k) pavise::state_to_pose(t.table.spec, st[k], &poses[k], &free[k]);
  r.ik_candidates = static_cast<std::uint32_t>(n);
  std::uint32_t solved = 0;
  r.analytic_us = median_us(t.o.timing_repeats, [&] {
    solved = 0;
    pavise::JointVector q;
    for (std::size_t k = 0; k < n; ++k) solved += pavise::ik_selected(poses[k], free[k], &q) == pavise::Status::kOk;
  });
  r.analytic_solved = solved;
  const pavise::JointVector seed = pavise::table_home(t.table);
  for (std::size_t k = 0; k < n; ++k) {
    const KdlIk::Result kr = kdl.solve(poses[k], seed, 1e-5, t.o.kdl_timeout);
    r.kdl_us += kr.cpu_us;
    r.kdl_solved += kr.solved;
  }
}

void measure_throw(const pavise::Table& table, const EvaluationOptions& o, const CollisionWorld& planning_world,
                   const CollisionWorld& verify_world, const KdlIk* kdl, ThrowRecord& r) {
  static pavise::Plan plan;  // ~10 KiB: off the stack, as a controller would keep it
  ThrowSetup t{table, o, r.th.start, pavise::TableGoal{}, pavise::table_heuristic(table), o.limits.limits};
  if (pavise::table_goal(table, &t.region) != pavise::Status::kOk) throw std::runtime_error("malformed table");
  measure_plan(t, r, plan);
  r.search_us = r.plan_us - r.query_us;
  if (!plan.has_plan) return;

  r.direct = plan.direct;
  r.candidate = plan.candidate;
  r.greedy_steps = static_cast<std::uint32_t>(plan.chain.size() - 1);
  r.execution_s = plan.execution_time;
  r.path_length = joint_path_length(plan.trajectory);
  r.extra_length = r.path_length - (plan.goal_joints - plan.trajectory.waypoints[0]).norm();
  r.greedy_length = plan.direct ? 0.0 : greedy_part_length(plan.trajectory, r.greedy_steps);
  r.walk_timing_us = walk_timing_us(t, plan);
  if (o.paper_method) measure_paper_method(t, verify_world, r);
  if (o.verify) {
    const VerifyResult v = verify_plan(verify_world, t.obj, plan, verify_options(t.o));
    r.verified = v.ok;
    r.verify_failure = v.failure;
    r.crossing_m = v.crossing;
  }
  if (o.first_candidate) measure_first_candidate(t, r);
  if (o.ompl) measure_ompl(t, planning_world, plan, r);
  // The ceiling and the goal-IK baseline enumerate the right arm's candidates of the landing: right plans only.
  if (plan.arm == pavise::Arm::kLeft) return;
  if (o.ceiling) measure_ceiling(t, planning_world, plan, r);
  if (kdl != nullptr) measure_goal_ik(t, *kdl, plan, r);
}

// ---- statistics -------------------------------------------------------------------------------------------------
struct Stat {
  double mean = 0.0, median = 0.0, max = 0.0;
  std::size_t n = 0;
};
Stat stat_of(std::vector<double> v) {
  Stat s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.median = v[v.size() / 2];
  s.max = v.back();
  return s;
}
// A per-throw quantity and the throws it is defined for: one definition serves the summary and the plots.
struct Measure {
  bool (*defined)(const ThrowRecord&);
  double (*value)(const ThrowRecord&);
};
std::vector<double> values(const std::vector<ThrowRecord>& rs, const Measure& m) {
  std::vector<double> out;
  for (const ThrowRecord& r : rs)
    if (m.defined(r)) out.push_back(m.value(r));
  return out;
}
Stat stat_of(const std::vector<ThrowRecord>& rs, const Measure& m) { return stat_of(values(rs, m)); }

using R = const ThrowRecord&;
const Measure kPlanUs{[](R r) { return r.on_cap; }, [](R r) { return r.plan_us; }};
const Measure kQueryUs{[](R r) { return r.on_cap; }, [](R r) { return r.query_us; }};
const Measure kSearchUs{[](R r) { return r.on_cap; }, [](R r) { return r.search_us; }};
const Measure kExecMs{[](R r) { return r.planned; }, [](R r) { return r.execution_s * 1e3; }};
const Measure kArrivalMs{[](R r) { return r.planned; }, [](R r) { return r.arrival_s * 1e3; }};
// Execution times over the throws both choices planned, so the two means compare the same throws.
const Measure kBothExecMs{[](R r) { return r.planned && r.fc_planned; }, [](R r) { return r.execution_s * 1e3; }};
const Measure kBothFcExecMs{[](R r) { return r.planned && r.fc_planned; }, [](R r) { return r.fc_execution_s * 1e3; }};
const Measure kCeilExecMs{[](R r) { return r.ceiling_found && r.fc_planned; },
                          [](R r) { return r.ceiling_execution_s * 1e3; }};
const Measure kCeilFcExecMs{[](R r) { return r.ceiling_found && r.fc_planned; },
                            [](R r) { return r.fc_execution_s * 1e3; }};
const Measure kOmplSetupUs{[](R r) { return r.ompl_solved; }, [](R r) { return r.ompl_setup_us; }};
const Measure kOmplFirstUs{[](R r) { return r.ompl_solved; }, [](R r) { return r.ompl_first_us; }};
const Measure kOmplShortcutUs{[](R r) { return r.ompl_solved; }, [](R r) { return r.ompl_shortcut_us; }};
const Measure kAnalyticUs{[](R r) { return r.ik_candidates > 0; }, [](R r) { return r.analytic_us; }};
const Measure kKdlUs{[](R r) { return r.ik_candidates > 0; }, [](R r) { return r.kdl_us; }};
const Measure kPmPlanUs{[](R r) { return r.pm_planned; }, [](R r) { return r.pm_plan_us; }};
const Measure kPmSearchUs{[](R r) { return r.pm_planned; }, [](R r) { return r.pm_search_us; }};
const Measure kPmExecMs{[](R r) { return r.pm_planned; }, [](R r) { return r.pm_execution_s * 1e3; }};
const Measure kPmVelocityMs{[](R r) { return r.pm_planned; }, [](R r) { return r.pm_velocity_s * 1e3; }};
std::string pct(std::size_t a, std::size_t b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0);
  return buf;
}
std::string f1(double v, int prec = 1) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}
std::string mean_max(const Stat& s, int prec = 1) { return f1(s.mean, prec) + " (" + f1(s.max, prec) + ")"; }

struct Summary {
  std::size_t on_cap = 0, covered = 0, planned = 0, in_time = 0, verified = 0, not_covered = 0;
  std::size_t fc_in_time = 0, ompl_run = 0, ompl_solved = 0;
  std::size_t ik_cands = 0, analytic_solved = 0, kdl_solved = 0;
  Stat plan_us, query_us, search_us, exec_ms, ompl_first_us, ompl_shortcut_us, analytic_us, kdl_us;
  Stat both_exec_ms, both_fc_exec_ms;  // throws both choices planned
  Stat ceil_exec_ms, ceil_fc_exec_ms;  // throws with a ceiling and a first-candidate plan
  Stat ompl_setup_us;
  std::size_t pm_planned = 0, pm_in_time = 0, pm_verified = 0, pm_walked = 0, pm_in_time_velocity = 0;
  Stat pm_plan_us, pm_search_us, pm_exec_ms, pm_velocity_ms;
  double pm_extra = 0.0, pm_length = 0.0, pm_greedy = 0.0;
  double extra = 0.0, length = 0.0, greedy = 0.0;
  std::uint32_t pm_max_steps = 0;
};

Summary summarise(const std::vector<ThrowRecord>& rs) {
  Summary s;
  for (const ThrowRecord& r : rs) {
    s.on_cap += r.on_cap;
    s.covered += r.covered;
    s.not_covered += r.on_cap && !r.covered;
    s.planned += r.planned;
    s.in_time += r.in_time;
    s.verified += r.verified;
    s.fc_in_time += r.fc_in_time;
    s.ompl_run += r.ompl_run;
    s.ompl_solved += r.ompl_solved;
    s.ik_cands += r.ik_candidates;
    s.analytic_solved += r.analytic_solved;
    s.kdl_solved += r.kdl_solved;
    if (r.planned) {
      s.extra += r.extra_length;
      s.length += r.path_length;
      s.greedy += r.greedy_length;
    }
    if (r.pm_planned) {
      ++s.pm_planned;
      s.pm_in_time += r.pm_in_time;
      s.pm_in_time_velocity += r.pm_velocity_s <= r.arrival_s;
      s.pm_verified += r.pm_verified;
      s.pm_walked += r.pm_greedy_steps > 0;
      s.pm_extra += r.pm_extra_length;
      s.pm_length += r.pm_path_length;
      s.pm_greedy += r.pm_greedy_length;
      s.pm_max_steps = std::max(s.pm_max_steps, r.pm_greedy_steps);
    }
  }
  s.plan_us = stat_of(rs, kPlanUs);
  s.query_us = stat_of(rs, kQueryUs);
  s.search_us = stat_of(rs, kSearchUs);
  s.exec_ms = stat_of(rs, kExecMs);
  s.both_exec_ms = stat_of(rs, kBothExecMs);
  s.both_fc_exec_ms = stat_of(rs, kBothFcExecMs);
  s.ceil_exec_ms = stat_of(rs, kCeilExecMs);
  s.ceil_fc_exec_ms = stat_of(rs, kCeilFcExecMs);
  s.ompl_setup_us = stat_of(rs, kOmplSetupUs);
  s.ompl_first_us = stat_of(rs, kOmplFirstUs);
  s.ompl_shortcut_us = stat_of(rs, kOmplShortcutUs);
  s.analytic_us = stat_of(rs, kAnalyticUs);
  s.kdl_us = stat_of(rs, kKdlUs);
  s.pm_plan_us = stat_of(rs, kPmPlanUs);
  s.pm_search_us = stat_of(rs, kPmSearchUs);
  s.pm_exec_ms = stat_of(rs, kPmExecMs);
  s.pm_velocity_ms = stat_of(rs, kPmVelocityMs);
  return s;
}

std::vector<ThrowRecord> all_records(const std::vector<TableEvaluation>& ev) {
  std::vector<ThrowRecord> all;
  for (const TableEvaluation& t : ev) all.insert(all.end(), t.records.begin(), t.records.end());
  return all;
}

// The in-time ceilings of one table on the run's throws: the optimiser's objective (home_optimizer.hpp) for the
// table's own home (one arm, or mirrored as the table was made), then for each ceiling home.
void measure_in_time_ceilings(const pavise::Table& table, const EvaluationOptions& o, const CollisionWorld& world,
                              TableEvaluation& te) {
  // The run's own throws (its distribution, e.g. --landings cap), not the default §IV draw.
  // The goal set the planner uses: the table's, widened by its direct goal states when it plans with them.
  // The same for its shield-centre offsets.
  const pavise::PlanOptions po = o.plan_options(table);
  const ThrowGoals goals =
      precompute_throw_goals(table, world, o.seed, o.throws, 2, o.distribution, po.direct_goals, po.shield_offset);
  HomeOptimizerOptions ho;
  ho.limits = o.limits;
  ho.threads = 2;
  ho.home_margin = -1e9;  // the table's home is what it is: measure, do not judge
  ho.mirror_margin = -1e9;
  // The table's own world already holds the other arm where the table was verified with it (table_world_options):
  // no separate mirror image for its own home.
  ho.mirror = false;
  const HomeScore own = score_home(goals, world, pavise::table_home(table), ho);
  te.ceiling_in_time = own.in_time;
  te.ceiling_on_cap = own.on_cap;
  for (const EvaluationOptions::CeilingHome& h : o.ceiling_homes) {
    ho.mirror = h.mirror;
    te.ceiling_homes_in_time.push_back(score_home(goals, world, h.home, ho).in_time);
  }
}

}  // namespace

std::vector<TableEvaluation> evaluate(const std::vector<const pavise::Table*>& tables, const EvaluationOptions& o) {
  // The planning world is the one the tables were made in (1 cm padding); the verification world is the real
  // geometry with 2.5 mm to spare (plan_verify.hpp).
  std::unique_ptr<KdlIk> kdl;
  if (o.kdl) kdl = std::make_unique<KdlIk>();
  std::vector<TableEvaluation> out;
  std::size_t total = 0;
  for (const pavise::Table* t : tables) total += t != nullptr ? o.throws : 0;
  ProgressBar bar("simulate", total, o.progress);
  std::size_t done = 0;
  for (const pavise::Table* t : tables) {
    if (t == nullptr) continue;
    // The planning world is the one the table was made in (1 cm padding, its left arm); the verification world
    // is the real geometry with 2.5 mm to spare (plan_verify.hpp).
    const CollisionWorld planning_world(table_world_options(*t));
    const CollisionWorld verify_world(verification_world_options(*t));
    TableEvaluation te;
    te.table = t->name;
    te.home_x = t->home_shield[0];
    te.regions = t->region_count;
    te.max_chain = t->max_chain;
    te.bytes = serialise_table_data(*t).size();
    char h[160];
    std::snprintf(h, sizeof h, "%s w (%u,%u,%u,%u,%u,%u,%u), r_max %g",
                  t->metric == pavise::Metric::kLattice ? "lattice" : "joint", t->weights[0], t->weights[1],
                  t->weights[2], t->weights[3], t->weights[4], t->weights[5], t->weights[6], t->r_max);
    te.heuristic = h;
    ThrowDistribution dist = o.distribution;
    if (o.full_arc) dist.azimuth_max = -dist.azimuth_min;  // [-alpha, alpha]
    ThrowSampler sampler(o.seed, dist);                    // the same throws for every table
    for (std::size_t i = 0; i < o.throws; ++i) {
      ThrowRecord r;
      r.th = sampler.next();
      r.index = r.th.index;
      measure_throw(*t, o, planning_world, verify_world, kdl.get(), r);
      te.records.push_back(std::move(r));
      bar.update(++done);
    }
    if (o.in_time_ceiling && !o.full_arc) measure_in_time_ceilings(*t, o, planning_world, te);
    out.push_back(std::move(te));
  }
  bar.finish();
  return out;
}

namespace {

std::string distribution_name(const EvaluationOptions& o) {
  return o.distribution.landing == LandingMode::kUniformCap
             ? "landings uniform over the right half of the cap (docs/protocol.md)"
             : "the §IV protocol as written";
}

void markdown_table2(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o, std::ostringstream& m) {
  m << "### Table II, measured (" << o.throws << " throws per table, " << distribution_name(o) << ", seed " << o.seed
    << "; times: median of " << o.timing_repeats << " repeats per throw, then mean (max) over throws)\n\n";
  m << "pavise's planner (earliest arrival, direct segments). Query: landing prediction, goal candidates and their "
       "table lookups; search: the rest of plan_block (goal IK of the covered candidates, greedy walk, joining, "
       "timing), so query + search = plan time.\n\n";
  m << "| table (disc x m) | heuristic | subregions | query time [us] | search time [us] | plan time [us] |"
       " execution time [ms] | extra path / path: greedy part | (path - straight) / path | success: planned / on cap |"
       " planned / covered | in time / on cap | not covered / on cap | verified / planned |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TableEvaluation& t : ev) {
    const Summary s = summarise(t.records);
    m << "| " << t.table << " (" << f1(t.home_x, 3) << ") | " << t.heuristic << " | " << t.regions << " | "
      << mean_max(s.query_us) << " | " << mean_max(s.search_us) << " | " << mean_max(s.plan_us) << " | "
      << mean_max(s.exec_ms, 0) << " | " << f1(s.length > 0 ? s.greedy / s.length : 0.0, 3) << " | "
      << f1(s.length > 0 ? s.extra / s.length : 0.0, 3) << " | " << pct(s.planned, s.on_cap) << " | "
      << pct(s.planned, s.covered) << " | " << pct(s.in_time, s.on_cap) << " | " << pct(s.not_covered, s.on_cap)
      << " | " << (o.verify ? pct(s.verified, s.planned) : std::string("not run")) << " |\n";
  }
}

// The paper's method on the same tables and throws.
void markdown_paper_method(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o, std::ostringstream& m) {
  m << "\nThe paper's method on the same tables and throws: the first candidate that plans, always the greedy walk "
       "to its attractor joined to the stored home path (no direct segments). Execution time twice: with pavise's "
       "timing (parabolic blends within 5 mrad, a stop where a blend would deviate more) and without blends (every "
       "segment at the MoveIt velocity limits, waypoints passed without slowing, acceleration unbounded: a lower "
       "bound of any timing of that path). Search = plan - query as above.\n\n"
       "| table | heuristic | subregions | longest chain: table bound / walked [steps] | table bytes | query time [us] "
       "|"
       " search time [us] | plan time [us] | execution [ms], pavise's timing | execution [ms], no blends |"
       " extra path / path: greedy part | (path - straight) / path | success: planned / on cap | planned / covered |"
       " in time / on cap: pavise's timing, no blends | verified / planned |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TableEvaluation& t : ev) {
    const Summary s = summarise(t.records);
    m << "| " << t.table << " | " << t.heuristic << " | " << t.regions << " | " << t.max_chain << " / "
      << s.pm_max_steps << " | " << t.bytes << " | " << mean_max(s.query_us) << " | " << mean_max(s.pm_search_us)
      << " | " << mean_max(s.pm_plan_us) << " | " << mean_max(s.pm_exec_ms, 0) << " | " << mean_max(s.pm_velocity_ms, 0)
      << " | " << f1(s.pm_length > 0 ? s.pm_greedy / s.pm_length : 0.0, 3) << " | "
      << f1(s.pm_length > 0 ? s.pm_extra / s.pm_length : 0.0, 3) << " | " << pct(s.pm_planned, s.on_cap) << " | "
      << pct(s.pm_planned, s.covered) << " | " << pct(s.pm_in_time, s.on_cap) << ", "
      << pct(s.pm_in_time_velocity, s.on_cap) << " | "
      << (o.verify ? pct(s.pm_verified, s.pm_planned) : std::string("not run")) << " |\n";
  }
}

void markdown_paper_reference(std::ostringstream& m) {
  m << "\nThe paper (Table II, i7-7700HQ, 200 throws per home; query and search time not defined there; its success "
       "counts throws that land on its surface, as all of its throws do by construction, so it sits beside "
       "planned / on cap):\n\n"
       "| home | subregions | query time [ms] | search time [ms] | execution time [ms] | extra path / path | success "
       "|\n"
       "|---|---|---|---|---|---|---|\n"
       "| 0.40, 0, 0.90 | 6534 | 0.82 (1.34) | 12 (19) | 1500 (1900) | 0.101 | 100 % |\n"
       "| 0.50, 0, 0.90 | 6534 | 0.87 (1.47) | 12 (21) | 1200 (1800) | 0.124 | 100 % |\n"
       "| 0.60, 0, 0.90 | 6534 | 0.82 (1.52) | 13 (21) | 1000 (1500) | 0.150 | 100 % |\n"
       "| 0.70, 0, 0.90 | 6534 | 0.79 (1.44) | 13 (21) | 1100 (1800) | 0.143 | 100 % |\n\n";
}

void markdown_baselines(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o, std::ostringstream& m) {
  m << "### Baselines, same throws, same run\n\n"
       "| home | pavise plan [us] median | OMPL RRTConnect first solution [us] median (solved) | with shortcutting [us]"
       " median | OMPL / pavise (medians) | execution [ms] mean: earliest arrival vs first candidate | in time / on "
       "cap:"
       " earliest vs first | goal IK per throw [us] median: analytic (solved) | KDL NR_JL (solved) | KDL / analytic |\n"
       "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TableEvaluation& t : ev) {
    const Summary s = summarise(t.records);
    const double gain = s.both_fc_exec_ms.mean > 0 ? 1.0 - s.both_exec_ms.mean / s.both_fc_exec_ms.mean : 0.0;
    m << "| " << t.table << " | " << f1(s.plan_us.median) << " | "
      << (o.ompl ? f1(s.ompl_first_us.median, 0) + " (" + pct(s.ompl_solved, s.ompl_run) + ")" : "not run") << " | "
      << (o.ompl ? f1(s.ompl_shortcut_us.median, 0) : "") << " | "
      << (o.ompl && s.plan_us.median > 0 ? f1(s.ompl_first_us.median / s.plan_us.median, 0) + "x" : "") << " | "
      << f1(s.both_exec_ms.mean, 0) << " vs " << f1(s.both_fc_exec_ms.mean, 0) << " (" << f1(100.0 * gain)
      << " % lower) | " << pct(s.in_time, s.on_cap) << " vs " << pct(s.fc_in_time, s.on_cap) << " | "
      << (o.kdl ? f1(s.analytic_us.median, 2) + " (" + pct(s.analytic_solved, s.ik_cands) + ")" : "not run") << " | "
      << (o.kdl ? f1(s.kdl_us.median, 0) + " (" + pct(s.kdl_solved, s.ik_cands) + ")" : "") << " | "
      << (o.kdl && s.analytic_us.median > 0 ? f1(s.kdl_us.median / s.analytic_us.median, 0) + "x" : "") << " |\n";
  }
}

// The bars over every table of the run.
void markdown_bars(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o, std::ostringstream& m) {
  const Summary all = summarise(all_records(ev));
  const double ratio = all.plan_us.median > 0 ? all.ompl_first_us.median / all.plan_us.median : 0.0;
  const double gain = all.both_fc_exec_ms.mean > 0 ? 1.0 - all.both_exec_ms.mean / all.both_fc_exec_ms.mean : 0.0;
  auto verdict = [](bool met) { return met ? "met" : "MISSED"; };
  m << "\n### Bars (issue 6), over " << (ev.size() == 1 ? ev[0].table : "all " + std::to_string(ev.size()) + " tables")
    << "\n\n| bar | measured | |\n|---|---|---|\n";
  if (o.ompl) {
    m << "| median planning time >= 1000x below OMPL RRTConnect's | " << f1(all.plan_us.median) << " us vs "
      << f1(all.ompl_first_us.median, 0) << " us (of which setup " << f1(all.ompl_setup_us.median, 0)
      << " us): " << f1(ratio, 0) << "x | " << verdict(ratio >= 1000.0) << " |\n";
  }
  if (o.first_candidate) {
    m << "| mean execution time >= 20 % below the first-candidate choice | " << f1(all.both_exec_ms.mean, 0) << " vs "
      << f1(all.both_fc_exec_ms.mean, 0) << " ms: " << f1(100.0 * gain) << " % | " << verdict(gain >= 0.2) << " |\n";
    if (o.ceiling && all.ceil_fc_exec_ms.mean > 0) {
      const double ceil_gain = 1.0 - all.ceil_exec_ms.mean / all.ceil_fc_exec_ms.mean;
      m << "| (ceiling: the fastest collision-free direct segment over every orientation candidate x 36 rolls x "
           "102 free angles) | "
        << f1(all.ceil_exec_ms.mean, 0) << " vs " << f1(all.ceil_fc_exec_ms.mean, 0) << " ms: " << f1(100.0 * ceil_gain)
        << " % | what any goal choice could give |\n";
    }
  }
  if (o.verify) {
    m << "| 100 % of throws whose landing is covered get a verified plan | " << all.verified << " of " << all.covered
      << " (" << pct(all.verified, all.covered) << ") | " << verdict(all.verified == all.covered) << " |\n";
  }
}

}  // namespace

// In time / on cap: the planner, the ceiling for the table's home and goal set, the ceiling over homes.
static void markdown_ceilings(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o,
                              std::ostringstream& m) {
  m << "\n### In time / on cap: the planner and its ceilings (limit profile " << o.limits.name
    << "; ceiling = the fastest collision-free direct segment from the home over the planner's goal candidates, "
       "timed by the runtime's law, FCL world)\n\n| table | planner | ceiling, this home and goal set | planner / "
       "ceiling |";
  for (const EvaluationOptions::CeilingHome& h : o.ceiling_homes)
    m << " ceiling over homes: " << h.name << (h.mirror ? " (other arm at its mirror image)" : "") << " |";
  m << "\n|---|---|---|---|";
  for (std::size_t k = 0; k < o.ceiling_homes.size(); ++k) m << "---|";
  m << "\n";
  for (const TableEvaluation& t : ev) {
    const Summary s = summarise(t.records);
    m << "| " << t.table << " | " << pct(s.in_time, s.on_cap) << " | " << pct(t.ceiling_in_time, t.ceiling_on_cap)
      << " | "
      << f1(t.ceiling_in_time ? 100.0 * static_cast<double>(s.in_time) / static_cast<double>(t.ceiling_in_time) : 0.0)
      << " % |";
    for (std::size_t k = 0; k < t.ceiling_homes_in_time.size(); ++k)
      m << " " << pct(t.ceiling_homes_in_time[k], t.ceiling_on_cap) << " |";
    m << "\n";
  }
}

// Both halves of the cap (the full arc): per table and half, the landings and what became of them.
void markdown_halves(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o, std::ostringstream& m) {
  m << "\n### Both halves of the cap (full arc [-alpha, alpha])\n\n"
       "| home | half | on cap | planned / on cap | in time / on cap | not covered / on cap | left arm unavailable / "
       "on cap | planned by the left arm | verified / planned |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const TableEvaluation& t : ev) {
    for (int half = 0; half < 3; ++half) {  // right, left, whole cap
      std::size_t on_cap = 0, planned = 0, in_time = 0, not_covered = 0, unavailable = 0, left = 0, verified = 0;
      for (const ThrowRecord& r : t.records) {
        if (!r.on_cap || (half == 0 && r.left_half) || (half == 1 && !r.left_half)) continue;
        ++on_cap;
        planned += r.planned;
        in_time += r.in_time;
        not_covered += r.status == pavise::Status::kNotCovered;
        unavailable += r.status == pavise::Status::kLeftArmUnavailable;
        left += r.planned && r.arm == pavise::Arm::kLeft;
        verified += r.planned && r.verified;
      }
      m << "| " << t.table << " | "
        << (half == 0   ? "right"
            : half == 1 ? "left"
                        : "whole cap")
        << " | " << on_cap << " | " << pct(planned, on_cap) << " | " << pct(in_time, on_cap) << " | "
        << pct(not_covered, on_cap) << " | " << pct(unavailable, on_cap) << " | " << left << " | "
        << (o.verify ? pct(verified, planned) : std::string("not run")) << " |\n";
    }
  }
}

std::string evaluation_markdown(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o) {
  std::ostringstream m;
  markdown_table2(ev, o, m);
  if (o.in_time_ceiling && !o.full_arc) markdown_ceilings(ev, o, m);
  if (o.full_arc) markdown_halves(ev, o, m);
  if (o.paper_method) markdown_paper_method(ev, o, m);
  markdown_paper_reference(m);
  markdown_baselines(ev, o, m);
  markdown_bars(ev, o, m);
  return m.str();
}

nlohmann::json evaluation_json(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o) {
  nlohmann::json j;
  j["throws_per_table"] = o.throws;
  j["seed"] = o.seed;
  j["timing_repeats"] = o.timing_repeats;
  j["tables"] = nlohmann::json::array();
  for (const TableEvaluation& t : ev) {
    nlohmann::json jt = {{"table", t.table},
                         {"home_x", t.home_x},
                         {"regions", t.regions},
                         {"max_chain", t.max_chain},
                         {"bytes", t.bytes},
                         {"heuristic", t.heuristic},
                         {"ceiling_in_time", t.ceiling_in_time},
                         {"ceiling_on_cap", t.ceiling_on_cap},
                         {"ceiling_homes_in_time", t.ceiling_homes_in_time}};
    jt["throws"] = nlohmann::json::array();
    for (const ThrowRecord& r : t.records) {
      jt["throws"].push_back({{"index", r.index},
                              {"status", pavise::status_name(r.status)},
                              {"on_cap", r.on_cap},
                              {"covered", r.covered},
                              {"planned", r.planned},
                              {"in_time", r.in_time},
                              {"direct", r.direct},
                              {"greedy_steps", r.greedy_steps},
                              {"plan_us", r.plan_us},
                              {"query_us", r.query_us},
                              {"search_us", r.search_us},
                              {"walk_timing_us", r.walk_timing_us},
                              {"greedy_length", r.greedy_length},
                              {"execution_s", r.execution_s},
                              {"arrival_s", r.arrival_s},
                              {"path_length", r.path_length},
                              {"extra_length", r.extra_length},
                              {"verified", r.verified},
                              {"verify_failure", r.verify_failure},
                              {"crossing_m", r.crossing_m},
                              {"fc_status", pavise::status_name(r.fc_status)},
                              {"fc_execution_s", r.fc_execution_s},
                              {"fc_in_time", r.fc_in_time},
                              {"ompl_solved", r.ompl_solved},
                              {"ompl_first_us", r.ompl_first_us},
                              {"ompl_setup_us", r.ompl_setup_us},
                              {"ceiling_found", r.ceiling_found},
                              {"pm_planned", r.pm_planned},
                              {"pm_in_time", r.pm_in_time},
                              {"pm_verified", r.pm_verified},
                              {"pm_greedy_steps", r.pm_greedy_steps},
                              {"pm_plan_us", r.pm_plan_us},
                              {"pm_search_us", r.pm_search_us},
                              {"pm_walk_timing_us", r.pm_walk_timing_us},
                              {"pm_greedy_length", r.pm_greedy_length},
                              {"pm_velocity_s", r.pm_velocity_s},
                              {"pm_execution_s", r.pm_execution_s},
                              {"pm_extra_length", r.pm_extra_length},
                              {"pm_path_length", r.pm_path_length},
                              {"ceiling_execution_s", r.ceiling_execution_s},
                              {"ompl_shortcut_us", r.ompl_shortcut_us},
                              {"ik_candidates", r.ik_candidates},
                              {"analytic_us", r.analytic_us},
                              {"analytic_solved", r.analytic_solved},
                              {"kdl_us", r.kdl_us},
                              {"kdl_solved", r.kdl_solved}});
    }
    j["tables"].push_back(jt);
  }
  return j;
}

namespace {

void plot_pair(const std::vector<ThrowRecord>& rs, const std::string& scope, const std::string& dir,
               const std::string& suffix, std::vector<std::string>& written) {
  const Summary s = summarise(rs);
  auto write = [&](const std::string& name, const std::string& svg) {
    const std::string path = dir + "/" + name + suffix + ".svg";
    std::ofstream f(path);
    f << svg;
    if (!f) throw std::runtime_error("cannot write " + path);
    written.push_back(path);
  };
  {
    HistogramSpec h;
    h.title = "Planning time per throw, " + scope + " (" + std::to_string(rs.size()) + " throws)";
    h.x_label = "time [us] (log scale)";
    h.log_x = true;
    h.bins = 60;
    h.markers = {{s.plan_us.median, "pavise median " + f1(s.plan_us.median) + " us"}};
    if (s.ompl_first_us.n > 0)
      h.markers.push_back({s.ompl_first_us.median, "OMPL median " + f1(s.ompl_first_us.median / 1e3, 2) + " ms"});
    write("latency", histogram_svg(h, {{"pavise plan_block", "#1f77b4", values(rs, kPlanUs)},
                                       {"pavise query (landing + lookups)", "#2ca02c", values(rs, kQueryUs)},
                                       {"OMPL RRTConnect, first solution", "#d62728", values(rs, kOmplFirstUs)},
                                       {"OMPL RRTConnect + shortcutting", "#ff7f0e", values(rs, kOmplShortcutUs)}}));
  }
  {
    HistogramSpec h;
    h.title = "Execution time of the planned motions vs the object's arrival, " + scope + " (cumulative)";
    h.x_label = "time after the throw starts [ms]";
    h.y_label = "share of planned throws";
    h.cumulative = true;
    h.bins = 200;
    h.markers = {{s.both_exec_ms.mean, "earliest mean " + f1(s.both_exec_ms.mean, 0)},
                 {s.both_fc_exec_ms.mean, "first-candidate mean " + f1(s.both_fc_exec_ms.mean, 0)}};
    write("execution",
          histogram_svg(h, {{"pavise: earliest arrival", "#1f77b4", values(rs, kBothExecMs)},
                            {"paper: first candidate", "#ff7f0e", values(rs, kBothFcExecMs)},
                            {"ceiling: any orientation x roll x free angle", "#2ca02c", values(rs, kCeilExecMs)},
                            {"object arrival (planned throws)", "#7f7f7f", values(rs, kArrivalMs)}}));
  }
}

}  // namespace

std::vector<std::string> write_evaluation_plots(const std::vector<TableEvaluation>& ev, const std::string& dir) {
  std::vector<std::string> written;
  plot_pair(all_records(ev), "all homes", dir, "", written);
  if (ev.size() > 1) {
    for (const TableEvaluation& t : ev) plot_pair(t.records, t.table, dir, "_" + t.table, written);
  }
  return written;
}

}  // namespace pavise_host
