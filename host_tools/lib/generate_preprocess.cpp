// Preprocessing: CTMP over G_S (ctmp_preprocess.hpp) with the robot oracle, the validity of the window prefetched.
#include <utility>

#include "generate_stages.hpp"
#include "hash.hpp"

namespace pavise_host {
namespace generate {

using pavise::LatticeState;

namespace {

// The bar counts covered states.
void on_progress(void* bar, std::size_t /*regions*/, std::size_t covered) {
  static_cast<ProgressBar*>(bar)->update(covered);
}

}  // namespace

CtmpResult preprocess(const GeneratorConfig& c, const pavise::LatticeSpec& spec, const pavise::Heuristic& h,
                      const pavise::TableGoal& goal, RobotOracle& oracle, const WindowStates& window,
                      const std::vector<std::uint64_t>& extra_keys, const std::vector<LatticeState>& goal_states,
                      bool show_progress) {
  CtmpParams params;
  params.r_max = c.r_max;
  params.goal_states = goal_states;
  params.prefetch_validity = true;
  params.batch_edges = true;
  // Component seeds: the window in a seeded random order (Fisher-Yates over SplitMix64), then E in key order.
  params.seeds = window.states;
  std::uint64_t rng = c.seed;
  for (std::size_t k = params.seeds.size(); k > 1; --k) {
    std::swap(params.seeds[k - 1], params.seeds[splitmix64(rng) % k]);
  }
  for (std::uint64_t k : extra_keys) params.seeds.push_back(LatticeState::from_key(k));
  ProgressBar bar("generate " + c.name, goal_states.size(), show_progress);
  params.progress = &on_progress;
  params.progress_context = &bar;
  CtmpResult result = ctmp_preprocess(spec, h, goal.predicate(), oracle, params);
  bar.set_total(result.stats.covered_states);
  bar.finish();
  return result;
}

}  // namespace generate
}  // namespace pavise_host
