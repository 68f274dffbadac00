#pragma once
// The JSON form of a plan (docs/planner.md): what `pavise plan` prints and `pavise simulate --export` stores.
#include <pavise/planner.hpp>

#include <nlohmann/json.hpp>

namespace pavise_host {

//! One plan as JSON: status, landing {t, p, v}, goal {q, pose, state}, waypoints, times, execution_time, margin,
//! plan_us (the caller's measured planning time [us]) and the work counters.
nlohmann::json plan_to_json(const pavise::Plan& plan, const pavise::Table& table, double plan_us);

}  // namespace pavise_host
