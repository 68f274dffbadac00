#include "plan_json.hpp"

#include <pavise/status.hpp>

#include "json_out.hpp"

namespace pavise_host {

nlohmann::json plan_to_json(const pavise::Plan& p, const pavise::Table& table, double plan_us) {
  nlohmann::json j;
  j["status"] = pavise::status_name(p.status);
  j["message"] = pavise::to_string(p.status);
  j["table"] = table.name;
  if (p.landing.has_landing) {
    j["landing"] = {{"t", p.landing.time}, {"p", to_json_array(p.landing.point)}, {"v", to_json_array(p.landing.velocity)},
                    {"on_cap", p.landing.on_cap}};
  } else {
    j["landing"] = nullptr;
  }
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
    j["arrival_time"] = p.arrival_time;
    j["margin"] = p.margin;
  } else {
    j["goal"] = nullptr;
    j["waypoints"] = nlohmann::json::array();
    j["times"] = nlohmann::json::array();
    j["execution_time"] = nullptr;
    j["margin"] = nullptr;
  }
  j["plan_us"] = plan_us;
  j["work"] = {{"candidates", p.work.candidates}, {"lookups", p.work.lookups}, {"covered", p.work.covered},
               {"greedy_steps", p.work.greedy_steps}, {"ik_calls", p.work.ik_calls}, {"timings", p.work.timings},
               {"heuristic_evals", p.work.lattice.heuristic_evals}, {"goal_tests", p.work.lattice.goal_tests}};
  return j;
}

}  // namespace pavise_host
