// `pavise derive-acm`: derive the allowed-collision list by sampling and write
// host_tools/robot/allowed_collisions.json.
#include <exception>
#include <fstream>
#include <iostream>

#include "collision_world.hpp"
#include "commands.hpp"

namespace {

struct DeriveArgs {
  std::string urdf, out;
  std::uint64_t samples = 100000;
  std::uint64_t seed = 1;
  double margin = 0.05;
};

void run(const DeriveArgs& a) {
  pavise_cli::require_output_folder(a.out, "--out");  // before the sampling, not after
  pavise_host::CollisionWorldOptions o;
  o.urdf_path = a.urdf;
  o.acm_source = pavise_host::AcmSource::kNone;
  pavise_host::CollisionWorld world(o);
  const pavise_host::AllowedCollisions acm = world.derive_acm(a.samples, a.seed, a.margin);
  const std::string out = a.out.empty() ? pavise_host::default_acm_path() : a.out;
  std::string display = world.options().urdf_path;
  const std::string src = std::string(PAVISE_SOURCE_DIR) + "/";
  if (display.rfind(src, 0) == 0) display = display.substr(src.size());
  std::ofstream f(out, std::ios::binary);
  f << pavise_host::acm_to_json(acm, display);
  if (!f) {
    std::cerr << "pavise derive-acm: cannot write " << out << "\n";
    pavise_cli::exit_code_ref() = 1;
    return;
  }
  world.set_acm(acm);
  std::cerr << "derive-acm: " << acm.entries.size() << " allowed pairs, " << world.checked_pairs().size()
            << " checked link pairs (" << world.checked_primitive_pairs() << " primitive pairs) -> " << out << "\n";
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto args = std::make_shared<DeriveArgs>();
  auto* c = app.add_subcommand("derive-acm", "Derive the allowed-collision list by sampling (deterministic)");
  c->add_option("--urdf", args->urdf, "URDF (default host_tools/robot/pr2_shield.urdf)");
  c->add_option("--out", args->out, "output (default host_tools/robot/allowed_collisions.json)");
  c->add_option("--samples", args->samples, "random configurations within the soft limits");
  c->add_option("--seed", args->seed, "seed of the splitmix64 sampler");
  c->add_option("--margin", args->margin, "'never' pairs stay farther apart than this in every sample [m]");
  c->callback([args] {
    try {
      run(*args);
    } catch (const std::exception& e) {
      std::cerr << "pavise derive-acm: " << e.what() << "\n";
      pavise_cli::exit_code_ref() = 2;
    }
  });
});

}  // namespace
