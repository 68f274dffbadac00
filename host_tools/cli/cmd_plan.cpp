// `pavise plan [--table NAME] X Y Z VX VY VZ` and `pavise plan [--table NAME] --input FILE.jsonl`: one JSON object
// per throw, in input order (docs/planner.md).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "limit_profile.hpp"
#include "plan_json.hpp"

namespace {

struct PlanCliOptions {
  std::string table;
  std::string input;
  std::vector<double> state;
  bool first_candidate = false;
  bool no_direct_goals = false;
  double shield_offset = pavise::kMaxShieldOffset;
  std::string limits = "moveit";
};

nlohmann::json plan_one(const pavise::Table& table, const pavise::ObjectState& s, const pavise::PlanOptions& opt) {
  static pavise::Plan plan;  // ~6 KiB: not on the stack of a CLI loop
  const auto t0 = std::chrono::steady_clock::now();
  pavise::plan_block(table, s, opt, &plan);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return pavise_host::plan_to_json(plan, table, us);
}

int run_plan(const PlanCliOptions& o) {
  const pavise::Table* table = o.table.empty() ? &pavise::default_table() : pavise::find_table(o.table.c_str());
  if (table == nullptr) {
    std::fprintf(stderr, "pavise plan: no table named '%s'\n", o.table.c_str());
    return 2;
  }
  pavise::PlanOptions opt;
  if (o.first_candidate) opt.choice = pavise::Choice::kFirstCandidate;
  if (!o.no_direct_goals) opt.direct_goals = pavise::find_direct_goals(*table);
  const pavise_host::LimitSelection limits = pavise_host::parse_limit_profile(o.limits);
  pavise_host::apply_limit_profile(limits, &opt);
  if (o.shield_offset > 0.0 && !pavise_host::apply_shield_offset(o.shield_offset, &opt) && !o.no_direct_goals &&
      !o.first_candidate) {
    std::fprintf(stderr,
                 "pavise plan: note: no shield-centre offsets (the table's direct goal states carry no "
                 "offset bounds)\n");
  }
  // A plan timed with other limits than the table's is still valid (every segment was verified for collisions, not
  // for timing), but its in-time answer is not the table's: warn, and plan.
  const std::string mismatch = pavise_host::limit_profile_mismatch(limits, *table);
  if (!mismatch.empty()) std::fprintf(stderr, "pavise plan: warning: %s\n", mismatch.c_str());
  if (!o.input.empty()) {
    std::ifstream in(o.input);
    if (!in) {
      std::fprintf(stderr, "pavise plan: cannot read %s\n", o.input.c_str());
      return 2;
    }
    std::string line;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      nlohmann::json out;
      try {
        const nlohmann::json j = nlohmann::json::parse(line);
        pavise::ObjectState s;
        for (int k = 0; k < 3; ++k) {
          s.position(k) = j.at("p").at(static_cast<std::size_t>(k)).get<double>();
          s.velocity(k) = j.at("v").at(static_cast<std::size_t>(k)).get<double>();
        }
        out = plan_one(*table, s, opt);
      } catch (const std::exception& e) {
        out = {{"status", "invalid_input"},
               {"message", std::string("line ") + std::to_string(lineno) + ": " + e.what()}};
      }
      std::cout << out.dump() << '\n';
    }
    return 0;
  }
  if (o.state.size() != 6) {
    std::fprintf(stderr, "pavise plan: give X Y Z VX VY VZ or --input FILE.jsonl\n");
    return 2;
  }
  pavise::ObjectState s;
  s.position = pavise::Vec3(o.state[0], o.state[1], o.state[2]);
  s.velocity = pavise::Vec3(o.state[3], o.state[4], o.state[5]);
  const nlohmann::json out = plan_one(*table, s, opt);
  std::cout << out.dump() << '\n';
  return out["status"] == "invalid_input" ? 2 : 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<PlanCliOptions>();
  CLI::App* c = app.add_subcommand("plan", "Plan a block: X Y Z VX VY VZ [m, m/s] or --input FILE.jsonl -> JSON lines");
  c->add_option("--table", o->table, "table name (default: the default table)");
  c->add_option("--input", o->input, "JSON lines, one object per line: {\"p\": [x,y,z], \"v\": [vx,vy,vz]}");
  c->add_flag("--first-candidate", o->first_candidate, "the paper's choice: the first candidate that plans");
  c->add_flag("--no-direct-goals", o->no_direct_goals,
              "plan on the table's own goal window only (not its committed direct goal states)");
  c->add_option("--shield-offset", o->shield_offset,
                "shield-centre offsets up to R [m] where the direct goal states allow them (0: centred goals only)")
      ->check(CLI::Range(0.0, pavise::kMaxShieldOffset));
  c->add_option("--limits", o->limits,
                "limit profile the plan is timed with: moveit (default), urdf (URDF velocities, MoveIt "
                "accelerations), or a JSON file {name, max_velocity[7], max_acceleration[7]}");
  // Six positional numbers (negative values parse as numbers, not options).
  o->state.resize(6);
  auto given = std::make_shared<int>(0);
  static const char* names[6] = {"x", "y", "z", "vx", "vy", "vz"};
  for (int i = 0; i < 6; ++i) {
    c->add_option(names[i], o->state[static_cast<std::size_t>(i)], "object state [m], [m/s]")
        ->each([given](const std::string&) { ++*given; });
  }
  c->callback([o, given]() {
    if (o->input.empty() && *given != 6) o->state.clear();
    pavise_cli::exit_code_ref() = run_plan(*o);
  });
  return;
});

}  // namespace
