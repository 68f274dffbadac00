#pragma once
// The JSON form of a plan (docs/planner.md): what `pavise plan` prints and `pavise simulate --export` stores.
#include <nlohmann/json.hpp>
#include <pavise/planner.hpp>

namespace pavise_host {

//! Time between the samples of the trajectory printed in `samples` [s].
inline constexpr double kJsonSampleStep = 0.01;

//! One plan as JSON: status, landing {t, p, v}, goal {q, pose, state}, waypoints, times, execution_time, margin,
//! samples (the trajectory every kJsonSampleStep and at its end: {t, q, qd}), plan_us (the caller's measured
//! planning time [us]) and the work counters.
nlohmann::json plan_to_json(const pavise::Plan& plan, const pavise::Table& table, double plan_us);

//! One replan as JSON: the fields of plan_to_json (waypoints: the start and the goal; times: 0 and the transition's
//! duration; samples: the transition from its start, t = 0 at the splice), plus start {q, qd}, splice_time and the
//! replan's work counters. plan_us is the caller's measured time of the replan call [us].
nlohmann::json replan_to_json(const pavise::Replan& replan, const pavise::Table& table, double plan_us);

}  // namespace pavise_host
