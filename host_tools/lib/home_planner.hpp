#pragma once
//! @file home_planner.hpp
//! Deterministic joint-space planner for the right arm between two configurations in the collision world
//! (home -> attractor paths of the generator, ctmp.md), and the online OMPL RRTConnect baseline of the evaluation.
//!
//! plan_joint_path: the straight segment if it is free, otherwise OMPL RRTConnect (7-D RealVectorStateSpace, every
//! edge checked at the collision world's 1 cm motion-resolution bound) + bounded OMPL simplification, then every
//! returned segment is verified again with CollisionWorld::is_segment_valid. The result is a pure function of
//! (world, start, goal, options): iteration-bounded, every OMPL random generator seeded per call, no shared state, so
//! it is bit-identical across calls, threads and processes. Wall-clock time only ever makes a call FAIL (safety cap,
//! its own status); it never changes a successful result.
//!
//! Continuous joints (forearm roll, wrist roll): with unwrap_continuous (default), the goal is moved by a whole
//! number of turns so that each continuous joint travels the short way (|goal' - start| <= pi); the path ends at
//! goal' (HomePath::goal_unwrapped), which is the goal itself when no turn was needed.
//!
//! Thread safety: both functions may be called from several threads at once on one const CollisionWorld.

#include <cstdint>
#include <vector>

#include "collision_world.hpp"

namespace pavise_host {

//! Outcome of a planning call.
enum class HomePathStatus {
  kOk,                //!< waypoints hold a verified path
  kInvalidInput,      //!< non-finite / out-of-limit start or goal, or unusable options
  kStartInCollision,  //!< the start configuration is not collision-free
  kGoalInCollision,   //!< the goal configuration is not collision-free
  kNoPath,            //!< RRTConnect did not connect within max_iterations (deterministic failure)
  kTimeCap,           //!< the wall-clock safety cap was hit: the run is flagged, its result must not be stored
  kVerifyFailed,      //!< a returned segment failed the final check (a bug guard: should never happen)
  kPlannerError,      //!< OMPL threw or returned an unexpected status
};
const char* to_string(HomePathStatus s);

struct PlannerOptions {
  //! Seed of every OMPL random generator used in the call (derived per object in a fixed order).
  std::uint32_t seed = 1;
  //! Iteration bound of RRTConnect: evaluations of its termination condition (one per RRTConnect iteration, plus one
  //! when the goal tree is seeded). The only thing that ends an unsuccessful search in plan_joint_path.
  std::uint64_t max_iterations = 20000;
  //! Wall-clock safety cap on the RRTConnect search [s]; <= 0 disables it. Hitting it gives kTimeCap, never a
  //! different path. In rrt_connect_baseline it is the time limit of the search instead.
  double time_cap = 60.0;
  //! RRTConnect's maximum extension per step in joint space (Euclidean) [rad]; 0 = OMPL's default, 0.2 x the
  //! diagonal of the planning box.
  double range = 0.0;
  //! Try the straight segment first (plan_joint_path only).
  bool try_straight = true;
  //! Move the goal's continuous joints by whole turns so they travel the short way (see the file comment).
  bool unwrap_continuous = true;
  //! Continuous joints are bounded to [c - pi - margin, c + pi + margin], c the midpoint of start and goal
  //! (unwrapped), so a path may wander a bit more than half a turn either way, never turn around fully [rad].
  double continuous_margin = 0.5;
  //! Rounds of (reduceVertices, collapseCloseVertices, shortcutPath); each OMPL call gets its default step count
  //! (the path's state count). Stops early when a round changes nothing. 0 = no simplification.
  unsigned simplify_rounds = 5;
  //! Silence OMPL's console output below warnings (process-wide OMPL setting, applied once).
  bool quiet_ompl = true;
};

//! A planned path. Everything except planning_time_us is a deterministic function of the inputs.
struct HomePath {
  HomePathStatus status = HomePathStatus::kInvalidInput;
  //! Start first (bit-identical to the input), goal_unwrapped last; consecutive waypoints differ; every segment
  //! passed CollisionWorld::is_segment_valid. Empty unless status == kOk; a single waypoint if start == goal.
  std::vector<ArmConfig> waypoints;
  //! The goal with its continuous joints moved by whole turns (== goal when unwrap_continuous is off or no turn was
  //! needed) [rad].
  ArmConfig goal_unwrapped = ArmConfig::Zero();
  bool straight = false;               //!< the straight start -> goal segment was free
  std::uint64_t iterations = 0;        //!< termination-condition evaluations used by RRTConnect
  std::size_t raw_waypoints = 0;       //!< RRTConnect's path before simplification (0 if straight)
  std::uint64_t collision_checks = 0;  //!< configurations checked (is_valid + segment states), all stages
  double length = 0.0;                 //!< sum of the Euclidean joint-space lengths of the segments [rad]
  double planning_time_us = 0.0;       //!< wall clock of the whole call (informational only) [us]
  bool ok() const { return status == HomePathStatus::kOk; }
};

//! Plans start -> goal for the right arm in `world` (see the file comment). Never throws for bad input.
HomePath plan_joint_path(const CollisionWorld& world, const ArmConfig& start, const ArmConfig& goal,
                         const PlannerOptions& opt = {});

//! Online baseline (issue 6): plain OMPL RRTConnect (default nearest-neighbour structure, no straight-line shortcut
//! first) in the same state space and with the same motion checks, stopped by the wall clock (opt.time_cap), then
//! the same bounded simplification. Measures speed; its path is not required to be reproducible.
struct BaselineResult {
  HomePathStatus status = HomePathStatus::kInvalidInput;  //!< kOk, kTimeCap (no solution in time), or an input error
  double setup_us = 0.0;                                  //!< building the space, checkers, problem and planner [us]
  double solve_us = 0.0;                                  //!< RRTConnect::solve to its first solution [us]
  double first_solution_us = 0.0;  //!< setup_us + solve_us: online time to the first solution [us]
  double simplify_us = 0.0;        //!< the bounded simplification rounds [us]
  double with_shortcut_us = 0.0;   //!< first_solution_us + simplify_us [us]
  std::size_t raw_waypoints = 0, simplified_waypoints = 0;
  double raw_length = 0.0, simplified_length = 0.0;  //!< Euclidean joint-space path lengths [rad]
  std::uint64_t iterations = 0;                      //!< termination-condition evaluations
  std::vector<ArmConfig> raw_path, simplified_path;  //!< start first, goal_unwrapped last
};
BaselineResult rrt_connect_baseline(const CollisionWorld& world, const ArmConfig& start, const ArmConfig& goal,
                                    const PlannerOptions& opt = {});

//! The goal moved by whole turns on the continuous joints so that each travels the short way from start [rad].
ArmConfig unwrap_goal(const ArmConfig& start, const ArmConfig& goal);

//! 64-bit FNV-1a digest of the waypoints' bit patterns (for determinism checks).
std::uint64_t path_digest(const std::vector<ArmConfig>& waypoints);

}  // namespace pavise_host
