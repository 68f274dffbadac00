// `pavise fk Q1..Q7`: forward kinematics of the right arm -> shield pose and every arm frame (base_footprint), JSON.
#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>
#include <pavise/status.hpp>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "json_out.hpp"

namespace {

template <typename Derived>
nlohmann::ordered_json arr(const Eigen::MatrixBase<Derived>& v) {
  return pavise_host::to_json_array<nlohmann::ordered_json>(v);
}

nlohmann::ordered_json pose_json(const pavise::Pose& p) {
  const Eigen::Quaterniond q(p.rotation);
  nlohmann::ordered_json j;
  j["position"] = arr(p.position);
  j["quaternion_xyzw"] = {q.x(), q.y(), q.z(), q.w()};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(arr(p.rotation.row(r).transpose()));
  j["rotation"] = rows;
  return j;
}

void run(const std::vector<double>& values) {
  pavise::JointVector q;
  for (int i = 0; i < pavise::kArmJoints; ++i) q(i) = values[static_cast<std::size_t>(i)];
  pavise::ArmPoses poses;
  const pavise::Status s = pavise::arm_poses(q, &poses);
  nlohmann::ordered_json out;
  out["status"] = pavise::status_name(s);
  out["q"] = arr(q);
  out["within_soft_limits"] = pavise::robot::within_soft_limits(q);
  out["torso_lift"] = pavise::robot::kTorsoLift;
  out["frame"] = "base_footprint";
  if (s == pavise::Status::kOk) {
    const pavise::Pose& shield = poses[pavise::ArmFrame::kShield];
    nlohmann::ordered_json sj = pose_json(shield);
    sj["centre"] = arr(shield.position);
    sj["normal"] = arr(pavise::shield_normal(shield));
    sj["radius"] = pavise::robot::kShieldRadius;
    out["shield"] = sj;
    nlohmann::ordered_json links = nlohmann::ordered_json::array();
    for (int f = 0; f < pavise::kArmFrames; ++f) {
      nlohmann::ordered_json l;
      l["link"] = pavise::arm_frame_link(f);
      l["aliases"] = pavise::arm_frame_aliases(f);
      l.update(pose_json(poses.frames[static_cast<std::size_t>(f)]));
      links.push_back(l);
    }
    out["links"] = links;
  } else {
    pavise_cli::exit_code_ref() = 1;
  }
  std::cout << out.dump() << "\n";
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto q = std::make_shared<std::vector<double>>();
  auto* c = app.add_subcommand("fk", "Forward kinematics: 7 joint angles [rad] -> shield pose and link poses (JSON)");
  c->add_option("q", *q, "Q1..Q7: r_shoulder_pan .. r_wrist_roll [rad]")->expected(7)->required();
  c->callback([q] { run(*q); });
});

}  // namespace
