// CTMP preprocessing on synthetic worlds: a box goal region with invalid boxes and a wall of invalid edges, and a
// patch of the curved cap shell with an invalid ball. Checks: (a) coverage of the seed's component, (b) the runtime
// greedy walk from EVERY covered state reaches its attractor through valid states and edges within the recorded
// bound (also under last-bit noise in the joint map: the tie rule), (c) byte-identical reruns, also batched over
// two threads, (d) a failed home plan never makes an attractor, (e) the r_max cap bounds every chain.
#include "ctmp_preprocess.hpp"
#include "generate_stages.hpp"

#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/ctmp/lattice.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using pavise::LatticeState;
using pavise::Status;
using pavise_host::CtmpOracle;
using pavise_host::CtmpParams;
using pavise_host::CtmpResult;

const pavise::LatticeSpec& spec() {
  static const pavise::LatticeSpec s = pavise::paper_lattice_spec();
  return s;
}

// ---- goal regions -------------------------------------------------------------------------------------------

struct BoxRegion {
  std::array<std::int32_t, 7> lo{}, hi{};  // roll and yaw: wrapping window lo..hi (mod 36)
  static bool contains(const void* ctx, const LatticeState& s) {
    const auto* b = static_cast<const BoxRegion*>(ctx);
    for (int k = 0; k < 7; ++k) {
      if (k == pavise::kAxisRoll || k == pavise::kAxisYaw) {
        const int off = ((s.i[k] - b->lo[k]) % 36 + 36) % 36;
        if (off > ((b->hi[k] - b->lo[k]) % 36 + 36) % 36) return false;
      } else if (s.i[k] < b->lo[k] || s.i[k] > b->hi[k]) {
        return false;
      }
    }
    return true;
  }
  pavise::GoalPredicate predicate() const { return {&BoxRegion::contains, this}; }
};

BoxRegion small_box() {
  BoxRegion b;
  b.lo = {35, -20, 30, 35, 8, 0, 40};
  b.hi = {42, -13, 33, 1, 10, 0, 43};  // 8 x 8 x 4 x 3 (roll 35, 0, 1) x 3 x 1 x 4 = 9216 states
  return b;
}

// A patch of the cap shell with a narrow orientation window.
struct ShellPatch {
  pavise::CapGoalRegion cap;
  static bool contains(const void* ctx, const LatticeState& s) {
    const auto* p = static_cast<const ShellPatch*>(ctx);
    if (s.i[pavise::kAxisY] < -15 || s.i[pavise::kAxisZ] < 35 || s.i[pavise::kAxisZ] > 54) return false;
    return pavise::cap_goal_contains(p->cap, s);
  }
  pavise::GoalPredicate predicate() const { return {&ShellPatch::contains, this}; }
};

ShellPatch make_shell() {
  pavise::CapGoalParams params;
  params.yaw_first = 0;
  params.yaw_length = 1;
  params.pitch_min = 8;
  params.pitch_max = 10;
  params.roll_mask = 1;
  params.free_min = 40;
  params.free_max = 43;
  ShellPatch p;
  EXPECT_EQ(pavise::make_cap_goal_region(spec(), params, &p.cap), Status::kOk);
  return p;
}

// ---- toy worlds ---------------------------------------------------------------------------------------------

struct ToyWorld : CtmpOracle {
  enum class Kind { kBox, kShell } kind = Kind::kBox;
  bool home_failures = false;

  bool valid_pure(const LatticeState& s) const {
    const auto& i = s.i;
    if (kind == Kind::kBox) {
      if (i[0] >= 37 && i[0] <= 38 && i[1] >= -18 && i[1] <= -16) return false;  // a pillar
      if (i[6] == 42 && i[4] == 10 && i[0] >= 40) return false;                  // a slab
      if (i[2] == 31 && i[1] == -14 && i[0] == 41 && i[3] == 0) return false;    // one cell
      return true;
    }
    pavise::Pose pose;
    double fa = 0;
    pavise::state_to_pose(spec(), s, &pose, &fa);
    if ((pose.position - pavise::Vec3(0.80, -0.15, 0.90)).norm() < 0.07 && i[6] >= 42) return false;  // a ball
    if (i[4] == 10 && i[2] >= 45 && i[2] <= 47) return false;                                         // a slab
    return true;
  }
  bool edge_pure(const LatticeState& s, const LatticeState& t) const {
    // A wall of invalid edges between y = -14 and y = -13 for x <= 37 (both ends valid).
    const int ya = std::min(s.i[1], t.i[1]), yb = std::max(s.i[1], t.i[1]);
    if (kind == Kind::kBox && ya == -14 && yb == -13 && s.i[0] <= 37) return false;
    // Shell: free-angle moves at pitch 8 are blocked for z >= 50.
    if (kind == Kind::kShell && s.i[6] != t.i[6] && s.i[4] == 8 && s.i[2] >= 50) return false;
    return true;
  }
  bool home_ok(const LatticeState& s) const {
    if (!home_failures) return true;
    return !((s.i[0] + s.i[1] + s.i[2]) % 3 == 0 && s.i[6] == 41);
  }

