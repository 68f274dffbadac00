// `pavise landing X Y Z VX VY VZ`: one JSON object with the landing prediction on the default surface.
// Exit code 0 for every physics outcome (lands, misses, outside the cap, starts inside), 2 for invalid input.
#include <array>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <pavise/landing.hpp>
#include <pavise/status.hpp>

#include "commands.hpp"
#include "json_out.hpp"

namespace {

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto values = std::make_shared<std::array<double, 6>>();
  CLI::App* cmd = app.add_subcommand(
      "landing", "Predict where a thrown object enters the protective sphere (base_footprint frame, m and m/s)");
  const char* names[6] = {"X", "Y", "Z", "VX", "VY", "VZ"};
  const char* help[6] = {"initial x [m]",    "initial y [m]",    "initial z [m]",
                         "initial vx [m/s]", "initial vy [m/s]", "initial vz [m/s]"};
  for (int i = 0; i < 6; ++i) cmd->add_option(names[i], (*values)[i], help[i])->required();
  cmd->callback([values]() {
    pavise::ObjectState state;
    state.position = pavise::Vec3((*values)[0], (*values)[1], (*values)[2]);
    state.velocity = pavise::Vec3((*values)[3], (*values)[4], (*values)[5]);
    const pavise::LandingPrediction r = pavise::predict_landing(state);
    nlohmann::json out;
    out["status"] = pavise::status_name(r.status);
    out["message"] = pavise::to_string(r.status);
    if (r.has_landing) {
      out["t"] = r.time;
      out["point"] = pavise_host::to_json_array(r.point);
      out["velocity"] = pavise_host::to_json_array(r.velocity);
      out["on_cap"] = r.on_cap;
      out["cap_angle"] = r.angle;
    } else {
      out["t"] = nullptr;
      out["point"] = nullptr;
      out["velocity"] = nullptr;
      out["on_cap"] = nullptr;
      out["cap_angle"] = nullptr;
    }
    std::cout << out.dump() << '\n';
    pavise_cli::exit_code_ref() = pavise::is_misuse(r.status) ? 2 : 0;
  });
});

}  // namespace
