#pragma once
// `pavise optimize-home` (docs/tables.md, "Optimising the home"): the home configuration (all 7 joints) that
// maximises the share of on-cap §IV throws a table for it would block in time, with the goal set the planner
// actually uses. Host only.
//
// Objective of a home h over a set of throws: for each throw whose landing is on the cap, the goal candidates of
// the runtime (pavise::goal_candidates on a reference table with the same goal region: the window and its extra
// goal states) whose configuration (the runtime IK rule, state_joints) is collision free in the FCL world; each one
// timed as the straight segment h -> goal (continuous joints the short way) by the runtime's timing law
// (pavise::time_path) with the chosen limit profile, fastest first; the throw is in time if a candidate no slower
// than the object's arrival has its segment collision free in the FCL world (check_segment) and clear of the
// left arm resting at the mirror image of h (is_segment_mirror_clear). That is what the planner does on a table
// with every such segment verified (its direct segments), so the figure is the ceiling for that home and goal set.
// Constraints: h inside the soft limits, collision free with home_margin, and its mirror image clear of it by
// mirror_margin (the two arms' homes of the mirrored two-arm setup). Search: CMA-ES from each start, seeded;
// the result is the same for any thread count (the throws are split between threads, the sums taken in order).
#include <pavise/direct_goals.hpp>
#include <pavise/table.hpp>
#include <pavise/types.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "collision_world.hpp"
#include "limit_profile.hpp"
#include "throws.hpp"

namespace pavise_host {

struct HomeOptimizerOptions {
  std::uint64_t fit_seed = 1;         //!< throws the search maximises over
  std::size_t fit_throws = 1000;      //!< (all throws drawn; the on-cap ones count)
  std::uint64_t test_seed = 2;        //!< held-out throws the result is reported on
  std::size_t test_throws = 1000;     //!< 0: no held-out evaluation
  std::uint64_t seed = 1;             //!< of the search
  int threads = 2;                    //!< the result does not depend on it
  std::size_t evaluations = 480;      //!< objective evaluations of the search (all starts together)
  std::size_t population = 10;        //!< CMA-ES lambda
  double sigma = 0.25;                //!< initial CMA-ES step [rad]
  double home_margin = 0.01;          //!< home clearance in the FCL world [m] (the generator's own minimum)
  double mirror_margin = 0.02;        //!< home vs its mirror image [m]
  double motion_mirror_margin = 0.0;  //!< goals and segments vs the resting mirror image [m] (on the 1 cm padding)
  //! false: one arm only (no mirror constraint or checks), as the tables made without the other arm at its home.
  bool mirror = true;
  //! Tie-break: score = in-time share - time_weight * mean execution time of the in-time throws [1/s].
  double time_weight = 0.0;
  LimitSelection limits = named_limit_profile("moveit");
  std::vector<pavise::JointVector> starts;  //!< initial homes (at least one) [rad]
  bool progress = true;
};

//! The objective of one home on one set of throws.
struct HomeScore {
  bool feasible = false;
  std::string infeasible;  //!< why not ("" if feasible)
  double violation = 0.0;  //!< how far outside the constraints (limits [rad] + clearance deficits [m])
  std::size_t on_cap = 0, in_time = 0;
  double mean_execution = 0.0;    //!< [s] over the in-time throws
  double home_clearance = 0.0;    //!< [m] FCL world
  double mirror_clearance = 0.0;  //!< [m] home vs its mirror image (capped at 0.2)
  double share() const { return on_cap ? static_cast<double>(in_time) / static_cast<double>(on_cap) : 0.0; }
  double score = 0.0;  //!< what the search maximises
};

//! The precomputed, home-independent part of the objective for one set of throws: per on-cap throw its arrival
//! time and the collision-free goal configurations of its candidates.
struct ThrowGoals {
  struct Item {
    double arrival = 0.0;                    //!< [s]
    std::vector<pavise::JointVector> goals;  //!< [rad] in candidate order
    //! [s] per goal: when the object crosses its disc plane (arrival for a centred goal, the crossing for an offset)
    std::vector<double> deadline;
  };
  std::vector<Item> items;
  std::size_t throws = 0;  //!< throws drawn (on cap or not)
};

//! Draws `throws` throws of `seed` from `dist` (default: the §IV protocol as written) and keeps what the objective
//! needs. `reference` supplies the goal region and lattice (its home is not used).
//! With `direct` (direct goal states of `reference`), the goal set is the one the planner uses with them: the
//! table's window widened to their free angles; with offset_radius > 0 [m] also its shield-centre offsets
//! (PlanOptions::shield_offset; `direct` must then carry offset bounds). With cone > 0 [rad] (a study of a blocking
//! cone wider than the planner's +-1 lattice neighbours) also every other lattice orientation whose normal lies
//! within `cone` of the ideal one, at the landing cell, each with the window's free angles and rolls.
ThrowGoals precompute_throw_goals(const pavise::Table& reference, const CollisionWorld& world, std::uint64_t seed,
                                  std::size_t throws, int threads, const ThrowDistribution& dist = {},
                                  const pavise::DirectGoals* direct = nullptr, double offset_radius = 0.0,
                                  double cone = 0.0);

//! The objective of `home` (see above).
HomeScore score_home(const ThrowGoals& goals, const CollisionWorld& world, const pavise::JointVector& home,
                     const HomeOptimizerOptions& o);

//! One row of the search's trace.
struct OptimizerStep {
  std::size_t evaluation = 0;
  double best_score = 0.0;
};

struct HomeOptimizerResult {
  pavise::JointVector home = pavise::JointVector::Zero();  //!< [rad]
  HomeScore fit, held_out;
  std::vector<pavise::JointVector> starts;  //!< as given
  std::vector<HomeScore> starts_fit, starts_held_out;
  std::size_t evaluations = 0;
  std::vector<OptimizerStep> trace;  //!< every improvement
  double seconds = 0.0;
};

//! Runs the search. `reference` as for precompute_throw_goals. Throws std::runtime_error for bad options.
HomeOptimizerResult optimize_home(const pavise::Table& reference, const CollisionWorld& world,
                                  const HomeOptimizerOptions& o);

//! Whether a table was made with the other arm resting at the mirror image of its home (its goals and segments are
//! then checked against it).
bool table_other_arm_mirrored(const pavise::Table& table);

//! The mirror image of a right-arm configuration as the left arm's joint values: pan, upper-arm roll, forearm roll
//! and wrist roll negated (pr2.md §2) [rad].
pavise::JointVector mirrored_joints(const pavise::JointVector& q);

}  // namespace pavise_host