  bool valid(const LatticeState& s) override {
    ++valid_calls;
    return valid_pure(s);
  }
  bool edge_ok(const LatticeState& s, const LatticeState& t) override {
    ++edge_calls;
    EXPECT_TRUE(valid_pure(s) && valid_pure(t));  // the contract: only asked for valid ends
    return edge_pure(s, t);
  }
  bool plan_home(const LatticeState& s, std::vector<pavise::JointVector>* path) override {
    ++home_calls;
    if (!home_ok(s)) return false;
    pavise::JointVector q;
    for (int k = 0; k < 7; ++k) q[k] = 0.01 * s.i[k];
    path->assign({pavise::JointVector::Zero(), q});
    return true;
  }
  std::size_t valid_calls = 0, edge_calls = 0, home_calls = 0;
};

// The same answers, computed over two threads in batches (how the lead can parallelise the oracle).
struct ThreadedWorld : ToyWorld {
  void valid_batch(const std::vector<LatticeState>& states, std::vector<std::uint8_t>* out) override {
    out->assign(states.size(), 0);
    auto work = [&](std::size_t from, std::size_t step) {
      for (std::size_t k = from; k < states.size(); k += step) (*out)[k] = valid_pure(states[k]) ? 1 : 0;
    };
    std::thread t(work, 1, 2);
    work(0, 2);
    t.join();
  }
  void edge_batch(const std::vector<std::pair<LatticeState, LatticeState>>& edges,
                  std::vector<std::uint8_t>* out) override {
    out->assign(edges.size(), 0);
    auto work = [&](std::size_t from, std::size_t step) {
      for (std::size_t k = from; k < edges.size(); k += step) {
        (*out)[k] = edge_pure(edges[k].first, edges[k].second) ? 1 : 0;
      }
    };
    std::thread t(work, 1, 2);
    work(0, 2);
    t.join();
  }
};

// Joint map for the joint metric: linear in the indices (exact ties under symmetric moves) plus optional tiny
// per-state noise standing in for another platform's last bits.
struct LinearJoints {
  double noise = 0.0;
  static Status map(const void* ctx, const LatticeState& s, pavise::JointVector* q) {
    const auto* self = static_cast<const LinearJoints*>(ctx);
    for (int k = 0; k < 7; ++k) (*q)[k] = 0.1 * static_cast<double>(s.i[k]);
    if (self->noise != 0.0) {
      const std::uint64_t k = s.key() * 0x9E3779B97F4A7C15ull;
      for (int j = 0; j < 7; ++j) {
        (*q)[j] += self->noise * (static_cast<double>((k >> (j * 8)) & 0xFF) / 255.0 - 0.5);
      }
    }
    return Status::kOk;
  }
  pavise::JointMap joint_map() const { return {&LinearJoints::map, this}; }
};

// ---- checks -------------------------------------------------------------------------------------------------

// The connected component of `seed` in the lattice graph of G_S (all states, valid or not).
std::set<std::uint64_t> component(const pavise::GoalPredicate& g, const LatticeState& seed) {
  std::set<std::uint64_t> seen{seed.key()};
  std::deque<LatticeState> q{seed};
  while (!q.empty()) {
    const LatticeState s = q.front();
    q.pop_front();
    for (int p = 0; p < pavise::kNumPrimitives; ++p) {
      LatticeState t;
      if (pavise::apply_primitive(spec(), s, p, &t) && g.contains(g.context, t) && seen.insert(t.key()).second) {
        q.push_back(t);
      }
    }
  }
  return seen;
}

