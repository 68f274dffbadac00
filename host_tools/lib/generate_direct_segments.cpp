// Direct home paths: for every covered state, is the straight segment home -> its configuration (continuous joints
// the short way, exactly as the planner builds it) collision free at the 1 cm bound? Then the plan may be that one
// segment. A pure function of the state, computed in parallel into per-state slots.
#include <pavise/robot.hpp>

#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;
using pavise::Status;

DirectSegments direct_segments(const GeneratorConfig& c, const GeneratedTable& out, const CollisionWorld& world,
                               const CtmpResult& result, bool show_progress) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> covered_list(result.region_of.begin(), result.region_of.end());
  std::vector<std::uint8_t> direct(covered_list.size(), 0);
  {
    ProgressBar direct_bar("direct " + c.name, covered_list.size(), show_progress);
    SharedProgress progress(direct_bar, 4096);
    parallel_for(covered_list.size(), c.threads, [&](std::size_t k) {
      JointVector q;
      if (arm_state_joints(out.spec, left_arm(c), LatticeState::from_key(covered_list[k].first), &q) == Status::kOk &&
          world.check_segment(out.home_q, pavise::robot::unwrap_toward(out.home_q, q), false).valid) {
        direct[k] = 1;
      }
      progress.tick();
    });
  }
  DirectSegments d;
  for (std::size_t k = 0; k < covered_list.size(); ++k) {
    d.is_direct.emplace(covered_list[k].first, direct[k] != 0);
    d.count += direct[k];
  }
  return d;
}

}  // namespace generate
}  // namespace pavise_host
