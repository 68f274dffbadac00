#include "plan_json.hpp"

#include <cmath>
#include <pavise/retiming.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>

#include "json_out.hpp"

namespace pavise_host {
namespace {

// {t, q, qd} every kJsonSampleStep from 0 and at the end (t = k * step, not accumulated).
template <typename Trajectory>
nlohmann::json samples_json(const Trajectory& tr, double duration) {
  nlohmann::json out = nlohmann::json::array();
  const std::size_t steps = static_cast<std::size_t>(std::floor(duration / kJsonSampleStep));
  for (std::size_t k = 0; k <= steps + 1; ++k) {
    double t = static_cast<double>(k) * kJsonSampleStep;
    if (k == steps + 1) {
      if (!(duration > static_cast<double>(steps) * kJsonSampleStep)) break;  // the end was sample `steps`
      t = duration;
    }
    pavise::TrajectorySample s;
    if (pavise::sample(tr, t, &s) != pavise::Status::kOk) break;
    out.push_back({{"t", t}, {"q", to_json_array(s.position)}, {"qd", to_json_array(s.velocity)}});
  }
  return out;
}

void landing_json(const pavise::LandingPrediction& l, nlohmann::json& j) {
  if (l.has_landing) {
    j["landing"] = {
        {"t", l.time}, {"p", to_json_array(l.point)}, {"v", to_json_array(l.velocity)}, {"on_cap", l.on_cap}};
  } else {
    j["landing"] = nullptr;
  }
}

}  // namespace

nlohmann::json plan_to_json(const pavise::Plan& p, const pavise::Table& table, double plan_us) {
  nlohmann::json j;
  j["status"] = pavise::status_name(p.status);
  j["message"] = pavise::to_string(p.status);
  j["table"] = table.name;
  landing_json(p.landing, j);
  j["arm"] = p.has_plan ? nlohmann::json(pavise::arm_name(p.arm)) : nlohmann::json(nullptr);
  if (p.has_plan) {
    const pavise::Vec3 n = p.goal_pose.rotation.col(0);
    nlohmann::json state = nlohmann::json::array();
    for (int k = 0; k < pavise::kLatticeDims; ++k) state.push_back(p.goal_state.i[static_cast<std::size_t>(k)]);
    j["goal"] = {{"q", to_json_array(p.goal_joints)},
                 {"pose", {{"p", to_json_array(p.goal_pose.position)}, {"normal", to_json_array(n)}}},
                 {"state", state},
                 {"region", p.region},
                 {"candidate", p.candidate}};
    nlohmann::json w = nlohmann::json::array(), t = nlohmann::json::array(), chain = nlohmann::json::array();
    const pavise::Trajectory& tr = p.trajectory;
    for (std::size_t k = 0; k < tr.waypoints.size(); ++k) {
      w.push_back(to_json_array(tr.waypoints[k]));
      // The time the motion is closest to waypoint k: the corner of a blend, the rest instant of a stop.
      t.push_back(tr.corner[k] == pavise::Corner::kBlend ? tr.arrival[k] : tr.arrival[k] + tr.blend_in[k] / 2.0);
    }
    for (const pavise::LatticeState& s : p.chain) chain.push_back(s.key());
    j["waypoints"] = w;
    j["times"] = t;
    j["lattice_path"] = chain;
    j["execution_time"] = p.execution_time;
    j["arrival_time"] = p.arrival_time;  // for an offset goal: when the object crosses its disc plane
    j["offset"] = p.offset;              // [m] where it crosses, from the disc centre (0: centred goal)
    j["margin"] = p.margin;
    j["samples"] = samples_json(tr, tr.duration);
  } else {
    j["goal"] = nullptr;
    j["waypoints"] = nlohmann::json::array();
    j["times"] = nlohmann::json::array();
    j["execution_time"] = nullptr;
    j["margin"] = nullptr;
    j["samples"] = nlohmann::json::array();
  }
  j["plan_us"] = plan_us;
  j["work"] = {{"candidates", p.work.candidates},
               {"lookups", p.work.lookups},
               {"covered", p.work.covered},
               {"greedy_steps", p.work.greedy_steps},
               {"ik_calls", p.work.ik_calls},
               {"timings", p.work.timings},
               {"heuristic_evals", p.work.lattice.heuristic_evals},
               {"goal_tests", p.work.lattice.goal_tests}};
  return j;
}

nlohmann::json replan_to_json(const pavise::Replan& r, const pavise::Table& table, double plan_us) {
  nlohmann::json j;
  j["status"] = pavise::status_name(r.status);
  j["message"] = pavise::to_string(r.status);
  j["table"] = table.name;
  landing_json(r.landing, j);
  j["arm"] = r.has_plan ? nlohmann::json(pavise::arm_name(r.arm)) : nlohmann::json(nullptr);
  if (r.has_plan) {
    const pavise::Vec3 n = r.goal_pose.rotation.col(0);
    nlohmann::json state = nlohmann::json::array();
    for (int k = 0; k < pavise::kLatticeDims; ++k) state.push_back(r.goal_state.i[static_cast<std::size_t>(k)]);
    std::uint32_t region = 0;
    pavise::table_lookup(table, r.goal_state, &region);
    j["goal"] = {{"q", to_json_array(r.goal_joints)},
                 {"pose", {{"p", to_json_array(r.goal_pose.position)}, {"normal", to_json_array(n)}}},
                 {"state", state},
                 {"region", region},
                 {"candidate", r.candidate}};
    j["start"] = {{"q", to_json_array(r.start.position)}, {"qd", to_json_array(r.start.velocity)}};
    j["waypoints"] = {to_json_array(r.start.position), to_json_array(r.goal_joints)};
    j["times"] = {0.0, r.trajectory.duration};
    j["splice_time"] = r.splice_time;
    j["execution_time"] = r.execution_time;
    j["arrival_time"] = r.arrival_time;
    j["margin"] = r.margin;
    j["samples"] = samples_json(r.trajectory, r.trajectory.duration);
  } else {
    j["goal"] = nullptr;
    j["start"] = nullptr;
    j["waypoints"] = nlohmann::json::array();
    j["times"] = nlohmann::json::array();
    j["splice_time"] = nullptr;
    j["execution_time"] = nullptr;
    j["margin"] = nullptr;
    j["samples"] = nlohmann::json::array();
  }
  j["plan_us"] = plan_us;
  const pavise::ReplanWork& w = r.work;
  j["work"] = {{"candidates", w.candidates},
               {"lookups", w.lookups},
               {"covered", w.covered},
               {"ik_calls", w.ik_calls},
               {"durations", w.durations},
               {"retimes", w.retimes},
               {"limit_rejections", w.limit_rejections},
               {"motion_checks", w.motion_checks},
               {"collision_rejections", w.collision_rejections},
               {"budget_rejections", w.budget_rejections},
               {"motion_samples", w.motion.samples},
               {"pair_tests", w.motion.pair_tests},
               {"exact_tests", w.motion.exact_tests}};
  return j;
}

}  // namespace pavise_host