// (b): for every covered state, the runtime walk reaches the region's attractor through valid states and valid
// edges, within the state's and the region's recorded chain bound. Returns the longest walk.
std::uint32_t check_walks(const CtmpResult& r, const pavise::Heuristic& h, const pavise::GoalPredicate& g,
                          const ToyWorld& world) {
  std::uint32_t longest = 0;
  for (const pavise_host::CtmpRegion& region : r.regions) {
    const LatticeState a = LatticeState::from_key(region.attractor);
    EXPECT_TRUE(world.valid_pure(a));
    for (std::size_t k = 0; k < region.covered.size(); ++k) {
      const LatticeState s = LatticeState::from_key(region.covered[k]);
      pavise::GreedyChain chain;
      const Status st = pavise::greedy_walk(spec(), h, g, s, a, region.longest_chain, &chain);
      EXPECT_EQ(st, Status::kOk) << std::hex << region.covered[k];
      if (st != Status::kOk) continue;
      EXPECT_LE(chain.size() - 1, region.chain[k]);
      EXPECT_LE(region.chain[k], region.longest_chain);
      longest = std::max<std::uint32_t>(longest, static_cast<std::uint32_t>(chain.size() - 1));
      for (std::size_t j = 0; j < chain.size(); ++j) {
        EXPECT_TRUE(world.valid_pure(chain[j]));
        EXPECT_TRUE(g.contains(g.context, chain[j]));
        if (j > 0) {
          EXPECT_TRUE(world.edge_pure(chain[j - 1], chain[j]));
        }
      }
    }
  }
  return longest;
}

void check_bookkeeping(const CtmpResult& r) {
  std::size_t covered = 0;
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    const auto& region = r.regions[i];
    ASSERT_EQ(region.covered.size(), region.chain.size());
    EXPECT_TRUE(std::is_sorted(region.covered.begin(), region.covered.end()));
    // A region owns its attractor, except a rescue region (attractor owned by an earlier region).
    EXPECT_TRUE(std::binary_search(region.covered.begin(), region.covered.end(), region.attractor) ||
                r.region_of.at(region.attractor) < i);
    for (std::uint64_t k : region.covered) EXPECT_EQ(r.region_of.at(k), i);
    covered += region.covered.size();
  }
  EXPECT_EQ(covered, r.region_of.size());
  EXPECT_EQ(r.stats.covered_states, covered);
}

CtmpParams params_for(const pavise::GoalPredicate& g, double r_max, bool all_states_as_seeds) {
  CtmpParams p;
  p.r_max = r_max;
  // Sub-box enclosing both toy regions: x, y, z over the spec, the toy orientation windows.
  LatticeState lo, hi;
  lo.i = {-512, -512, -512, 0, 8, 0, 40};
  hi.i = {511, 511, 511, 35, 10, 0, 43};
  p.goal_states = pavise_host::enumerate_goal_states(spec(), g, lo, hi);
  if (all_states_as_seeds) {
    p.seeds = p.goal_states;
  } else {
    p.seeds = {p.goal_states[p.goal_states.size() / 2]};
  }
  return p;
}

TEST(CtmpPreprocess, BoxWorldCoversComponentAndWalksVerify) {
  const BoxRegion box = small_box();
  const pavise::GoalPredicate g = box.predicate();
  ToyWorld world;
  pavise::Heuristic h;  // lattice metric, unit weights
  const CtmpParams params = params_for(g, 3.0, false);
  ASSERT_EQ(params.goal_states.size(), 9216u);
  const CtmpResult r = pavise_host::ctmp_preprocess(spec(), h, g, world, params);
  check_bookkeeping(r);
  // (a) every valid state of the seed's component is covered (the box is connected, so all valid states).
  const std::set<std::uint64_t> comp = component(g, params.seeds[0]);
  EXPECT_EQ(comp.size(), 9216u);
  std::size_t valid = 0;
  for (std::uint64_t k : comp) {
    if (!world.valid_pure(LatticeState::from_key(k))) continue;
    ++valid;
    EXPECT_EQ(r.region_of.count(k), 1u) << std::hex << k;
  }
  EXPECT_EQ(r.stats.covered_states, valid);
  EXPECT_EQ(r.stats.uncovered_valid, 0u);
  EXPECT_GT(r.regions.size(), 1u);
  // (b) and (e).
  const std::uint32_t longest = check_walks(r, h, g, world);
  EXPECT_EQ(longest, r.stats.longest_chain);  // lattice metric, no ties: the recorded bound is attained
  const std::uint32_t bound = pavise_host::lattice_chain_bound(h, 3.0);
  EXPECT_EQ(bound, 7u);
  EXPECT_LE(r.stats.longest_chain, bound);
  for (const auto& region : r.regions) {
    pavise::HeuristicTarget t;
    ASSERT_EQ(pavise::prepare_target(spec(), h, LatticeState::from_key(region.attractor), &t), Status::kOk);
    for (std::uint64_t k : region.covered) {
      pavise::HValue v;
      ASSERT_TRUE(pavise::heuristic_to(spec(), h, t, LatticeState::from_key(k), &v));
      EXPECT_LE(v.h, 3.0);
    }
    if (region.stop == pavise_host::SweepStop::kCap) {
      EXPECT_EQ(region.radius, 3.0);
    }
  }
  // Memoisation: each question asked at most once.
  EXPECT_LE(world.valid_calls, 9216u);
  EXPECT_EQ(world.valid_calls, r.stats.valid_calls);
  EXPECT_EQ(world.home_calls, r.regions.size());
  std::printf(
      "box: |G_S| %zu valid %zu covered %zu regions %zu longest %u (bound %u) valid_calls %zu edge_calls %zu "
      "sweeps %zu floods %zu\n",
      r.stats.goal_states, valid, r.stats.covered_states, r.stats.regions, r.stats.longest_chain, bound,
      r.stats.valid_calls, r.stats.edge_calls, r.stats.sweeps, r.stats.floods);
}

