// The index: regions and their stored home paths, the per-cell directory of covered window states (position code
// and region, sorted per cell) and the extra states in extra_order_key order (docs/tables.md).
#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/planner.hpp>

#include <stdexcept>

#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;

namespace {

void regions_and_paths(const CtmpResult& result, GeneratedTable* out) {
  if (result.regions.size() > pavise::kMaxTableRegions) throw std::runtime_error("too many regions for state_region");
  out->regions.resize(result.regions.size());
  for (std::size_t r = 0; r < result.regions.size(); ++r) {
    const CtmpRegion& cr = result.regions[r];
    pavise::TableRegion& tr = out->regions[r];
    tr.attractor = cr.attractor;
    tr.chain_bound = static_cast<std::uint16_t>(cr.longest_chain);
    tr.path_first = static_cast<std::uint32_t>(out->waypoints.size() / pavise::kArmJoints);
    tr.path_count = static_cast<std::uint16_t>(cr.home_path.size());
    for (const JointVector& w : cr.home_path) {
      for (int j = 0; j < pavise::kArmJoints; ++j) out->waypoints.push_back(w(j));
    }
    out->max_chain = std::max<std::uint32_t>(out->max_chain, cr.longest_chain);
    out->max_path_count = std::max<std::uint32_t>(out->max_path_count, tr.path_count);
  }
  if (out->max_chain > pavise::kMaxGreedySteps) throw std::runtime_error("a greedy chain exceeds kMaxGreedySteps");
}

// Directory cells: one per (yaw, pitch, roll of the mask, free angle) of the window.
std::uint32_t directory_cells(const pavise::CapGoalParams& goal) {
  const std::uint32_t n_roll = static_cast<std::uint32_t>(pavise::roll_mask_count(goal.roll_mask));
  return static_cast<std::uint32_t>(goal.yaw_length) * static_cast<std::uint32_t>(goal.pitch_max - goal.pitch_min + 1) *
         n_roll * static_cast<std::uint32_t>(goal.free_max - goal.free_min + 1);
}

void directory(const CtmpResult& result, const DirectSegments& direct, const std::vector<std::uint64_t>& extra_keys,
               const pavise::Table& empty_view, GeneratedTable* out) {
  std::vector<std::vector<std::pair<std::uint16_t, std::uint16_t>>> per_cell(directory_cells(out->goal));
  if (pavise::position_code_count(out->spec) > pavise::kMaxPositionCodes) {
    throw std::runtime_error("position code overflow");
  }
  for (const auto& [key, reg] : result.region_of) {
    const LatticeState s = LatticeState::from_key(key);
    const std::int32_t cell = pavise::table_cell(empty_view, s);
    if (cell < 0) {
      if (!std::binary_search(extra_keys.begin(), extra_keys.end(), key)) {
        throw std::runtime_error("a covered state lies outside the table window and is no extra goal state");
      }
      continue;  // indexed by extra_index
    }
    if (reg > pavise::kMaxTableRegions) throw std::runtime_error("region index overflow");
    per_cell[static_cast<std::size_t>(cell)].emplace_back(
        static_cast<std::uint16_t>(pavise::position_code(out->spec, s)),
        pavise::region_word(reg, direct.is_direct.at(key)));
  }
  out->cell_begin.push_back(0);
  for (auto& v : per_cell) {
    std::sort(v.begin(), v.end());
    for (const auto& [code, reg] : v) {
      out->position_code.push_back(code);
      out->state_region.push_back(reg);
    }
    out->max_cell_states = std::max<std::uint32_t>(out->max_cell_states, static_cast<std::uint32_t>(v.size()));
    out->cell_begin.push_back(static_cast<std::uint32_t>(out->position_code.size()));
  }
}

// The extra states, all of them (membership of G_S must be the preprocessing's), in extra_order_key order.
void extra_index(const CtmpResult& result, const DirectSegments& direct, const std::vector<std::uint64_t>& extra_keys,
                 const std::vector<std::uint64_t>& extra_order, const pavise::Table& empty_view, GeneratedTable* out) {
  std::vector<std::pair<std::uint64_t, std::uint16_t>> ex;
  std::map<std::uint64_t, std::uint32_t> per_pose;
  for (std::uint64_t key : extra_keys) {
    const LatticeState s = LatticeState::from_key(key);
    if (pavise::table_cell(empty_view, s) >= 0) throw std::runtime_error("an extra goal state lies in the window");
    const auto it = result.region_of.find(key);
    std::uint16_t v = pavise::kExtraNotCovered;
    if (it != result.region_of.end()) {
      if (it->second > pavise::kMaxTableRegions) throw std::runtime_error("region index overflow");
      v = pavise::region_word(it->second, direct.is_direct.at(key));
    }
    ex.emplace_back(pavise::extra_order_key(s), v);
    out->max_extra_per_pose =
        std::max(out->max_extra_per_pose, ++per_pose[pavise::extra_pose_prefix(pavise::extra_order_key(s))]);
  }
  std::sort(ex.begin(), ex.end());
  for (const auto& [k, v] : ex) {
    out->extra_key.push_back(k);
    out->extra_region.push_back(v);
  }
  if (out->extra_key != extra_order) throw std::runtime_error("extra goal state order");
}

}  // namespace

void build_index(const CtmpResult& result, const DirectSegments& direct, const std::vector<std::uint64_t>& extra_keys,
                 const std::vector<std::uint64_t>& extra_order, GeneratedTable* out) {
  regions_and_paths(result, out);
  const pavise::Table empty_view = out->view();  // only the directory geometry is used from this view
  directory(result, direct, extra_keys, empty_view, out);
  extra_index(result, direct, extra_keys, extra_order, empty_view, out);
}

}  // namespace generate
}  // namespace pavise_host
