#pragma once
//! @file ctmp_preprocess.hpp
//! Host-side CTMP preprocessing (ctmp.md §3-5 with every fix of §10; docs/ctmp.md): attractors, subregions with
//! explicitly verified membership, and per-region greedy chain bounds. Robot-independent: validity, edges and the
//! home planner come in through CtmpOracle; the greedy step is the runtime's own pavise::greedy_next.

#include <pavise/ctmp/lattice.hpp>
#include <pavise/types.hpp>

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace pavise_host {

using pavise::LatticeState;

//! What the preprocessing needs to know about the robot and the world. Every function must be a pure function of
//! its arguments (the preprocessing memoises each answer by key and asks each question at most once).
class CtmpOracle {
 public:
  virtual ~CtmpOracle() = default;
  //! The state's (deterministic) IK exists, its configuration is collision free. Only asked for states in G_S.
  virtual bool valid(const LatticeState& s) = 0;
  //! The straight joint-space segment joints(s) -> joints(t) is collision free. Only asked for neighbours s, t
  //! (one primitive apart) that are both valid. Must be symmetric: the memo is keyed by the undirected edge.
  virtual bool edge_ok(const LatticeState& s, const LatticeState& t) = 0;
  //! Plans home -> joints(attractor); false when no path was found (the state then never becomes an attractor).
  virtual bool plan_home(const LatticeState& attractor, std::vector<pavise::JointVector>* path) = 0;
  //! valid() for many states at once: (*out)[k] = valid(states[k]). The default loops; an override may split
  //! the list over threads: the answers, not their order of computation, determine the output.
  virtual void valid_batch(const std::vector<LatticeState>& states, std::vector<std::uint8_t>* out);
  //! edge_ok() for many pairs at once, same contract as valid_batch.
  virtual void edge_batch(const std::vector<std::pair<LatticeState, LatticeState>>& edges,
                          std::vector<std::uint8_t>* out);
};

struct CtmpParams {
  //! r_max [h units]: [F] Algorithm 2. A popped state with h > r_max ends the sweep (r := r_max, the state goes
  //! back to the frontier). Infinity disables the cap.
  double r_max = 3.0;
  //! Cap of the invalid-region flood ([9]: 1000 in milli-units, i.e. effectively none), in lattice-metric units.
  double r_max_invalid = std::numeric_limits<double>::infinity();
  //! Seeds, tried in order (after the frontier is exhausted, the next seed not yet processed starts a new
  //! component). The generator passes a seeded random permutation of G_S or a few chosen states.
  std::vector<LatticeState> seeds;
  //! When non-empty: all of G_S, in any order. Used for statistics, and, with prefetch_validity, to evaluate
  //! valid() over all of G_S up front through CtmpOracle::valid_batch (parallelisable).
  std::vector<LatticeState> goal_states;
  bool prefetch_validity = false;
  //! Per popped level of each sweep, batch the edge checks of the level through CtmpOracle::edge_batch.
  bool batch_edges = false;
  //! After the main loop, try to cover every still uncovered state whose home plan failed by sweeping from its
  //! valid neighbours (such a region's attractor may belong to an earlier region).
  bool rescue_bad = true;
  // No PruneRegions: with explicit first-come membership every region owns at least its attractor (an attractor
  // is always an uncovered state), so no region is redundant for the lookup.
  //! Progress callback (may be null): called after every region with (regions, covered states).
  void (*progress)(void* context, std::size_t regions, std::size_t covered) = nullptr;
  void* progress_context = nullptr;
};

//! Why a reachability sweep stopped.
enum class SweepStop : std::uint8_t {
  kFail = 0,       //!< a valid state was not greedy-verified (s_fail); radius = h(s_fail)
  kCap = 1,        //!< a popped state had h > r_max; radius = r_max
  kExhausted = 2,  //!< OPEN emptied: the whole reachable part of G_S was processed; radius = infinity
};

struct CtmpRegion {
  std::uint64_t attractor = 0;  //!< key of s_i
  double radius = 0.0;          //!< see SweepStop; informational (coverage is `covered`, not the ball)
  SweepStop stop = SweepStop::kFail;
  std::uint32_t verified = 0;          //!< size of the greedy set GR of the sweep (includes states of earlier regions)
  std::vector<std::uint64_t> covered;  //!< sorted keys assigned to this region (each key to exactly one region)
  std::vector<std::uint16_t> chain;    //!< parallel to covered: worst-case greedy steps to the attractor
  std::uint32_t longest_chain = 0;     //!< max of chain
  std::vector<pavise::JointVector> home_path;  //!< as returned by plan_home
};

struct CtmpStats {
  std::size_t goal_states = 0;       //!< |G_S| when CtmpParams::goal_states was given, else 0
  std::size_t valid_states = 0;      //!< valid states among goal_states (or among the states evaluated)
  std::size_t evaluated_states = 0;  //!< states whose validity was computed
  std::size_t covered_states = 0;
  std::size_t regions = 0;
  std::size_t bad_attractors = 0;   //!< candidates whose home plan failed
  std::size_t uncovered_valid = 0;  //!< valid evaluated states not covered
  std::size_t marginal_ties = 0;    //!< sweep pops whose next() reported ties (kJoint)
  std::size_t rescue_regions = 0;   //!< regions made by the rescue pass
  std::size_t sweeps = 0, floods = 0;
  std::size_t sweep_pops = 0, flood_pops = 0;
  std::size_t valid_calls = 0, edge_calls = 0, home_calls = 0;
  std::uint32_t longest_chain = 0;
  std::map<std::uint32_t, std::size_t> chain_histogram;  //!< chain length -> covered states
  std::map<std::string, std::size_t> radius_histogram;   //!< "%.6g" radius (or "inf") -> regions
};

struct CtmpResult {
  std::vector<CtmpRegion> regions;
  std::map<std::uint64_t, std::uint32_t> region_of;  //!< covered key -> index into regions
  std::vector<std::uint64_t> bad_attractors;         //!< sorted
  std::vector<std::uint64_t> uncovered_valid;        //!< sorted
  CtmpStats stats;
};

//! The preprocessing. Deterministic: same inputs and oracle answers -> same result, whatever the batching.
CtmpResult ctmp_preprocess(const pavise::LatticeSpec& spec, const pavise::Heuristic& h,
                           const pavise::GoalPredicate& goal, CtmpOracle& oracle, const CtmpParams& params);

//! Canonical text of the result (regions with attractor, radius as hexfloat, covered keys and chains; bad
//! attractors); equal strings <=> equal results. Home paths are included as hexfloats.
std::string serialise(const CtmpResult& result);

//! Largest L1 index distance sum |d_k| over integer d with sum (w_k d_k)^2 <= r^2 (wrap ignored): the bound on
//! any greedy chain of a region capped at r under the lattice metric (each verified step reduces one |d_k|).
std::uint32_t lattice_chain_bound(const pavise::Heuristic& h, double r);

//! All states with lo.i[k] <= i[k] <= hi.i[k] (clipped to the spec) accepted by `goal`, in key order. Brute force
//! over the sub-box: for tests and small configurations (the full paper spec is 6.7e9 states).
std::vector<LatticeState> enumerate_goal_states(const pavise::LatticeSpec& spec, const pavise::GoalPredicate& goal,
                                                const LatticeState& lo, const LatticeState& hi);

//! All states of G_S for a cap region, in key order: position cells of the shell x orientation window (no scan of
//! the full 7-D box).
std::vector<LatticeState> enumerate_cap_goal_states(const pavise::CapGoalRegion& region);

}  // namespace pavise_host
