#include "home_planner_hook.hpp"

#include <stdexcept>

#include "home_planner.hpp"

namespace pavise_host {

HomePlannerHook make_home_planner(std::uint64_t seed, std::uint32_t max_iterations) {
  return [seed, max_iterations](const CollisionWorld& world, const pavise::JointVector& start,
                                const pavise::JointVector& goal, std::vector<pavise::JointVector>* waypoints) {
    PlannerOptions opt;
    opt.seed = static_cast<std::uint32_t>(seed);
    opt.max_iterations = max_iterations;
    // The generator hands over a goal already unwrapped toward home (the runtime's rule): keep it bit-exact.
    opt.unwrap_continuous = false;
    const HomePath path = plan_joint_path(world, start, goal, opt);
    // A wall-clock cap must never decide table content: hitting it aborts the generation instead.
    if (path.status == HomePathStatus::kTimeCap) throw std::runtime_error("home planner hit its wall-clock cap");
    if (!path.ok()) return false;
    waypoints->assign(path.waypoints.begin(), path.waypoints.end());
    return true;
  };
}

}  // namespace pavise_host
