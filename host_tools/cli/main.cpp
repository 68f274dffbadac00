// pavise: the host command line. Each subcommand lives in its own cmd_*.cpp and registers itself here.
#include <CLI/CLI.hpp>
#include <pavise/version.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"

namespace {

// "pavise simulate" for the subcommand that was running, "pavise" before one was chosen.
std::string command_name(const CLI::App& app) {
  std::string name = "pavise";
  for (const CLI::App* sub : app.get_subcommands()) name += " " + sub->get_name();
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pavise: real-time planning for blocking flying objects with a PR2 arm"};
  app.set_version_flag("--version", pavise::kVersion);
  app.require_subcommand(1);
  for (const auto& reg : pavise_cli::registry()) reg(app);
  // Subcommands run inside parse(). Whatever one throws (an unreadable input, an unwritable output folder, a
  // failed proof in the generator) ends the process with a message and exit code 1, never with std::terminate.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "%s: error: %s\n", command_name(app).c_str(), e.what());
    return 1;
  } catch (...) {
    std::fflush(stdout);
    std::fprintf(stderr, "%s: error: unknown exception\n", command_name(app).c_str());
    return 1;
  }
  return pavise_cli::exit_code();
}
