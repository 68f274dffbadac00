// `pavise ik X Y Z QX QY QZ QW --free-angle A`: analytic IK for a shield pose in base_footprint -> every solution
// within the soft limits, the selected one, and the status, as JSON.
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/status.hpp>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cmath>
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

struct IkArgs {
  std::vector<double> pose;  // x y z qx qy qz qw
  double free_angle = 0.0;
};

void run(const IkArgs& a) {
  pavise::Pose target;
  target.position = pavise::Vec3(a.pose[0], a.pose[1], a.pose[2]);
  const Eigen::Quaterniond quat(a.pose[6], a.pose[3], a.pose[4], a.pose[5]);  // (w, x, y, z)
  target.rotation = quat.toRotationMatrix();
  pavise::IkSolutions ik;
  // Eigen's conversion assumes a unit quaternion (a scaled one can still give an orthonormal matrix), so check here.
  const bool unit = std::fabs(quat.norm() - 1.0) <= pavise::kIkOrthonormalityTolerance;
  const pavise::Status s = unit ? pavise::solve_ik(target, a.free_angle, &ik) : pavise::Status::kInvalidInput;
  nlohmann::ordered_json out;
  out["status"] = pavise::status_name(s);
  out["free_angle"] = a.free_angle;
  nlohmann::ordered_json sols = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < ik.solutions.size(); ++i) {
    pavise::Pose back;
    pavise::shield_pose(ik.solutions[i], &back);
    sols.push_back({{"q", arr(ik.solutions[i])},
                    {"branch", ik.branch[i]},
                    {"position_error", (back.position - target.position).norm()}});
  }
  out["solutions"] = sols;
  if (s == pavise::Status::kOk) {
    out["selected_index"] = ik.selected;
    out["selected"] = arr(ik.solutions[ik.selected]);
  } else {
    out["selected"] = nullptr;
    pavise_cli::exit_code_ref() = 1;
  }
  std::cout << out.dump() << "\n";
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto args = std::make_shared<IkArgs>();
  auto* c = app.add_subcommand("ik", "Analytic IK: shield pose (base_footprint) + upper-arm roll -> solutions (JSON)");
  c->add_option("pose", args->pose, "X Y Z [m] QX QY QZ QW (unit quaternion): shield centre and orientation")
      ->expected(7)
      ->required();
  c->add_option("--free-angle", args->free_angle, "r_upper_arm_roll_joint value [rad] (soft range [-3.75, 0.65])")
      ->required();
  c->callback([args] { run(*args); });
});

}  // namespace
