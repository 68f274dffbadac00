#pragma once
// How the generator plans a home path when the straight segment collides: a callable, so that the generator does
// not depend on which conventional planner fills it (OMPL RRTConnect, see home_planner.hpp).
#include <cstdint>
#include <functional>
#include <pavise/types.hpp>
#include <vector>

namespace pavise_host {

class CollisionWorld;

//! Plans start -> goal in the collision world. On success, waypoints holds start first and goal last, every
//! segment collision free at the world's motion-check resolution. Must be deterministic for its inputs.
using HomePlannerHook =
    std::function<bool(const CollisionWorld& world, const pavise::JointVector& start, const pavise::JointVector& goal,
                       std::vector<pavise::JointVector>* waypoints)>;

//! The conventional planner the generator uses (OMPL RRTConnect with shortcutting, iteration-bounded, seeded).
HomePlannerHook make_home_planner(std::uint64_t seed, std::uint32_t max_iterations);

}  // namespace pavise_host
