// End-to-end re-verification through the runtime's own code. For every covered state: the runtime lookup returns
// its region (and its direct-segment flag), the runtime greedy walk reaches the region's attractor within the
// region's bound, and every state and edge on the walk is valid (asked afresh of the oracle: FCL, not the
// preprocessing's memo). The walk is the plan the runtime will execute.
#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/planner.hpp>
#include <pavise/status.hpp>

#include <stdexcept>
#include <string>

#include "generate_stages.hpp"
#include "table_serialise.hpp"

namespace pavise_host {
namespace generate {

using pavise::LatticeState;
using pavise::Status;

namespace {

// Empty when the covered state `key` (region `region`) passes, else why not.
std::string verify_state(const pavise::Table& view, const pavise::Heuristic& h, const pavise::TableGoal& goal,
                         const DirectSegments& direct, RobotOracle& oracle, std::uint64_t key, std::uint32_t region) {
  const LatticeState s = LatticeState::from_key(key);
  std::uint32_t reg = 0;
  bool direct_flag = false;
  if (pavise::table_lookup(view, s, &reg, &direct_flag) != Status::kOk || reg != region ||
      direct_flag != direct.is_direct.at(key)) {
    return "lookup";
  }
  pavise::GreedyChain chain;
  const pavise::TableRegion& tr = view.regions[reg];
  const Status st = pavise::greedy_walk(view.spec, h, goal.predicate(), s, LatticeState::from_key(tr.attractor),
                                        tr.chain_bound, &chain);
  if (st != Status::kOk) return std::string("walk ") + pavise::status_name(st);
  std::string why;
  for (std::size_t i = 0; i < chain.size() && why.empty(); ++i) {
    if (!oracle.valid(chain[i])) why = "invalid state on walk";
    if (i + 1 < chain.size() && !oracle.edge_ok(chain[i], chain[i + 1])) why = "invalid edge on walk";
  }
  return why;
}

}  // namespace

std::size_t reverify(const GeneratorConfig& c, const GeneratedTable& out, const CtmpResult& result,
                     const DirectSegments& direct, RobotOracle& oracle, bool show_progress) {
  pavise::Table view = out.view();
  if (pavise::validate_table(view) != Status::kOk) throw std::runtime_error("the emitted table fails validate_table");
  // The stored CRC (zlib's, as emitted) must be the one the runtime's start-up check computes.
  view.data_crc32 = table_data_crc32(view);
  std::uint32_t runtime_crc = 0;
  if (pavise::check_table_integrity(view, &runtime_crc) != Status::kOk) {
    throw std::runtime_error("the runtime's table CRC differs from zlib's: " + std::to_string(runtime_crc) + " vs " +
                             std::to_string(view.data_crc32));
  }
  pavise::TableGoal runtime_region;
  if (pavise::table_goal(view, &runtime_region) != Status::kOk) throw std::runtime_error("table goal region");
  const pavise::Heuristic runtime_h = pavise::table_heuristic(view);
  const std::vector<std::pair<std::uint64_t, std::uint32_t>> covered(result.region_of.begin(), result.region_of.end());
  std::atomic<std::size_t> failures{0};
  std::mutex first_failure_mutex;
  std::string first_failure;
  ProgressBar verify_bar("verify " + c.name, covered.size(), show_progress);
  SharedProgress verify_progress(verify_bar, 4096);
  parallel_for(covered.size(), c.threads, [&](std::size_t k) {
    const std::string why =
        verify_state(view, runtime_h, runtime_region, direct, oracle, covered[k].first, covered[k].second);
    if (!why.empty() && failures.fetch_add(1) == 0) {
      std::lock_guard<std::mutex> lock(first_failure_mutex);
      first_failure = why + " at key " + std::to_string(covered[k].first);
    }
    verify_progress.tick();
  });
  verify_bar.finish();
  if (failures.load() != 0) {
    throw std::runtime_error("re-verification failed for " + std::to_string(failures.load()) +
                             " covered states; first: " + first_failure);
  }
  return covered.size();
}

}  // namespace generate
}  // namespace pavise_host
