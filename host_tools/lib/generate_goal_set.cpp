// Goal set: the lattice (optionally narrowed to a patch of the surface), the cap window, the heuristic, the window's
// validity, G_S = window + extra goal states, and the proof that its membership is platform independent.
#include <pavise/ctmp/lattice.hpp>
#include <pavise/planner.hpp>

#include <cmath>
#include <stdexcept>

#include "ctmp_preprocess.hpp"
#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::LatticeState;
using pavise::Status;

namespace {

int yaw_index(int deg) { return ((deg / 10) % 36 + 36) % 36; }
int pitch_index(int deg) { return (deg + 90) / 10; }

// The spec's own ranges narrowed to the patch, so that the runtime's greedy step sees exactly the states the
// generator saw.
void narrow_to_patch(const std::vector<double>& patch, pavise::LatticeSpec* spec) {
  if (patch.empty()) return;
  if (patch.size() != 6) throw std::runtime_error("patch needs x0, x1, y0, y1, z0, z1");
  for (int a = 0; a < 3; ++a) {
    pavise::LatticeAxis& ax = spec->axis[static_cast<std::size_t>(a)];
    const int lo = static_cast<int>(std::ceil(patch[2 * a] / ax.res - 0.5));
    const int hi = static_cast<int>(std::floor(patch[2 * a + 1] / ax.res - 0.5));
    const int new_min = std::max(lo, ax.min_index), new_max = std::min(hi, ax.min_index + ax.count - 1);
    if (new_max < new_min) throw std::runtime_error("patch selects no cells");
    ax.min_index = new_min;
    ax.count = new_max - new_min + 1;
  }
}

}  // namespace

pavise::CapGoalRegion make_goal_window(const GeneratorConfig& c, GeneratedTable* out) {
  out->spec = pavise::paper_lattice_spec();
  narrow_to_patch(c.patch, &out->spec);
  if (c.yaw_max_deg < c.yaw_min_deg || c.pitch_max_deg < c.pitch_min_deg || c.yaw_min_deg % 10 != 0 ||
      c.yaw_max_deg % 10 != 0 || c.pitch_min_deg % 10 != 0 || c.pitch_max_deg % 10 != 0) {
    throw std::runtime_error("yaw_deg / pitch_deg must be ordered multiples of 10");
  }
  pavise::CapGoalParams& goal = out->goal;
  goal = pavise::CapGoalParams{};
  goal.shell = c.shell;
  goal.angle_margin = c.angle_margin;
  goal.yaw_first = yaw_index(c.yaw_min_deg);
  goal.yaw_length = (c.yaw_max_deg - c.yaw_min_deg) / 10 + 1;
  goal.pitch_min = pitch_index(c.pitch_min_deg);
  goal.pitch_max = pitch_index(c.pitch_max_deg);
  goal.roll_mask = 0;
  for (int r : c.roll_indices) {
    if (r < 0 || r >= 36) throw std::runtime_error("roll index out of range");
    goal.roll_mask |= std::uint64_t{1} << r;
  }
  goal.free_min = c.free_min;
  goal.free_max = c.free_max;
  pavise::CapGoalRegion region;
  if (pavise::make_cap_goal_region(out->spec, goal, &region) != Status::kOk) {
    throw std::runtime_error("malformed goal region parameters");
  }
  return region;
}

pavise::Heuristic make_heuristic(const GeneratorConfig& c, const pavise::LatticeSpec& spec) {
  pavise::Heuristic h;
  if (c.metric == "lattice") {
    h.metric = pavise::Metric::kLattice;
    h.weights = c.weights;
    h.tie_tolerance = c.tie_tolerance;
  } else if (c.metric == "joint") {
    // The paper's heuristic: the Euclidean distance of the two states' configurations by the runtime IK rule, the
    // same function the runtime's table_heuristic() uses. Greedy choices within tie_tolerance of each other count
    // as ties: every tied successor must lead to verified states (ctmp.md), so no choice hinges on last bits.
    if (!(c.tie_tolerance > 0.0)) throw std::runtime_error("metric \"joint\" needs tie_tolerance > 0 (e.g. 1e-9)");
    h = pavise::joint_heuristic(pavise::ik_joint_map_of(spec));
    h.tie_tolerance = c.tie_tolerance;
  } else {
    throw std::runtime_error("metric must be \"lattice\" or \"joint\"");
  }
  return h;
}

bool WindowStates::valid_member(const LatticeState& s) const {
  const auto it = std::lower_bound(keys.begin(), keys.end(), s.key());
  return it != keys.end() && *it == s.key() && valid[static_cast<std::size_t>(it - keys.begin())] != 0;
}

WindowStates window_validity(const pavise::CapGoalRegion& region, RobotOracle& oracle, const std::string& name,
                             bool show_progress) {
  WindowStates w;
  w.states = enumerate_cap_goal_states(region);  // key order
  w.keys.resize(w.states.size());
  for (std::size_t k = 0; k < w.states.size(); ++k) w.keys[k] = w.states[k].key();
  w.valid.assign(w.states.size(), 0);
  ProgressBar valid_bar("validity " + name, w.states.size(), show_progress);
  SharedProgress progress(valid_bar, 4096);
  parallel_for(w.states.size(), oracle.threads(), [&](std::size_t k) {
    w.valid[k] = oracle.valid(w.states[k]) ? 1 : 0;
    progress.tick();
  });
  valid_bar.finish();
  return w;
}

std::vector<LatticeState> goal_set(const WindowStates& window, const std::vector<std::uint64_t>& extra_keys) {
  std::vector<LatticeState> goal_states = window.states;
  for (std::uint64_t k : extra_keys) goal_states.push_back(LatticeState::from_key(k));
  std::sort(goal_states.begin(), goal_states.end());
  return goal_states;
}

std::size_t prove_membership_margins(const pavise::LatticeSpec& spec, const pavise::CapGoalRegion& region,
                                     const std::vector<LatticeState>& goal_states) {
  // E membership is an exact key comparison; the window's is two floating-point tests of the position.
  constexpr double kMembershipMargin = 1e-9;  // [m]
  std::size_t margin_checks = 0;
  for (const LatticeState& s : goal_states) {
    for (int p = -1; p < pavise::kNumPrimitives; ++p) {
      LatticeState t = s;
      if (p >= 0 && !pavise::apply_primitive(spec, s, p, &t)) continue;
      if (p >= 6) break;  // angle steps do not move the position, the only input of the two tests
      ++margin_checks;
      if (!(pavise::cap_goal_margin(region, t) > kMembershipMargin)) {
        throw std::runtime_error("a goal-region membership decision lies within 1e-9 m of its threshold");
      }
    }
  }
  return margin_checks;
}

}  // namespace generate
}  // namespace pavise_host
