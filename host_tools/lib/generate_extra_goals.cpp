// Extra goal states E. For every (surface cell, direction) pair whose planner candidates in the window are all
// invalid: the valid lattice state nearest the window among the same candidate orientations (free angles
// free_min - d and free_max + d for d = 1, 2, ..., orientations in the planner's order, rolls of the mask
// ascending), unless an extra state chosen for an earlier pair is already among this pair's candidates. At most
// kMaxExtraPerPose per (cell, yaw, pitch). Deterministic: pairs in index order; the parallel pass only lists each
// pair's options.
#include <pavise/planner.hpp>

#include <set>
#include <stdexcept>

#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::LatticeState;

namespace {

struct PairOptions {
  bool needs = false;
  std::vector<std::array<std::int16_t, 2>> orientations;  // (yaw, pitch) in candidate order
  std::vector<LatticeState> options;                      // valid extra states, nearest first
};
constexpr std::size_t kOptionsPerPair = 4;  // kMaxExtraPerPose + 1: enough when every earlier pose is full

// The candidates of one pair: none valid in the window? Then its orientations and the valid states outside the
// free-angle window, nearest first.
PairOptions pair_options(const GeneratorConfig& c, const GeneratedTable& out, const pavise::Table& geometry,
                         const pavise::CapGoalRegion& region, const WindowStates& window, RobotOracle& oracle,
                         const CoverageCell& pair) {
  PairOptions po;
  const pavise::LatticeAxis& fa_axis = out.spec.axis[pavise::kAxisFree];
  const pavise::LandingPrediction l = pair_landing(out.spec, pair);
  LatticeState cand[pavise::kMaxCandidates];
  const std::size_t n = pavise::goal_candidates(geometry, l, cand, pavise::kMaxCandidates);
  if (n == 0 || !pavise::cap_goal_contains(region, cand[0])) return po;  // outside the window or the shell
  for (std::size_t i = 0; i < n; ++i) {
    if (window.valid_member(cand[i])) return po;
    const std::array<std::int16_t, 2> o{cand[i].i[pavise::kAxisYaw], cand[i].i[pavise::kAxisPitch]};
    if (std::find(po.orientations.begin(), po.orientations.end(), o) == po.orientations.end()) {
      po.orientations.push_back(o);
    }
  }
  po.needs = true;
  for (int d = 1; d < fa_axis.count && po.options.size() < kOptionsPerPair; ++d) {
    for (const auto& o : po.orientations) {
      for (int f : {c.free_min - d, c.free_max + d}) {
        if (f < 0 || f >= fa_axis.count) continue;
        for (int r = 0; r < 36 && po.options.size() < kOptionsPerPair; ++r) {
          if (((out.goal.roll_mask >> r) & 1u) == 0) continue;
          LatticeState s = cand[0];
          s.i[pavise::kAxisYaw] = o[0];
          s.i[pavise::kAxisPitch] = o[1];
          s.i[pavise::kAxisRoll] = static_cast<std::int16_t>(r);
          s.i[pavise::kAxisFree] = static_cast<std::int16_t>(f);
          if (oracle.valid(s)) po.options.push_back(s);
        }
      }
    }
  }
  return po;
}

// The sequential choice over the pairs in index order.
void choose(const GeneratorConfig& c, const std::vector<CoverageCell>& pairs, const std::vector<PairOptions>& opt,
            ExtraGoals* e) {
  std::map<std::uint64_t, std::uint32_t> per_pose;  // extra_pose_prefix -> extra states there
  std::set<std::uint64_t> chosen;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const PairOptions& po = opt[k];
    if (!po.needs) continue;
    ++e->pairs_needing;
    bool shared = false;
    for (const auto& o : po.orientations) {
      LatticeState s;
      s.i = {static_cast<std::int16_t>(pairs[k].ix),
             static_cast<std::int16_t>(pairs[k].iy),
             static_cast<std::int16_t>(pairs[k].iz),
             0,
             o[1],
             o[0],
             0};
      if (per_pose.count(pavise::extra_pose_prefix(pavise::extra_order_key(s))) != 0) shared = true;
    }
    if (shared) {
      ++e->pairs_shared;
      continue;
    }
    bool added = false;
    for (const LatticeState& s : po.options) {
      std::uint32_t& n = per_pose[pavise::extra_pose_prefix(pavise::extra_order_key(s))];
      if (n >= pavise::kMaxExtraPerPose) continue;
      ++n;
      chosen.insert(s.key());
      const int fi = s.i[pavise::kAxisFree];
      e->distance_hist[fi < c.free_min ? c.free_min - fi : fi - c.free_max]++;
      added = true;
      break;
    }
    if (!added) ++e->pairs_unrescued;
  }
  e->keys.assign(chosen.begin(), chosen.end());
}

}  // namespace

ExtraGoals choose_extra_goals(const GeneratorConfig& c, const GeneratedTable& out, const pavise::CapGoalRegion& region,
                              const WindowStates& window, RobotOracle& oracle) {
  ExtraGoals e;
  if (!c.extra_goal_states) return e;
  const pavise::Table geometry = out.view();  // spec and window only: the candidates' geometry
  const std::vector<CoverageCell> pairs = coverage_pairs(surface_cells(out.goal, out.spec));
  std::vector<PairOptions> opt(pairs.size());
  parallel_for(pairs.size(), c.threads,
               [&](std::size_t k) { opt[k] = pair_options(c, out, geometry, region, window, oracle, pairs[k]); });
  choose(c, pairs, opt, &e);
  return e;
}

std::vector<std::uint64_t> extra_order_keys(const std::vector<std::uint64_t>& extra_keys) {
  std::vector<std::uint64_t> extra_order;
  for (std::uint64_t k : extra_keys) extra_order.push_back(pavise::extra_order_key(LatticeState::from_key(k)));
  std::sort(extra_order.begin(), extra_order.end());
  if (extra_order.size() > pavise::kMaxExtraStates) throw std::runtime_error("too many extra goal states");
  return extra_order;
}

}  // namespace generate
}  // namespace pavise_host
