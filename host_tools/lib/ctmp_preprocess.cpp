// CTMP preprocessing: ReachabilitySearch with the r_max cap, the valid/invalid frontiers, the invalid-region
// flood, explicit verified membership. See docs/ctmp.md for the rules this code keeps.
#include "ctmp_preprocess.hpp"

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <deque>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace pavise_host {

using pavise::GoalPredicate;
using pavise::GreedyStep;
using pavise::Heuristic;
using pavise::HeuristicTarget;
using pavise::HValue;
using pavise::kNumPrimitives;
using pavise::LatticeSpec;
using pavise::Metric;
using pavise::Status;

void CtmpOracle::valid_batch(const std::vector<LatticeState>& states, std::vector<std::uint8_t>* out) {
  out->resize(states.size());
  for (std::size_t k = 0; k < states.size(); ++k) (*out)[k] = valid(states[k]) ? 1 : 0;
}

void CtmpOracle::edge_batch(const std::vector<std::pair<LatticeState, LatticeState>>& edges,
                            std::vector<std::uint8_t>* out) {
  out->resize(edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) (*out)[k] = edge_ok(edges[k].first, edges[k].second) ? 1 : 0;
}

namespace {

// Undirected edge id: the key of the end from which the edge is a "+" step, times 8, plus the axis.
std::uint64_t edge_id(const LatticeState& s, int primitive, const LatticeState& t) {
  const std::uint64_t plus_end = (primitive % 2 == 0) ? s.key() : t.key();
  return (plus_end << 3) | static_cast<std::uint64_t>(primitive / 2);
}

// Priority of a state in OPEN: the exact integer h^2 for the lattice metric, h for the joint metric; ties by key.
double rank_of(const Heuristic& h, const HValue& v) {
  return h.metric == Metric::kLattice ? static_cast<double>(v.h2) : v.h;
}

using OpenSet = std::set<std::pair<double, std::uint64_t>>;

class Engine {
 public:
  Engine(const LatticeSpec& spec, const Heuristic& h, const GoalPredicate& goal, CtmpOracle& oracle,
         const CtmpParams& params)
      : spec_(spec), h_(h), goal_(goal), oracle_(oracle), params_(params) {
    flood_h_.metric = Metric::kLattice;
    if (h.metric == Metric::kLattice) flood_h_.weights = h.weights;
  }

  CtmpResult run();

 private:
  bool in_goal(const LatticeState& s) const { return goal_.contains(goal_.context, s); }
  bool covered(std::uint64_t k) const { return region_fast_.count(k) != 0; }

  bool valid(const LatticeState& s) {
    const std::uint64_t k = s.key();
    auto it = valid_memo_.find(k);
    if (it != valid_memo_.end()) return it->second != 0;
    ++result_.stats.valid_calls;
    const bool v = oracle_.valid(s);
    valid_memo_.emplace(k, v ? 1 : 0);
    return v;
  }

  bool edge(const LatticeState& s, int primitive, const LatticeState& t) {
    const std::uint64_t id = edge_id(s, primitive, t);
    auto it = edge_memo_.find(id);
    if (it != edge_memo_.end()) return it->second != 0;
    ++result_.stats.edge_calls;
    const bool v = oracle_.edge_ok(s, t);
    edge_memo_.emplace(id, v ? 1 : 0);
    return v;
  }

  void prefetch_valid(const std::vector<LatticeState>& states) {
    std::vector<LatticeState> todo;
    for (const LatticeState& s : states) {
      if (valid_memo_.count(s.key()) == 0) todo.push_back(s);
    }
    if (todo.empty()) return;
    std::vector<std::uint8_t> answers;
    oracle_.valid_batch(todo, &answers);
    result_.stats.valid_calls += todo.size();
    for (std::size_t k = 0; k < todo.size(); ++k) valid_memo_.emplace(todo[k].key(), answers[k]);
  }

  // Puts a frontier state into V or I (once), unless it is already settled.
  void classify(const LatticeState& s) {
    const std::uint64_t k = s.key();
    if (covered(k) || bad_.count(k) != 0 || explored_.count(k) != 0) return;
    if (valid(s)) {
      if (queued_v_.insert(k).second) v_.push_back(k);
    } else {
      if (queued_i_.insert(k).second) i_.push_back(k);
    }
  }

  void classify_neighbours(const LatticeState& s) {
    for (int p = 0; p < kNumPrimitives; ++p) {
      LatticeState t;
      if (pavise::apply_primitive(spec_, s, p, &t) && in_goal(t)) classify(t);
    }
  }

  // One sweep's bookkeeping.
  struct SweepState {
    HeuristicTarget target;
    std::unordered_map<std::uint64_t, std::uint32_t> chain;  // GR: key -> worst-case steps to a
    std::vector<std::uint64_t> gr_order;
    std::unordered_set<std::uint64_t> seen;  // in OPEN, popped, or handed to the frontier
    OpenSet open;
    std::vector<LatticeState> undefined;  // neighbours whose h is undefined (no joints): frontier directly
  };
  bool sweep(const LatticeState& a, CtmpRegion* region, std::vector<LatticeState>* frontier);
  void sweep_expand(SweepState& w, const LatticeState& s);
  bool greedy_verified(const SweepState& w, const LatticeState& s, std::uint32_t* worst);
  void record_region(const SweepState& w, CtmpRegion* region) const;
  void prefetch_level(const OpenSet& open, const HeuristicTarget& target,
                      const std::unordered_map<std::uint64_t, std::uint32_t>& chain);
  void flood(const LatticeState& seed, std::vector<LatticeState>* frontier);
  void rescue();
  // run()'s stages.
  void grow_valid_regions();
  void flood_invalid_regions();
  bool open_next_component(std::size_t* next_seed);
  CtmpResult collect_result();

  const LatticeSpec& spec_;
  const Heuristic& h_;
  const GoalPredicate& goal_;
  CtmpOracle& oracle_;
  const CtmpParams& params_;
  Heuristic flood_h_;

  std::unordered_map<std::uint64_t, std::uint8_t> valid_memo_;
  std::unordered_map<std::uint64_t, std::uint8_t> edge_memo_;
  std::unordered_map<std::uint64_t, std::uint32_t> region_fast_;
  std::unordered_set<std::uint64_t> explored_;  // invalid states popped by some sweep or flood
  std::unordered_set<std::uint64_t> bad_;       // home plan failed
  std::deque<std::uint64_t> v_, i_;
  std::unordered_set<std::uint64_t> queued_v_, queued_i_;
  CtmpResult result_;
};

void Engine::prefetch_level(const OpenSet& open, const HeuristicTarget& target,
                            const std::unordered_map<std::uint64_t, std::uint32_t>& chain) {
  // Everything in OPEN at the top rank: their validity, then the edges to the successors next() may pick that
  // are already verified. Pure answers into the memo; the sequential pass below decides as if unbatched.
  std::vector<LatticeState> level;
  const double top = open.begin()->first;
  for (auto it = open.begin(); it != open.end() && it->first == top; ++it)
    level.push_back(LatticeState::from_key(it->second));
  prefetch_valid(level);
  std::vector<std::pair<LatticeState, LatticeState>> edges;
  std::vector<std::uint64_t> ids;
  for (const LatticeState& s : level) {
    if (!valid(s)) continue;
    GreedyStep step;
    if (pavise::greedy_next(spec_, h_, goal_, target, s, &step) != Status::kOk || !step.found()) continue;
    const std::uint16_t mask = static_cast<std::uint16_t>(step.ties | (1u << step.primitive));
    for (int p = 0; p < kNumPrimitives; ++p) {
      if ((mask & (1u << p)) == 0) continue;
      LatticeState t;
      pavise::apply_primitive(spec_, s, p, &t);
      if (chain.count(t.key()) == 0) continue;
      const std::uint64_t id = edge_id(s, p, t);
      if (edge_memo_.count(id) != 0 || std::find(ids.begin(), ids.end(), id) != ids.end()) continue;
      ids.push_back(id);
      edges.emplace_back(s, t);
    }
  }
  if (edges.empty()) return;
  std::vector<std::uint8_t> answers;
  oracle_.edge_batch(edges, &answers);
  result_.stats.edge_calls += edges.size();
  for (std::size_t k = 0; k < edges.size(); ++k) edge_memo_.emplace(ids[k], answers[k]);
}

// ReachabilitySearch(a). True when a region was produced (a valid, target prepared). The frontier is s_fail (or
// the capped state) first, then OPEN in (rank, key) order, then neighbours without a defined h.
bool Engine::sweep(const LatticeState& a, CtmpRegion* region, std::vector<LatticeState>* frontier) {
  SweepState w;
  if (pavise::prepare_target(spec_, h_, a, &w.target) != Status::kOk) return false;
  ++result_.stats.sweeps;
  const std::uint64_t ka = a.key();
  w.chain.emplace(ka, 0);
  w.gr_order.push_back(ka);
  w.seen.insert(ka);
  sweep_expand(w, a);

  region->attractor = ka;
  region->stop = SweepStop::kExhausted;
  region->radius = std::numeric_limits<double>::infinity();
  double last_rank = -1.0;
  while (!w.open.empty()) {
    if (params_.batch_edges && w.open.begin()->first != last_rank) {
      last_rank = w.open.begin()->first;
      prefetch_level(w.open, w.target, w.chain);
    }
    const std::uint64_t ks = w.open.begin()->second;
    w.open.erase(w.open.begin());
    const LatticeState s = LatticeState::from_key(ks);
    ++result_.stats.sweep_pops;
    HValue hs;
    pavise::heuristic_to(spec_, h_, w.target, s, &hs);
    if (hs.h > params_.r_max) {  // [F] Algorithm 2: r := r_max, push s back, return
      region->stop = SweepStop::kCap;
      region->radius = params_.r_max;
      frontier->push_back(s);
      break;
    }
    if (!valid(s)) {  // the ball passes through invalid states
      explored_.insert(ks);
      sweep_expand(w, s);
      continue;
    }
    std::uint32_t worst = 0;
    if (!greedy_verified(w, s, &worst)) {  // s_fail: a valid state that does not greedily reach a
      region->stop = SweepStop::kFail;
      region->radius = hs.h;
      frontier->push_back(s);
      break;
    }
    w.chain.emplace(ks, worst);
    w.gr_order.push_back(ks);
    sweep_expand(w, s);
  }
  for (const auto& entry : w.open) frontier->push_back(LatticeState::from_key(entry.second));
  for (const LatticeState& t : w.undefined) frontier->push_back(t);
  record_region(w, region);
  return true;
}

// The neighbours of s in G_S not seen yet: into OPEN by rank, or straight to the frontier when h is undefined.
void Engine::sweep_expand(SweepState& w, const LatticeState& s) {
  for (int p = 0; p < kNumPrimitives; ++p) {
    LatticeState t;
    if (!pavise::apply_primitive(spec_, s, p, &t) || !in_goal(t)) continue;
    const std::uint64_t kt = t.key();
    if (!w.seen.insert(kt).second) continue;
    HValue hv;
    if (pavise::heuristic_to(spec_, h_, w.target, t, &hv)) {
      w.open.emplace(rank_of(h_, hv), kt);
    } else {
      w.undefined.push_back(t);
    }
  }
}

// Does the greedy step from the valid state s lead into GR over valid edges, for the chosen successor and every
// tie (every choice another platform could make)? *worst: the most steps to the attractor over those choices.
bool Engine::greedy_verified(const SweepState& w, const LatticeState& s, std::uint32_t* worst) {
  GreedyStep step;
  if (pavise::greedy_next(spec_, h_, goal_, w.target, s, &step) != Status::kOk || !step.found()) return false;
  if (step.ties != 0) ++result_.stats.marginal_ties;
  const std::uint16_t mask = static_cast<std::uint16_t>(step.ties | (1u << step.primitive));
  for (int p = 0; p < kNumPrimitives; ++p) {
    if ((mask & (1u << p)) == 0) continue;
    LatticeState t;
    pavise::apply_primitive(spec_, s, p, &t);
    auto it = w.chain.find(t.key());
    if (it == w.chain.end() || !edge(s, p, t)) return false;
    *worst = std::max(*worst, it->second + 1);
  }
  return true;
}

// The region's own states: GR without the states earlier regions own (first come), sorted, with their chains.
void Engine::record_region(const SweepState& w, CtmpRegion* region) const {
  region->verified = static_cast<std::uint32_t>(w.gr_order.size());
  std::vector<std::pair<std::uint64_t, std::uint16_t>> own;
  for (std::uint64_t k : w.gr_order) {
    if (region_fast_.count(k) != 0) continue;
    own.emplace_back(k, static_cast<std::uint16_t>(std::min<std::uint32_t>(w.chain.at(k), 0xFFFFu)));
  }
  std::sort(own.begin(), own.end());
  for (const auto& [k, c] : own) {
    region->covered.push_back(k);
    region->chain.push_back(c);
    region->longest_chain = std::max<std::uint32_t>(region->longest_chain, c);
  }
}

// GoThroughInvalid(seed): best-first flood from an invalid frontier state over G_S, through invalid and covered
// states, until the first valid uncovered (non-bad) state, which goes back to the frontier first.
void Engine::flood(const LatticeState& seed, std::vector<LatticeState>* frontier) {
  ++result_.stats.floods;
  HeuristicTarget target;
  pavise::prepare_target(spec_, flood_h_, seed, &target);
  std::unordered_set<std::uint64_t> seen;
  OpenSet open;
  open.emplace(0.0, seed.key());
  seen.insert(seed.key());
  while (!open.empty()) {
    const std::uint64_t ks = open.begin()->second;
    open.erase(open.begin());
    const LatticeState s = LatticeState::from_key(ks);
    ++result_.stats.flood_pops;
    HValue hs;
    pavise::heuristic_to(spec_, flood_h_, target, s, &hs);
    if (hs.h > params_.r_max_invalid) {
      frontier->push_back(s);
      break;
    }
    if (valid(s)) {
      if (!covered(ks) && bad_.count(ks) == 0) {
        frontier->push_back(s);
        break;
      }
    } else {
      explored_.insert(ks);
    }
    for (int p = 0; p < kNumPrimitives; ++p) {
      LatticeState t;
      if (!pavise::apply_primitive(spec_, s, p, &t) || !in_goal(t)) continue;
      if (!seen.insert(t.key()).second) continue;
      HValue ht;
      pavise::heuristic_to(spec_, flood_h_, target, t, &ht);
      open.emplace(rank_of(flood_h_, ht), t.key());
    }
  }
  for (const auto& entry : open) frontier->push_back(LatticeState::from_key(entry.second));
}

// A valid state whose home plan failed is covered only if some sweep verified it. For each one still uncovered
// (in key order), sweep from its valid neighbours (in primitive order, even if they are covered already) until it
// is: the new region owns the states of its greedy set not yet owned, whatever its attractor owns.
void Engine::rescue() {
  std::vector<std::uint64_t> bad(bad_.begin(), bad_.end());
  std::sort(bad.begin(), bad.end());
  std::unordered_set<std::uint64_t> tried;  // attractor candidates already swept by this pass
  for (std::uint64_t kb : bad) {
    const LatticeState b = LatticeState::from_key(kb);
    for (int p = 0; p < kNumPrimitives && !covered(kb); ++p) {
      LatticeState t;
      if (!pavise::apply_primitive(spec_, b, p, &t) || !in_goal(t) || !valid(t)) continue;
      const std::uint64_t kt = t.key();
      if (bad_.count(kt) != 0 || !tried.insert(kt).second) continue;
      CtmpRegion region;
      ++result_.stats.home_calls;
      if (!oracle_.plan_home(t, &region.home_path)) {
        bad_.insert(kt);
        continue;
      }
      std::vector<LatticeState> frontier;
      if (!sweep(t, &region, &frontier) || region.covered.empty()) continue;
      ++result_.stats.rescue_regions;
      const std::uint32_t id = static_cast<std::uint32_t>(result_.regions.size());
      for (std::uint64_t c : region.covered) region_fast_.emplace(c, id);
      result_.regions.push_back(std::move(region));
    }
  }
}

CtmpResult Engine::run() {
  if (params_.prefetch_validity && !params_.goal_states.empty()) prefetch_valid(params_.goal_states);
  std::size_t next_seed = 0;
  do {
    while (!v_.empty() || !i_.empty()) {
      grow_valid_regions();
      flood_invalid_regions();
    }
  } while (open_next_component(&next_seed));  // frontier exhausted: the next unsettled seed opens another component
  if (params_.rescue_bad) rescue();
  return collect_result();
}

// Every queued valid state not yet settled becomes an attractor: its home path, then its sweep.
void Engine::grow_valid_regions() {
  std::vector<LatticeState> frontier;
  while (!v_.empty()) {
    const std::uint64_t k = v_.front();
    v_.pop_front();
    queued_v_.erase(k);
    if (covered(k) || bad_.count(k) != 0) continue;
    const LatticeState s = LatticeState::from_key(k);
    CtmpRegion region;
    ++result_.stats.home_calls;
    if (!oracle_.plan_home(s, &region.home_path)) {  // never an attractor; the flood goes on around it
      bad_.insert(k);
      classify_neighbours(s);
      continue;
    }
    frontier.clear();
    if (!sweep(s, &region, &frontier)) {
      bad_.insert(k);
      classify_neighbours(s);
      continue;
    }
    const std::uint32_t id = static_cast<std::uint32_t>(result_.regions.size());
    for (std::uint64_t c : region.covered) region_fast_.emplace(c, id);
    result_.regions.push_back(std::move(region));
    for (const LatticeState& t : frontier) classify(t);
    if (params_.progress != nullptr)
      params_.progress(params_.progress_context, result_.regions.size(), region_fast_.size());
  }
}

// Queued invalid states: floods through invalid space, until one finds valid states to grow again.
void Engine::flood_invalid_regions() {
  std::vector<LatticeState> frontier;
  while (!i_.empty()) {
    const std::uint64_t k = i_.front();
    i_.pop_front();
    queued_i_.erase(k);
    if (explored_.count(k) != 0) continue;
    frontier.clear();
    flood(LatticeState::from_key(k), &frontier);
    for (const LatticeState& t : frontier) classify(t);
    if (!v_.empty()) break;  // back to growing valid regions
  }
}

// The next seed in G_S that is not settled yet, queued; false when none is left.
bool Engine::open_next_component(std::size_t* next_seed) {
  while (*next_seed < params_.seeds.size()) {
    const LatticeState s = params_.seeds[(*next_seed)++];
    if (!pavise::state_in_spec(spec_, s) || !in_goal(s)) continue;
    const std::uint64_t k = s.key();
    if (covered(k) || bad_.count(k) != 0 || explored_.count(k) != 0) continue;
    classify(s);
    if (!v_.empty() || !i_.empty()) return true;
  }
  return false;
}

CtmpResult Engine::collect_result() {
  CtmpStats& st = result_.stats;
  for (const auto& [k, r] : region_fast_) result_.region_of.emplace(k, r);
  result_.bad_attractors.assign(bad_.begin(), bad_.end());
  std::sort(result_.bad_attractors.begin(), result_.bad_attractors.end());
  for (const auto& [k, v] : valid_memo_) {
    if (v != 0 && !covered(k)) result_.uncovered_valid.push_back(k);
  }
  std::sort(result_.uncovered_valid.begin(), result_.uncovered_valid.end());
  st.goal_states = params_.goal_states.size();
  st.evaluated_states = valid_memo_.size();
  st.valid_states = 0;
  if (!params_.goal_states.empty() && params_.prefetch_validity) {
    for (const LatticeState& s : params_.goal_states) st.valid_states += valid_memo_.at(s.key());
  } else {
    for (const auto& entry : valid_memo_) st.valid_states += entry.second;
  }
  st.covered_states = region_fast_.size();
  st.regions = result_.regions.size();
  st.bad_attractors = result_.bad_attractors.size();
  st.uncovered_valid = result_.uncovered_valid.size();
  for (const CtmpRegion& r : result_.regions) {
    st.longest_chain = std::max(st.longest_chain, r.longest_chain);
    for (std::uint16_t c : r.chain) ++st.chain_histogram[c];
    char buf[32];
    if (std::isinf(r.radius)) {
      std::snprintf(buf, sizeof buf, "inf");
    } else {
      std::snprintf(buf, sizeof buf, "%.6g", r.radius);
    }
    ++st.radius_histogram[buf];
  }
  return std::move(result_);
}

void chain_bound_search(const Heuristic& h, double r2, int axis, double used, std::uint32_t sum, std::uint32_t* best) {
  if (axis == pavise::kLatticeDims) {
    *best = std::max(*best, sum);
    return;
  }
  const double w = static_cast<double>(h.weights[axis]);
  for (std::uint32_t d = 0;; ++d) {
    const double c = used + (w * d) * (w * d);
    if (c > r2) break;
    chain_bound_search(h, r2, axis + 1, c, sum + d, best);
  }
}

}  // namespace

CtmpResult ctmp_preprocess(const LatticeSpec& spec, const Heuristic& h, const GoalPredicate& goal, CtmpOracle& oracle,
                           const CtmpParams& params) {
  Engine engine(spec, h, goal, oracle, params);
  return engine.run();
}

std::string serialise(const CtmpResult& result) {
  std::string out = "ctmp-regions v1\n";
  char buf[128];
  std::snprintf(buf, sizeof buf, "regions %zu\n", result.regions.size());
  out += buf;
  for (std::size_t i = 0; i < result.regions.size(); ++i) {
    const CtmpRegion& r = result.regions[i];
    std::snprintf(buf, sizeof buf, "region %zu attractor %014" PRIx64 " radius %a stop %d verified %u longest %u\n", i,
                  r.attractor, r.radius, static_cast<int>(r.stop), r.verified, r.longest_chain);
    out += buf;
    for (std::size_t k = 0; k < r.covered.size(); ++k) {
      std::snprintf(buf, sizeof buf, " %014" PRIx64 ":%u", r.covered[k], static_cast<unsigned>(r.chain[k]));
      out += buf;
    }
    out += "\n path";
    for (const pavise::JointVector& q : r.home_path) {
      out += " [";
      for (int j = 0; j < pavise::kArmJoints; ++j) {
        std::snprintf(buf, sizeof buf, "%s%a", j == 0 ? "" : " ", q[j]);
        out += buf;
      }
      out += "]";
    }
    out += "\n";
  }
  out += "bad";
  for (std::uint64_t k : result.bad_attractors) {
    std::snprintf(buf, sizeof buf, " %014" PRIx64, k);
    out += buf;
  }
  out += "\nuncovered";
  for (std::uint64_t k : result.uncovered_valid) {
    std::snprintf(buf, sizeof buf, " %014" PRIx64, k);
    out += buf;
  }
  out += "\n";
  return out;
}

std::uint32_t lattice_chain_bound(const Heuristic& h, double r) {
  if (!std::isfinite(r)) return std::numeric_limits<std::uint32_t>::max();
  std::uint32_t best = 0;
  chain_bound_search(h, r * r, 0, 0.0, 0, &best);
  return best;
}

std::vector<LatticeState> enumerate_goal_states(const LatticeSpec& spec, const GoalPredicate& goal,
                                                const LatticeState& lo, const LatticeState& hi) {
  std::vector<LatticeState> out;
  std::array<std::int32_t, pavise::kLatticeDims> first{}, last{}, idx{};
  for (int k = 0; k < pavise::kLatticeDims; ++k) {
    first[k] = std::max<std::int32_t>(lo.i[k], spec.axis[k].min_index);
    last[k] = std::min<std::int32_t>(hi.i[k], spec.axis[k].min_index + spec.axis[k].count - 1);
    if (first[k] > last[k]) return out;
    idx[k] = first[k];
  }
  for (;;) {
    LatticeState s;
    for (int k = 0; k < pavise::kLatticeDims; ++k) s.i[k] = static_cast<std::int16_t>(idx[k]);
    if (goal.contains(goal.context, s)) out.push_back(s);
    int k = 0;
    for (; k < pavise::kLatticeDims; ++k) {
      if (++idx[k] <= last[k]) break;
      idx[k] = first[k];
    }
    if (k == pavise::kLatticeDims) break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<LatticeState> enumerate_cap_goal_states(const pavise::CapGoalRegion& region) {
  const LatticeSpec& spec = region.spec;
  const pavise::CapGoalParams& p = region.params;
  std::int32_t first_roll = 0;
  while (((p.roll_mask >> first_roll) & 1u) == 0) ++first_roll;
  std::vector<LatticeState> out;
  auto range = [&](int k) {
    return std::make_pair(spec.axis[k].min_index, spec.axis[k].min_index + spec.axis[k].count);
  };
  for (std::int32_t x = range(pavise::kAxisX).first; x < range(pavise::kAxisX).second; ++x) {
    for (std::int32_t y = range(pavise::kAxisY).first; y < range(pavise::kAxisY).second; ++y) {
      for (std::int32_t z = range(pavise::kAxisZ).first; z < range(pavise::kAxisZ).second; ++z) {
        LatticeState s;
        s.i = {static_cast<std::int16_t>(x),           static_cast<std::int16_t>(y),
               static_cast<std::int16_t>(z),           static_cast<std::int16_t>(first_roll),
               static_cast<std::int16_t>(p.pitch_min), static_cast<std::int16_t>(p.yaw_first),
               static_cast<std::int16_t>(p.free_min)};
        if (!pavise::cap_goal_contains(region, s)) continue;  // position part fails
        for (std::int32_t r = 0; r < spec.axis[pavise::kAxisRoll].count; ++r) {
          if (((p.roll_mask >> r) & 1u) == 0) continue;
          for (std::int32_t pi = p.pitch_min; pi <= p.pitch_max; ++pi) {
            for (std::int32_t yo = 0; yo < p.yaw_length; ++yo) {
              for (std::int32_t f = p.free_min; f <= p.free_max; ++f) {
                LatticeState t = s;
                t.i[pavise::kAxisRoll] = static_cast<std::int16_t>(r);
                t.i[pavise::kAxisPitch] = static_cast<std::int16_t>(pi);
                t.i[pavise::kAxisYaw] =
                    static_cast<std::int16_t>((p.yaw_first + yo) % spec.axis[pavise::kAxisYaw].count);
                t.i[pavise::kAxisFree] = static_cast<std::int16_t>(f);
                out.push_back(t);
              }
            }
          }
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pavise_host
