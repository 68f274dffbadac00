// `pavise replan [--table NAME] [--latency S] [--input FILE.jsonl]`: one JSON line per input line
// {"q": [7], "qd": [7], "p": [3], "v": [3]} (the arm's joint positions [rad] and velocities [rad/s] where the new
// motion takes over, the object's position [m] and velocity [m/s] now), read from FILE or, without --input or with
// "-", from stdin; answers in input order (docs/planner.md, "Replanning").
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>
#include <string>

#include "commands.hpp"
#include "plan_json.hpp"

namespace {

struct ReplanCliOptions {
  std::string table;
  std::string input = "-";
  double latency = 0.0;
};

template <int N>
Eigen::Matrix<double, N, 1> vector_field(const nlohmann::json& j, const char* name) {
  const nlohmann::json& a = j.at(name);
  if (!a.is_array() || a.size() != static_cast<std::size_t>(N)) {
    throw std::invalid_argument(std::string("\"") + name + "\" needs " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int k = 0; k < N; ++k) v(k) = a.at(static_cast<std::size_t>(k)).get<double>();
  return v;
}

int run_replan(const ReplanCliOptions& o) {
  const pavise::Table* table = o.table.empty() ? &pavise::default_table() : pavise::find_table(o.table.c_str());
  if (table == nullptr) {
    std::fprintf(stderr, "pavise replan: no table named '%s'\n", o.table.c_str());
    return 2;
  }
  static pavise::Planner planner;  // ~1 KiB, set up once for the whole batch
  if (planner.setup(*table) != pavise::Status::kOk) {
    std::fprintf(stderr, "pavise replan: table '%s' does not set up\n", table->name);
    return 2;
  }
  std::ifstream file;
  if (o.input != "-") {
    file.open(o.input);
    if (!file) {
      std::fprintf(stderr, "pavise replan: cannot read %s\n", o.input.c_str());
      return 2;
    }
  }
  std::istream& in = o.input == "-" ? std::cin : file;
  pavise::ReplanOptions options;
  options.reaction_latency = o.latency;
  static pavise::Replan replan;  // 1.5 KiB: not on the stack of a CLI loop
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json out;
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      pavise::ArmState arm;
      arm.position = vector_field<pavise::kArmJoints>(j, "q");
      arm.velocity = vector_field<pavise::kArmJoints>(j, "qd");
      pavise::ObjectState object;
      object.position = vector_field<3>(j, "p");
      object.velocity = vector_field<3>(j, "v");
      const auto t0 = std::chrono::steady_clock::now();
      planner.replan(object, arm, options, &replan);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      out = pavise_host::replan_to_json(replan, *table, us);
    } catch (const std::exception& e) {
      out = {{"status", "invalid_input"}, {"message", std::string("line ") + std::to_string(lineno) + ": " + e.what()}};
    }
    std::cout << out.dump() << '\n';
  }
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<ReplanCliOptions>();
  CLI::App* c = app.add_subcommand(
      "replan", "Replan from a moving arm: JSON lines {\"q\", \"qd\", \"p\", \"v\"} (stdin or --input) -> JSON lines");
  c->add_option("--table", o->table, "table name (default: the default table)");
  c->add_option("--input", o->input, "JSON lines file, or - for stdin (the default)");
  c->add_option("--latency", o->latency, "reaction latency [s]: the new motion starts this long after the object state")
      ->check(CLI::Range(0.0, pavise::kMaxReactionLatency));
  c->callback([o]() { pavise_cli::exit_code_ref() = run_replan(*o); });
  return;
});

}  // namespace