TEST(CtmpPreprocess, WeightedCapBoundsChains) {
  const BoxRegion box = small_box();
  const pavise::GoalPredicate g = box.predicate();
  ToyWorld world;
  pavise::Heuristic h;
  h.weights = {2, 2, 2, 3, 3, 3, 1};
  for (double r_max : {4.0, 6.5, std::numeric_limits<double>::infinity()}) {
    const CtmpParams params = params_for(g, r_max, false);
    const CtmpResult r = pavise_host::ctmp_preprocess(spec(), h, g, world, params);
    check_bookkeeping(r);
    const std::uint32_t bound = pavise_host::lattice_chain_bound(h, r_max);
    EXPECT_LE(r.stats.longest_chain, bound) << r_max;
    EXPECT_EQ(check_walks(r, h, g, world), r.stats.longest_chain);
    EXPECT_EQ(r.stats.uncovered_valid, 0u);
    std::printf("weighted r_max %g: regions %zu longest %u bound %u\n", r_max, r.stats.regions, r.stats.longest_chain,
                bound);
  }
  // r = 4 with w = (2,2,2,3,3,3,1): 3 position steps (12) + 2 free-angle steps (4) = 16 <= 16 -> 5 steps.
  EXPECT_EQ(pavise_host::lattice_chain_bound(h, 4.0), 5u);
}

TEST(CtmpPreprocess, RerunsAreByteIdenticalAlsoBatchedOverTwoThreads) {
  const ShellPatch shell = make_shell();
  const pavise::GoalPredicate g = shell.predicate();
  pavise::Heuristic h;
  h.weights = {2, 2, 2, 1, 1, 1, 1};
  CtmpParams params = params_for(g, 4.5, true);
  ToyWorld w1, w2;
  w1.kind = w2.kind = ToyWorld::Kind::kShell;
  const std::string a = pavise_host::serialise(pavise_host::ctmp_preprocess(spec(), h, g, w1, params));
  const std::string b = pavise_host::serialise(pavise_host::ctmp_preprocess(spec(), h, g, w2, params));
  EXPECT_EQ(a, b);
  ThreadedWorld w3;
  w3.kind = ToyWorld::Kind::kShell;
  params.prefetch_validity = true;
  params.batch_edges = true;
  const std::string c = pavise_host::serialise(pavise_host::ctmp_preprocess(spec(), h, g, w3, params));
  EXPECT_EQ(a, c);
  EXPECT_GT(a.size(), 1000u);
}

