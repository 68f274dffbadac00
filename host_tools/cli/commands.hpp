#pragma once
// Subcommand registry: a cmd_*.cpp file adds its subcommand with
//   static const bool registered = pavise_cli::add([](CLI::App& app) { ... });
// A subcommand reports a failure by throwing (main() prints "pavise <command>: error: <what>" and exits 1) or by
// setting exit_code_ref() after printing its own message.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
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

//! Throws std::runtime_error unless `dir` is an existing directory: lets a long command fail before its work
//! rather than after it. `what` names the option in the message (e.g. "--plots").
void require_directory(const std::string& dir, const char* what);
//! The same for the folder an output file goes into ("." for a bare file name); empty `path` = no output.
void require_output_folder(const std::string& path, const char* what);

}  // namespace pavise_cli
