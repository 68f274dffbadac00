// pavise_emit_motion_model: writes gen/pr2_motion_model.hpp from the tables' collision world (URDF, allowed-collision
// list, robot parameters). It links the collision world only, never the runtime, so the regen_motion_model target
// works even when the committed header is stale or broken.
//   pavise_emit_motion_model --out F [--urdf F] [--acm F] [--robot-params F] [--margin M] [--check]
// --check: write nothing; exit 1 if F differs from what the inputs give.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "emit_constants.hpp"
#include "emit_motion_model.hpp"

int main(int argc, char** argv) {
  pavise_host::MotionModelInputs in;
  in.margin = pavise_host::kDefaultMotionMargin;
  std::string out;
  bool check = false;
  const char* usage = "usage: %s --out F [--urdf F] [--acm F] [--robot-params F] [--margin M] [--check]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--check") {
      check = true;
    } else if (i + 1 < argc && a == "--out") {
      out = argv[++i];
    } else if (i + 1 < argc && a == "--urdf") {
      in.urdf_path = argv[++i];
    } else if (i + 1 < argc && a == "--acm") {
      in.acm_path = argv[++i];
    } else if (i + 1 < argc && a == "--robot-params") {
      in.robot_params_path = argv[++i];
    } else if (i + 1 < argc && a == "--margin") {
      in.margin = std::strtod(argv[++i], nullptr);
    } else {
      std::fprintf(stderr, usage, argv[0]);
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, usage, argv[0]);
    return 2;
  }
  try {
    const std::string text = pavise_host::emit_motion_model(in);
    if (check) {
      std::string current;
      try {
        current = pavise_host::read_file_text(out);
      } catch (const std::exception&) {
      }
      if (current != text) {
        std::fprintf(stderr, "%s is stale: run the regen_motion_model target\n", out.c_str());
        return 1;
      }
      std::printf("%s is up to date\n", out.c_str());
      return 0;
    }
    const bool written = pavise_host::write_if_changed(out, text);
    std::printf("%s %s\n", out.c_str(), written ? "written" : "unchanged");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
