// pavise: the host command line. Each subcommand lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>
#include <pavise/version.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pavise: real-time planning for blocking flying objects with a PR2 arm"};
  app.set_version_flag("--version", pavise::kVersion);
  app.require_subcommand(1);
  for (const auto& reg : pavise_cli::registry()) reg(app);
  CLI11_PARSE(app, argc, argv);
  return pavise_cli::exit_code();
}
