// Direct goal states (docs/tables.md, "Direct goal states"): the table's goal window widened in free angle, each
// new state kept when it is reachable (the runtime IK rule, collision free in the table's world) and its straight
// segment home -> state (continuous joints the short way, as the planner builds it) verifies at the generator's
// 1 cm bound. Pure functions of the state, computed in parallel into per-state slots; the encoding is then built
// in key order, so the output does not depend on the thread count.
#include <pavise/direct_goals.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ctmp_preprocess.hpp"
#include "generate_stages.hpp"
#include "table_serialise.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;
using pavise::Status;

namespace {

//! Unit of the offset bounds [s]: 10 ms, so a byte spans 2.54 s, beyond the longest flight of the protocol (2.4 s).
constexpr double kOffsetBoundQuantum = 0.01;

// The limits the offset bounds are computed with: the right arm's of the table's profile (the table's frame is the
// right arm's; the planner scales them for faster limits, e.g. the left arm's MoveIt wrist roll).
pavise::JointLimits offset_limits(const GeneratorConfig& c) {
  pavise::LimitProfile profile{};
  pavise::JointLimits right;
  if (pavise::limit_profile_from_name(c.limit_profile.c_str(), &profile) != Status::kOk ||
      pavise::limit_profile_limits(profile, pavise::Arm::kRight, &right) != Status::kOk) {
    throw std::runtime_error("direct goal states: offset bounds need a named limit profile, not " + c.limit_profile);
  }
  return right;
}

// Offset bounds: per (group, listed position), the least segment_time_bound from home over the pose's states of the
// wider window that the planner plans as one direct segment (Planner::lookup's rule: a direct goal state, or a
// table state, window or extra, whose direct segment the table verified), in quanta rounded down.
std::size_t offset_bounds(const GeneratorConfig& c, const pavise::CapGoalRegion& region, const pavise::Table& table,
                          const pavise::DirectGoals& dg, bool show_progress, GeneratedTable* out) {
  const pavise::JointLimits bound_limits = offset_limits(c);
  out->direct_offset_quantum = kOffsetBoundQuantum;
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    out->direct_offset_velocity[static_cast<std::size_t>(j)] = bound_limits.max_velocity(j);
    out->direct_offset_acceleration[static_cast<std::size_t>(j)] = bound_limits.max_acceleration(j);
  }
  const std::vector<LatticeState> all = enumerate_cap_goal_states(region);
  std::vector<double> t(all.size(), INFINITY);
  std::vector<std::int64_t> entry(all.size(), -1);
  {
    ProgressBar bar("offset bounds " + c.name, all.size(), show_progress);
    SharedProgress progress(bar, 4096);
    parallel_for(all.size(), c.threads, [&](std::size_t k) {
      progress.tick();
      const LatticeState& s = all[k];
      const std::int32_t at = pavise::direct_position_index(dg, pavise::position_code(table.spec, s));
      const std::int32_t group = pavise::direct_goal_group(table, s);
      if (at < 0 || group < 0) return;
      std::uint32_t r = 0;
      bool d = false;
      if (!pavise::direct_goal_covered(table, dg, s) && !(pavise::table_lookup(table, s, &r, &d) == Status::kOk && d)) {
        return;
      }
      JointVector q;
      if (pavise::state_joints(table.spec, s, &q) != Status::kOk)
        throw std::runtime_error("offset bounds: a direct state without IK");
      t[k] = pavise::segment_time_bound(out->home_q, pavise::robot::unwrap_toward(out->home_q, q), bound_limits);
      entry[k] = static_cast<std::int64_t>(group) * dg.position_count + at;
    });
    bar.finish();
  }
  const pavise::TableGoalRegion& g = table.goal;
  const std::size_t groups = static_cast<std::size_t>(g.yaw_length) *
                             static_cast<std::size_t>(g.pitch_max - g.pitch_min + 1) *
                             static_cast<std::size_t>(pavise::roll_mask_count(g.roll_mask));
  std::vector<double> least(groups * dg.position_count, INFINITY);
  for (std::size_t k = 0; k < all.size(); ++k) {  // in state order: the same minimum for any thread count
    if (entry[k] < 0) continue;
    double& e = least.at(static_cast<std::size_t>(entry[k]));
    e = std::min(e, t[k]);
  }
  out->direct_offset_bound.assign(least.size(), pavise::kNoOffsetBound);
  std::size_t pairs = 0;
  for (std::size_t e = 0; e < least.size(); ++e) {
    if (!std::isfinite(least[e])) continue;
    // Rounded down, and capped one below the "none" marker: still a lower bound.
    const double units = std::floor(least[e] / kOffsetBoundQuantum);
    out->direct_offset_bound[e] =
        static_cast<std::uint8_t>(std::min(units, static_cast<double>(pavise::kNoOffsetBound - 1)));
    ++pairs;
  }
  return pairs;
}

}  // namespace

