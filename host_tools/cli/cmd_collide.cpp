// `pavise collide Q1..Q7`: one configuration check of the right arm + shield, as JSON.
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "collision_world.hpp"
#include "commands.hpp"

namespace {

struct CollideArgs {
  std::vector<double> q;
  std::string urdf, acm;
  double torso = -1.0;
  double padding = 0.0;
};

void run(const CollideArgs& a) {
  pavise_host::CollisionWorldOptions o;
  o.urdf_path = a.urdf;
  o.acm_path = a.acm;
  o.padding = a.padding;
  if (a.torso >= 0.0) o.joint_positions["torso_lift_joint"] = a.torso;
  const pavise_host::CollisionWorld world(o);
  pavise_host::ArmConfig q;
  for (int j = 0; j < pavise_host::kArmJoints; ++j) q(j) = a.q[static_cast<std::size_t>(j)];
  const pavise_host::CollisionReport r = world.check(q);
  nlohmann::ordered_json out;
  out["valid"] = r.valid;
  out["min_distance"] = r.min_distance;
  out["closest_pair"] = {r.closest_pair.first, r.closest_pair.second};
  nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
  for (const auto& p : r.colliding_pairs) pairs.push_back({p.first, p.second});
  out["colliding_pairs"] = pairs;
  std::cout << out.dump() << "\n";
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto args = std::make_shared<CollideArgs>();
  auto* c =
      app.add_subcommand("collide", "Collision check of a right-arm configuration (7 joint angles [rad]) -> JSON");
  c->add_option("q", args->q, "Q1..Q7: r_shoulder_pan .. r_wrist_roll [rad]")->expected(7)->required();
  c->add_option("--urdf", args->urdf, "URDF (default host_tools/robot/pr2_shield.urdf)");
  c->add_option("--acm", args->acm, "allowed-collision file (default host_tools/robot/allowed_collisions.json)");
  c->add_option("--torso", args->torso, "torso_lift_joint [m] (default: pr2_default.json)");
  c->add_option("--padding", args->padding, "extra padding of every primitive [m]");
  c->callback([args] {
    try {
      run(*args);
    } catch (const std::exception& e) {
      std::cout << nlohmann::json{{"error", e.what()}}.dump() << "\n";
      pavise_cli::exit_code_ref() = 2;
    }
  });
});

}  // namespace
