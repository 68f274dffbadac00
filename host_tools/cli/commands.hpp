#pragma once
// Subcommand registry: a cmd_*.cpp file adds its subcommand with
//   static const bool registered = pavise_cli::add([](CLI::App& app) { ... });
#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace pavise_cli {

using Registrar = std::function<void(CLI::App&)>;
std::vector<Registrar>& registry();
inline bool add(Registrar r) {
  registry().push_back(std::move(r));
  return true;
}
//! The process exit code a subcommand asked for (0 unless set).
int& exit_code_ref();
inline int exit_code() { return exit_code_ref(); }

}  // namespace pavise_cli
