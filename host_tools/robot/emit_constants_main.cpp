// pavise_emit_constants: writes gen/pr2_constants.hpp from the URDF and the robot config. Standalone (it does not link
// the runtime), so the CMake target regen_constants works even when the committed header is stale or broken.
//   pavise_emit_constants --urdf F --config F --out F [--check]
// --check: write nothing; exit 1 if F differs from what the inputs give.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "emit_constants.hpp"

int main(int argc, char** argv) {
  std::string urdf, config, out;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--check") {
      check = true;
    } else if ((a == "--urdf" || a == "--config" || a == "--out") && i + 1 < argc) {
      (a == "--urdf" ? urdf : a == "--config" ? config : out) = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s --urdf F --config F --out F [--check]\n", argv[0]);
      return 2;
    }
  }
  if (urdf.empty() || config.empty() || out.empty()) {
    std::fprintf(stderr, "usage: %s --urdf F --config F --out F [--check]\n", argv[0]);
    return 2;
  }
  try {
    const std::string text = pavise_host::emit_pr2_constants(urdf, config);
    if (check) {
      std::string current;
      try {
        current = pavise_host::read_file_text(out);
      } catch (const std::exception&) {
      }
      if (current != text) {
        std::fprintf(stderr, "%s is stale: run the regen_constants target\n", out.c_str());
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
