#pragma once
// The evaluation of issue 6 (docs/results.md, docs/protocol.md): the paper's §IV protocol on a table, every plan
// verified independently (plan_verify.hpp), and the baselines side by side on the same throws in the same run:
// OMPL RRTConnect online to the same goal configuration, the paper's first-candidate choice, and KDL's numeric IK
// for goal generation. Host only; single-threaded so that the timings do not compete with each other.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <pavise/planner.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>
#include <string>
#include <vector>

#include "limit_profile.hpp"
#include "throws.hpp"

namespace pavise_host {

struct EvaluationOptions {
  std::size_t throws = 200;     //!< per table (the paper: 200)
  std::uint64_t seed = 1;       //!< of the throw sequence (the same throws for every table)
  int timing_repeats = 5;       //!< each timed runtime call is repeated; the median is reported
  bool verify = true;           //!< independent verification of every plan
  bool ompl = true;             //!< baseline 1
  double ompl_time_cap = 2.0;   //!< [s] per RRTConnect call
  bool first_candidate = true;  //!< baseline 2
  bool paper_method = true;     //!< also plan each throw the paper's way (first candidate, walk + stored path)
  bool kdl = true;              //!< baseline 3
  double kdl_timeout = 5e-3;    //!< [s] per KDL solve (TRAC-IK's methodology)
  //! The ceiling of any goal choice: per planned throw, the fastest verified direct segment home -> goal over
  //! the 9 orientations x all 36 rolls x all free angles of the lattice (what a table holding every one could give).
  bool ceiling = true;
  //! The in-time ceilings (docs/results.md, "Ceilings"): per table, the share of on-cap throws the fastest
  //! collision-free direct segment from the table's home over the planner's goal candidates brings in time (what
  //! the planner would give if the table held every such segment); and the same for `ceiling_homes`, the homes
  //! of `pavise optimize-home` (the ceiling over homes).
  bool in_time_ceiling = true;
  struct CeilingHome {
    std::string name;
    pavise::JointVector home = pavise::JointVector::Zero();  //!< [rad]
    bool mirror = false;  //!< the other arm rests at the mirror image of this home (checked)
  };
  std::vector<CeilingHome> ceiling_homes;
  bool progress = true;
  ThrowDistribution distribution{};  //!< the throws (default: §IV as written, docs/protocol.md)
  //! The limits every plan, baseline and ceiling segment is timed with (`--limits`; default the MoveIt profile).
  LimitSelection limits = named_limit_profile("moveit");
  //! Plan with the table's committed direct goal states (pavise::find_direct_goals; `--no-direct-goals`: false).
  bool direct_goals = true;
  //! The plan options of pavise's own plans on `table` (earliest arrival, direct segments, its direct goal states
  //! if any and direct_goals, their shield-centre offsets) with `limits` applied.
  //! Shield-centre offsets up to this radius [m] where the direct goal states allow them (apply_shield_offset;
  //! `--shield-offset`, 0: centred goals only).
  double shield_offset = pavise::kMaxShieldOffset;
  pavise::PlanOptions plan_options(const pavise::Table& table) const {
    pavise::PlanOptions p;
    apply_limit_profile(limits, &p);
    if (direct_goals) p.direct_goals = pavise::find_direct_goals(table);
    apply_shield_offset(shield_offset, &p);
    return p;
  }
  //! The §IV protocol on the full arc [-alpha, alpha] (both halves of the cap; the left half is the left arm's on a
  //! table that serves both arms) instead of the paper's right half [-alpha, 0].
  bool full_arc = false;
};

//! Everything measured for one throw on one table. Times in microseconds [us] or seconds [s] as named.
struct ThrowRecord {
  std::uint64_t index = 0;
  Throw th;
  pavise::Status status = pavise::Status::kInvalidInput;  //!< pavise (earliest arrival)
  bool on_cap = false;                                    //!< the object reaches the cap: something to block
  bool covered = false;  //!< on the cap and a candidate of its landing is covered by the table
  bool planned = false, in_time = false, direct = false;
  pavise::Arm arm = pavise::Arm::kRight;  //!< the arm of the plan (when planned)
  bool left_half = false;                 //!< the landing is on the cap's left half (y > 0)
  std::uint32_t greedy_steps = 0, candidate = 0;
  double plan_us = 0.0;   //!< plan_block, landing to timed trajectory (median of the repeats)
  double query_us = 0.0;  //!< landing prediction + goal candidates + their table lookups
  //! plan_us - query_us: everything else plan_block does (goal IK of the covered candidates, greedy walks, joining
  //! the stored path, timing), so that query + search is the whole plan time
  double search_us = 0.0;
  double walk_timing_us = 0.0;  //!< greedy walk of the chosen goal + timing its joined path, timed on their own
  double greedy_length = 0.0;   //!< [rad] joint-space length of the greedy part (attractor -> goal) of the path
  double execution_s = 0.0, arrival_s = 0.0;
  double path_length = 0.0, extra_length = 0.0;  //!< joint-space [rad]; extra = path - straight home -> goal
  // verification
  bool verified = false;
  std::string verify_failure;
  double crossing_m = 0.0;
  // baseline 2: the paper's choice
  pavise::Status fc_status = pavise::Status::kInvalidInput;
  bool fc_planned = false, fc_in_time = false;
  double fc_execution_s = 0.0, fc_plan_us = 0.0;
  // the paper's method: first candidate, always greedy walk + stored home path (PlanOptions::direct_segments off)
  bool pm_planned = false, pm_in_time = false, pm_verified = false;
  std::uint32_t pm_greedy_steps = 0;
  double pm_plan_us = 0.0, pm_search_us = 0.0, pm_execution_s = 0.0, pm_path_length = 0.0, pm_extra_length = 0.0;
  double pm_walk_timing_us = 0.0;
  double pm_greedy_length = 0.0;  //!< [rad] the greedy part (attractor -> goal) of the paper's path
  //! [s] the paper's path timed without pavise's blends: each segment at the MoveIt velocity limits (the slowest
  //! joint at its limit), every waypoint passed without slowing, acceleration unbounded: sum_k max_j |dq_kj| / v_j,
  //! a lower bound of any timing of that path under those limits (docs/protocol.md)
  double pm_velocity_s = 0.0;
  // baseline 1: OMPL RRTConnect home -> the same goal configuration
  bool ompl_run = false, ompl_solved = false;
  double ompl_first_us = 0.0, ompl_shortcut_us = 0.0, ompl_length = 0.0, ompl_setup_us = 0.0;
  // the ceiling (see EvaluationOptions::ceiling)
  bool ceiling_found = false;
  double ceiling_execution_s = 0.0;
  // baseline 3: goal generation (IK of every candidate pose of the landing)
  std::uint32_t ik_candidates = 0, analytic_solved = 0, kdl_solved = 0;
  double analytic_us = 0.0, kdl_us = 0.0;  //!< total over the candidates (analytic: median of the repeats)
};

struct TableEvaluation {
  std::string table;
  double home_x = 0.0;
  std::uint32_t regions = 0;
  std::uint32_t max_chain = 0;  //!< the table's proven longest greedy chain [steps]
  std::size_t bytes = 0;        //!< the table's data (the integrity serialisation, docs/tables.md) [bytes]
  std::string heuristic;        //!< e.g. "lattice w (1,1,1,1,1,1,1), r_max 3"
  //! The in-time ceiling for this table's home and goal set (EvaluationOptions::in_time_ceiling) and, per
  //! EvaluationOptions::ceiling_homes entry, the same goal set from that home: in-time throws (of the on-cap ones).
  std::size_t ceiling_in_time = 0, ceiling_on_cap = 0;
  std::vector<std::size_t> ceiling_homes_in_time;
  std::vector<ThrowRecord> records;
};

//! Runs the protocol on each table given (nullptr entries are skipped).
std::vector<TableEvaluation> evaluate(const std::vector<const pavise::Table*>& tables, const EvaluationOptions& o);

//! Markdown: the Table II-style table (with the paper's rows), the baselines table and the bars.
std::string evaluation_markdown(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o);
//! Every record as JSON (for plots elsewhere and for diffing runs).
nlohmann::json evaluation_json(const std::vector<TableEvaluation>& ev, const EvaluationOptions& o);
//! Writes the SVG plots into dir: latency.svg and execution.svg over all tables, and latency_<table>.svg and
//! execution_<table>.svg per table when there are several (returns the paths written).
std::vector<std::string> write_evaluation_plots(const std::vector<TableEvaluation>& ev, const std::string& dir);

}  // namespace pavise_host