TEST(CtmpPreprocess, ShellWorldLatticeMetric) {
  const ShellPatch shell = make_shell();
  const pavise::GoalPredicate g = shell.predicate();
  ToyWorld world;
  world.kind = ToyWorld::Kind::kShell;
  pavise::Heuristic h;
  h.weights = {2, 2, 2, 1, 1, 1, 1};
  const CtmpParams params = params_for(g, 4.5, true);
  const CtmpResult r = pavise_host::ctmp_preprocess(spec(), h, g, world, params);
  check_bookkeeping(r);
  // (a) per component: with every state as a seed, every valid state of G_S is covered.
  std::size_t valid = 0;
  for (const LatticeState& s : params.goal_states) {
    if (!world.valid_pure(s)) continue;
    ++valid;
    EXPECT_EQ(r.region_of.count(s.key()), 1u);
  }
  EXPECT_EQ(r.stats.covered_states, valid);
  EXPECT_EQ(check_walks(r, h, g, world), r.stats.longest_chain);
  EXPECT_LE(r.stats.longest_chain, pavise_host::lattice_chain_bound(h, 4.5));
  // Statistics agree with an independent count.
  EXPECT_EQ(r.stats.goal_states, params.goal_states.size());
  EXPECT_EQ(r.stats.covered_states + r.stats.uncovered_valid, r.stats.valid_states);
  std::printf("shell: |G_S| %zu valid %zu covered %zu regions %zu longest %u components-seeded sweeps %zu floods %zu\n",
              r.stats.goal_states, valid, r.stats.covered_states, r.stats.regions, r.stats.longest_chain,
              r.stats.sweeps, r.stats.floods);
  // The shell patch's lattice graph: the seed component alone, as in (a) with one seed.
  const CtmpParams one = params_for(g, 4.5, false);
  ToyWorld w2;
  w2.kind = ToyWorld::Kind::kShell;
  const CtmpResult r1 = pavise_host::ctmp_preprocess(spec(), h, g, w2, one);
  const std::set<std::uint64_t> comp = component(g, one.seeds[0]);
  for (std::uint64_t k : comp) {
    if (w2.valid_pure(LatticeState::from_key(k))) {
      EXPECT_EQ(r1.region_of.count(k), 1u) << std::hex << k;
    }
  }
  for (const auto& [k, region] : r1.region_of) EXPECT_EQ(comp.count(k), 1u);
}

TEST(CtmpPreprocess, JointMetricTieRuleSurvivesLastBitNoise) {
  const ShellPatch shell = make_shell();
  const pavise::GoalPredicate g = shell.predicate();
  ToyWorld world;
  world.kind = ToyWorld::Kind::kShell;
  LinearJoints exact;
  const pavise::Heuristic h = pavise::joint_heuristic(exact.joint_map());
  const CtmpParams params = params_for(g, 0.25, true);
  const CtmpResult r = pavise_host::ctmp_preprocess(spec(), h, g, world, params);
  check_bookkeeping(r);
  EXPECT_GT(r.stats.marginal_ties, 0u);  // the linear map makes exact ties: the rule is exercised
  check_walks(r, h, g, world);
  // "Another platform": the same map with noise far below δ, so a different tied successor may win. Every walk
  // must still end at the attractor within the recorded (worst-branch) bound, through valid states and edges.
  LinearJoints noisy;
  noisy.noise = 1e-12;
  const pavise::Heuristic hn = pavise::joint_heuristic(noisy.joint_map());
  check_walks(r, hn, g, world);
  // The noise must actually change some choices, or this check could not fail.
  std::size_t diverged = 0;
  for (const auto& region : r.regions) {
    const LatticeState a = LatticeState::from_key(region.attractor);
    for (std::uint64_t k : region.covered) {
      pavise::GreedyChain c1, c2;
      pavise::greedy_walk(spec(), h, g, LatticeState::from_key(k), a, region.longest_chain, &c1);
      pavise::greedy_walk(spec(), hn, g, LatticeState::from_key(k), a, region.longest_chain, &c2);
      bool same = c1.size() == c2.size();
      for (std::size_t j = 0; same && j < c1.size(); ++j) same = c1[j] == c2[j];
      diverged += same ? 0 : 1;
    }
  }
  EXPECT_GT(diverged, 100u);
  std::printf("joint metric: %zu of %zu walks take another tied branch under noise\n", diverged,
              r.stats.covered_states);
  std::printf("joint metric: regions %zu covered %zu uncovered_valid %zu tie pops %zu longest %u\n", r.stats.regions,
              r.stats.covered_states, r.stats.uncovered_valid, r.stats.marginal_ties, r.stats.longest_chain);
}