DirectGoalFacts direct_goal_states(const GeneratorConfig& c, const CollisionWorld& world, RobotOracle& oracle,
                                   bool show_progress, GeneratedTable* out) {
  DirectGoalFacts facts;
  const pavise::Table view = out->view();
  // The wider window's goal region: the table's, free angles widened.
  pavise::CapGoalParams wide = out->goal;
  wide.free_min = c.direct_free_min;
  wide.free_max = c.direct_free_max;
  pavise::CapGoalRegion region;
  if (pavise::make_cap_goal_region(out->spec, wide, &region) != Status::kOk)
    throw std::runtime_error("direct_free_indices: not a goal region of this lattice");
  std::vector<LatticeState> states;
  for (const LatticeState& s : enumerate_cap_goal_states(region)) {
    const int fa = s.i[pavise::kAxisFree];
    if (fa < c.free_min || fa > c.free_max) states.push_back(s);
  }
  facts.goal_states = states.size();
  std::vector<std::uint8_t> valid(states.size(), 0), direct(states.size(), 0);
  {
    ProgressBar bar("direct goals " + c.name, states.size(), show_progress);
    SharedProgress progress(bar, 4096);
    parallel_for(states.size(), c.threads, [&](std::size_t k) {
      JointVector q;
      if (oracle.valid(states[k]) && arm_state_joints(out->spec, false, states[k], &q) == Status::kOk) {
        valid[k] = 1;
        if (world.check_segment(out->home_q, pavise::robot::unwrap_toward(out->home_q, q), false).valid) direct[k] = 1;
      }
      progress.tick();
    });
    bar.finish();
  }
  // The shared position list: every position some direct goal state uses, ascending.
  std::vector<std::uint16_t>& codes = out->direct_position;
  codes.clear();
  for (std::size_t k = 0; k < states.size(); ++k) {
    facts.valid += valid[k];
    facts.verified += direct[k];
    if (direct[k]) codes.push_back(static_cast<std::uint16_t>(pavise::position_code(out->spec, states[k])));
  }
  std::sort(codes.begin(), codes.end());
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  if (codes.size() > pavise::kMaxDirectPositions) throw std::runtime_error("direct goal states: too many positions");
  // The bitsets, in the runtime's (group, slot) order.
  pavise::DirectGoals shape{};
  shape.free_min = c.direct_free_min;
  shape.free_max = c.direct_free_max;
  const pavise::TableGoalRegion& g = view.goal;
  const std::size_t groups = static_cast<std::size_t>(g.yaw_length) *
                             static_cast<std::size_t>(g.pitch_max - g.pitch_min + 1) *
                             static_cast<std::size_t>(pavise::roll_mask_count(g.roll_mask));
  const std::size_t slots =
      static_cast<std::size_t>((c.direct_free_max - c.direct_free_min + 1) - (g.free_max - g.free_min + 1));
  const std::size_t stride = (codes.size() + 7) / 8;
  out->direct_bits.assign(groups * slots * stride, 0);
  out->direct_states = 0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (!direct[k]) continue;
    LatticeState s = states[k];
    const int fa = s.i[pavise::kAxisFree];
    s.i[pavise::kAxisFree] = static_cast<std::int16_t>(g.free_min);  // the group's cell at the window's first angle
    const std::int32_t cell = pavise::table_cell(view, s);
    const std::int32_t n_free = g.free_max - g.free_min + 1;
    const std::int32_t slot = pavise::direct_goal_slot(view, shape, fa);
    if (cell < 0 || slot < 0) throw std::runtime_error("direct goal state outside the table's orientation window");
    const std::size_t group = static_cast<std::size_t>(cell / n_free);
    const std::uint16_t code = static_cast<std::uint16_t>(pavise::position_code(out->spec, states[k]));
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(codes.begin(), codes.end(), code) - codes.begin());
    out->direct_bits[(group * slots + static_cast<std::size_t>(slot)) * stride + i / 8] |=
        static_cast<std::uint8_t>(1u << (i % 8));
    ++out->direct_states;
  }
  // Every enumerated state through the runtime's lookup: direct goal states found, the others not.
  pavise::Table table = view;
  table.data_crc32 = table_data_crc32(view);
  out->direct_offset_bound.clear();
  const pavise::DirectGoals dg = out->direct_view(table);
  if (pavise::validate_direct_goals(table, dg) != Status::kOk)
    throw std::runtime_error("the direct goal states fail validate_direct_goals");
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (pavise::direct_goal_covered(table, dg, states[k]) != (direct[k] != 0))
      throw std::runtime_error("the runtime's direct goal lookup disagrees with the generator for a state");
    ++facts.reverified;
  }
  facts.offset_pairs = offset_bounds(c, region, table, dg, show_progress, out);
  if (pavise::validate_direct_goals(table, out->direct_view(table)) != Status::kOk)
    throw std::runtime_error("the direct goal states with offset bounds fail validate_direct_goals");
  return facts;
}

}  // namespace generate

pavise::DirectGoals GeneratedTable::direct_view(const pavise::Table& table) const {
  pavise::DirectGoals d{};
  d.schema_version = pavise::kDirectGoalsSchemaVersion;
  d.table_name = config.name.c_str();
  d.table_crc32 = table.data_crc32;
  d.free_min = config.direct_free_min;
  d.free_max = config.direct_free_max;
  d.position_code = direct_position.data();
  d.position_count = static_cast<std::uint32_t>(direct_position.size());
  d.bits = direct_bits.data();
  d.bit_bytes = static_cast<std::uint32_t>(direct_bits.size());
  d.state_count = direct_states;
  d.offset_bound = direct_offset_bound.empty() ? nullptr : direct_offset_bound.data();
  d.offset_bound_count = static_cast<std::uint32_t>(direct_offset_bound.size());
  d.offset_bound_quantum = direct_offset_quantum;
  for (int j = 0; j < pavise::kOffsetBoundJoints; ++j) {
    d.offset_max_velocity[j] = direct_offset_velocity[static_cast<std::size_t>(j)];
    d.offset_max_acceleration[j] = direct_offset_acceleration[static_cast<std::size_t>(j)];
  }
  d.data_crc32 = direct_goals_data_crc32(d);
  return d;
}

}  // namespace pavise_host
