// `pavise coverage --table NAME`: the exhaustive coverage check of the whole cap with both arms
// (whole_cap_coverage.hpp, docs/tables.md "The whole cap"): per half, the (cell, direction) pairs covered,
// reachable but not covered (a coverage hole), unreachable and in collision. JSON on stdout.
#include <pavise/tables.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "whole_cap_coverage.hpp"

namespace {

struct CoverageCliOptions {
  std::string table;
  int threads = 2;
  bool quiet = false;
  bool table_window = false;
  std::vector<double> box;
  std::string holes;  // optional file: every reachable, uncovered pair (JSON lines)
};

nlohmann::json counts_json(const pavise_host::WholeCapCounts& c) {
  return {{"cells", c.cells},
          {"pairs", c.pairs},
          {"covered", c.covered},
          {"reachable_not_covered", c.reachable_not_covered},
          {"unreachable", c.unreachable},
          {"in_collision", c.in_collision},
          {"reachable", c.covered + c.reachable_not_covered},
          {"covered_by_right_arm_candidates", c.covered_by_right},
          {"covered_by_left_arm_candidates", c.covered_by_left}};
}

int run_coverage(const CoverageCliOptions& o) {
  const pavise::Table* table = o.table.empty() ? &pavise::default_table() : pavise::find_table(o.table.c_str());
  if (table == nullptr) {
    std::fprintf(stderr, "pavise coverage: no table named '%s'\n", o.table.c_str());
    return 2;
  }
  pavise_cli::require_output_folder(o.holes, "--holes");
  pavise_host::WholeCapOptions opt;
  opt.threads = o.threads;
  opt.show_progress = !o.quiet;
  opt.box = o.box;
  opt.table_window_only = o.table_window;
  const auto t0 = std::chrono::steady_clock::now();
  const pavise_host::WholeCapResult r = pavise_host::measure_whole_cap(*table, opt);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.holes.empty()) {
    std::ofstream out(o.holes);
    for (const pavise_host::WholeCapPair& p : r.pairs) {
      if (p.cls != pavise_host::WholeCapClass::kReachableOnly) continue;
      out << nlohmann::json{{"half", p.half == pavise_host::CapHalf::kLeft ? "left" : "right"},
                            {"cell", {p.ix, p.iy, p.iz}},
                            {"yaw_deg", p.yaw_deg},
                            {"pitch_deg", p.pitch_deg}}
                 .dump()
          << "\n";
    }
  }
  const nlohmann::json j = {{"table", table->name},
                            {"directions", o.table_window ? "the table's window (mirrored for the left half)"
                                                          : "yaw 0, -10, -20 (left half: 0, 10, 20) x pitch -50..50"},
                            {"right_half", counts_json(r.half[0])},
                            {"left_half", counts_json(r.half[1])},
                            {"seconds", seconds}};
  std::cout << j.dump(2) << "\n";
  return r.half[0].reachable_not_covered + r.half[1].reachable_not_covered == 0 ? 0 : 1;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<CoverageCliOptions>();
  CLI::App* c = app.add_subcommand("coverage",
                                   "Exhaustive coverage check of the whole cap with both arms (JSON; exit 1 if a "
                                   "reachable pair is not covered)");
  c->add_option("--table", o->table, "compiled table (default: the default table); it must serve both arms");
  c->add_option("--threads", o->threads, "worker threads")->check(CLI::Range(1, 64));
  c->add_option("--box", o->box, "only cells with centres in x0 x1 y0 y1 z0 z1 [m]")->expected(6);
  c->add_flag("--table-window", o->table_window, "only the table's own yaw and pitch window (mirrored on the left)");
  c->add_option("--holes", o->holes, "write every reachable, uncovered pair here (JSON lines)");
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->callback([o]() { pavise_cli::exit_code_ref() = run_coverage(*o); });
});

}  // namespace