TEST(CtmpPreprocess, FailedHomePlanNeverMakesAnAttractor) {
  const BoxRegion box = small_box();
  const pavise::GoalPredicate g = box.predicate();
  ToyWorld world;
  world.home_failures = true;
  pavise::Heuristic h;
  const CtmpParams params = params_for(g, 3.0, false);
  const CtmpResult r = pavise_host::ctmp_preprocess(spec(), h, g, world, params);
  check_bookkeeping(r);
  EXPECT_GT(r.bad_attractors.size(), 0u);
  for (const auto& region : r.regions) {
    EXPECT_TRUE(world.home_ok(LatticeState::from_key(region.attractor)));
    EXPECT_EQ(region.home_path.size(), 2u);
  }
  for (std::uint64_t k : r.bad_attractors) EXPECT_FALSE(world.home_ok(LatticeState::from_key(k)));
  // Every valid state is covered or a bad candidate; bad states are usually covered by a neighbour's region.
  std::size_t bad_uncovered = 0;
  for (const LatticeState& s : params.goal_states) {
    if (!world.valid_pure(s)) continue;
    if (r.region_of.count(s.key()) == 0) {
      EXPECT_TRUE(std::binary_search(r.bad_attractors.begin(), r.bad_attractors.end(), s.key()));
      ++bad_uncovered;
    }
  }
  check_walks(r, h, g, world);
  EXPECT_EQ(bad_uncovered, 0u);  // the rescue pass covered them all here
  std::printf("home failures: bad candidates %zu, of them uncovered %zu, regions %zu (rescue %zu)\n",
              r.bad_attractors.size(), bad_uncovered, r.regions.size(), r.stats.rescue_regions);
  // Without the rescue pass some bad states stay uncovered, and are reported.
  CtmpParams no_rescue = params;
  no_rescue.rescue_bad = false;
  ToyWorld w2;
  w2.home_failures = true;
  const CtmpResult r2 = pavise_host::ctmp_preprocess(spec(), h, g, w2, no_rescue);
  std::printf("  without rescue: uncovered valid %zu\n", r2.stats.uncovered_valid);
  for (std::uint64_t k : r2.uncovered_valid) {
    EXPECT_TRUE(std::binary_search(r2.bad_attractors.begin(), r2.bad_attractors.end(), k));
  }
}

TEST(CtmpPreprocess, CapGoalEnumerationMatchesBruteForce) {
  pavise::CapGoalParams params;
  params.yaw_first = 35;
  params.yaw_length = 2;
  params.pitch_min = 9;
  params.pitch_max = 9;
  params.free_min = 10;
  params.free_max = 11;
  pavise::CapGoalRegion cap;
  ASSERT_EQ(pavise::make_cap_goal_region(spec(), params, &cap), Status::kOk);
  const auto fast = pavise_host::enumerate_cap_goal_states(cap);
  // Brute force over positions x the window only (the full 7-D box is 1e9 states).
  std::vector<LatticeState> brute;
  const auto& a = spec().axis;
  for (int x = a[0].min_index; x < a[0].min_index + a[0].count; ++x)
    for (int y = a[1].min_index; y < a[1].min_index + a[1].count; ++y)
      for (int z = a[2].min_index; z < a[2].min_index + a[2].count; ++z)
        for (int yaw : {34, 35, 0, 1})
          for (int f = 9; f <= 12; ++f) {
            LatticeState s;
            s.i = {static_cast<std::int16_t>(x),   static_cast<std::int16_t>(y), static_cast<std::int16_t>(z), 0, 9,
                   static_cast<std::int16_t>(yaw), static_cast<std::int16_t>(f)};
            if (pavise::cap_goal_contains(cap, s)) brute.push_back(s);
          }
  std::sort(brute.begin(), brute.end());
  EXPECT_EQ(fast, brute);
  EXPECT_GT(fast.size(), 4u * 2500u);
}

}  // namespace

// parallel_for (generate_stages.hpp): a worker's exception ends the run with its message after the join, the one
// of the lowest failing index whatever the thread count, and every index before it ran.
TEST(ParallelFor, RethrowsTheLowestFailingIndexAfterTheJoin) {
  for (int threads : {1, 2, 3}) {
    std::vector<int> ran(1000, 0);
    try {
      pavise_host::generate::parallel_for(ran.size(), threads, [&](std::size_t k) {
        if (k == 611 || k == 907) throw std::runtime_error("proof failed at " + std::to_string(k));
        ran[k] = 1;
      });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "proof failed at 611") << threads << " threads";
    }
    for (std::size_t k = 0; k < 611; ++k) {
      if (threads == 1 || k % static_cast<std::size_t>(threads) == 611 % static_cast<std::size_t>(threads)) {
        ASSERT_EQ(ran[k], 1) << k;  // the failing thread's earlier items
      }
    }
  }
}
