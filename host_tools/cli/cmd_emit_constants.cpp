// `pavise emit-constants --urdf F --config F --out F [--check]`: writes gen/pr2_constants.hpp (same as the standalone
// pavise_emit_constants used by the regen_constants target).
#include <exception>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "emit_constants.hpp"

namespace {

struct EmitArgs {
  std::string urdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";
  std::string config = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_default.json";
  std::string out = std::string(PAVISE_SOURCE_DIR) + "/gen/pr2_constants.hpp";
  bool check = false;
};

void run(const EmitArgs& a) {
  const std::string text = pavise_host::emit_pr2_constants(a.urdf, a.config);
  if (a.check) {
    std::string current;
    try {
      current = pavise_host::read_file_text(a.out);
    } catch (const std::exception&) {
    }
    const bool fresh = current == text;
    std::cout << a.out << (fresh ? " is up to date\n" : " is stale: run the regen_constants target\n");
    if (!fresh) pavise_cli::exit_code_ref() = 1;
    return;
  }
  std::cout << a.out << (pavise_host::write_if_changed(a.out, text) ? " written\n" : " unchanged\n");
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto args = std::make_shared<EmitArgs>();
  auto* c = app.add_subcommand("emit-constants", "Emit gen/pr2_constants.hpp from the URDF and the robot config");
  c->add_option("--urdf", args->urdf, "robot URDF (default host_tools/robot/pr2_shield.urdf)");
  c->add_option("--config", args->config, "robot config JSON (default host_tools/robot/pr2_default.json)");
  c->add_option("--out", args->out, "output header (default gen/pr2_constants.hpp)");
  c->add_flag("--check", args->check, "write nothing; exit 1 if the header is stale");
  c->callback([args] {
    try {
      run(*args);
    } catch (const std::exception& e) {
      std::cerr << "pavise emit-constants: " << e.what() << "\n";
      pavise_cli::exit_code_ref() = 2;
    }
  });
});

}  // namespace
