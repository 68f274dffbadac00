// `pavise simulate`: the paper's §IV protocol on every committed table (200 seeded throws each by default) and a
// Table II-style summary. A first step of the evaluation: the independent FCL verification of every plan and the
// baselines of issue 6 are not part of it yet.
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "throws.hpp"

namespace {

struct SimulateOptions {
  std::size_t throws = 200;
  std::uint64_t seed = 1;
};

double path_length(const pavise::Trajectory& t) {
  double l = 0.0;
  for (std::size_t k = 1; k < t.waypoints.size(); ++k) l += (t.waypoints[k] - t.waypoints[k - 1]).norm();
  return l;
}

int run_simulate(const SimulateOptions& o) {
  std::printf("pavise simulate: %zu throws of the §IV protocol per table (seed %llu)\n\n", o.throws,
              static_cast<unsigned long long>(o.seed));
  std::printf("| table | home x [m] | plan time [us] mean (max) | execution time [ms] mean (max) | extra path / path |"
              " planned / on cap | in time / on cap | not covered / on cap | subregions |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  static pavise::Plan plan;
  for (std::size_t ti = 0; ti < pavise::table_count(); ++ti) {
    const pavise::Table& t = *pavise::table_at(ti);
    pavise_host::ThrowSampler sampler(o.seed);  // the same throws for every table
    std::vector<double> us, exec;
    double extra_sum = 0.0, length_sum = 0.0;
    std::size_t on_cap = 0, planned = 0, in_time = 0, not_covered = 0;
    for (std::size_t i = 0; i < o.throws; ++i) {
      const pavise_host::Throw th = sampler.next();
      const auto t0 = std::chrono::steady_clock::now();
      pavise::plan_block(t, th.start, pavise::PlanOptions{}, &plan);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (!plan.landing.has_landing || !plan.landing.on_cap) continue;
      ++on_cap;
      if (plan.status == pavise::Status::kNotCovered) ++not_covered;
      if (!plan.has_plan) continue;
      ++planned;
      in_time += plan.status == pavise::Status::kOk;
      exec.push_back(plan.execution_time * 1e3);
      // Extra path: the executed joint path against the straight home -> goal segment.
      const double l = path_length(plan.trajectory);
      const pavise::JointVector& home = plan.trajectory.waypoints[0];
      extra_sum += l - (plan.goal_joints - home).norm();
      length_sum += l;
    }
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? 0.0 : s / static_cast<double>(v.size());
    };
    auto mx = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
    const double cap = on_cap > 0 ? static_cast<double>(on_cap) : 1.0;
    std::printf("| %s | %.3f | %.1f (%.1f) | %.0f (%.0f) | %.3f | %.1f %% | %.1f %% | %.1f %% | %u |\n", t.name,
                t.home_shield[0], mean(us), mx(us), mean(exec), mx(exec), length_sum > 0 ? extra_sum / length_sum : 0.0,
                100.0 * static_cast<double>(planned) / cap, 100.0 * static_cast<double>(in_time) / cap,
                100.0 * static_cast<double>(not_covered) / cap, t.region_count);
  }
  std::printf("\nPaper (Table II, i7-7700HQ): query 0.79-0.87 ms, search 12-13 ms, execution 1000-1500 ms (max 1500-1900),"
              " extra path 0.10-0.15, success 100 %%, 6534 subregions.\n");
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* c = app.add_subcommand("simulate", "The paper's §IV protocol on every table: a Table II-style summary");
  c->add_option("--throws", o->throws, "throws per table")->check(CLI::Range(1, 1000000));
  c->add_option("--seed", o->seed, "seed of the throw sequence");
  c->callback([o]() { pavise_cli::exit_code_ref() = run_simulate(*o); });
});

}  // namespace
