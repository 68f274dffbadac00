// `pavise demo`: the README's main job. Throws drawn from the paper's §IV protocol, each planned on the default
// table: where and when the object lands, which goal the shield takes, how long the arm needs, whether it is in
// time, and how long planning took.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <pavise/planner.hpp>
#include <pavise/status.hpp>
#include <pavise/tables.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "throws.hpp"

namespace {

struct DemoOptions {
  std::size_t throws = 25;
  std::uint64_t seed = 1;
  std::string table;
};

int run_demo(const DemoOptions& o) {
  const pavise::Table* table = o.table.empty() ? &pavise::default_table() : pavise::find_table(o.table.c_str());
  if (table == nullptr) {
    std::fprintf(stderr, "pavise demo: no table named '%s'\n", o.table.c_str());
    return 2;
  }
  pavise_host::ThrowSampler sampler(o.seed);
  std::printf("pavise demo: %zu throws of the paper's §IV protocol (seed %llu), planned on table %s\n", o.throws,
              static_cast<unsigned long long>(o.seed), table->name);
  std::printf(
      "surface: sphere centre (-0.7, 0, 0.9) m, radius 1.56 m, cap half-angle 0.4 rad about +x; "
      "home shield (%.3f, %.2f, %.2f) m\n\n",
      table->home_shield[0], table->home_shield[1], table->home_shield[2]);
  std::printf("%4s  %-21s %-21s %-12s %7s  %-21s %7s %7s %8s\n", "#", "start p [m]", "start v [m/s]", "status", "t [s]",
              "landing point [m]", "exec[s]", "margin", "plan[us]");
  std::map<std::string, std::size_t> counts;
  std::vector<double> us, exec;
  static pavise::Plan plan;
  pavise_host::ProgressBar bar("demo", o.throws, o.throws > 200);
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < o.throws; ++i) {
    const pavise_host::Throw t = sampler.next();
    const auto t0 = std::chrono::steady_clock::now();
    pavise::plan_block(*table, t.start, pavise::PlanOptions{}, &plan);
    const double dt = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    us.push_back(dt);
    counts[pavise::status_name(plan.status)]++;
    char p[64], v[64], lp[64] = "-", ts[16] = "-", ex[16] = "-", mg[16] = "-", line[256];
    std::snprintf(p, sizeof p, "(%5.2f,%5.2f,%6.2f)", t.start.position.x(), t.start.position.y(), t.start.position.z());
    std::snprintf(v, sizeof v, "(%5.2f,%5.2f,%6.2f)", t.start.velocity.x(), t.start.velocity.y(), t.start.velocity.z());
    if (plan.landing.has_landing) {
      std::snprintf(lp, sizeof lp, "(%5.3f,%6.3f,%5.3f)", plan.landing.point.x(), plan.landing.point.y(),
                    plan.landing.point.z());
      std::snprintf(ts, sizeof ts, "%7.3f", plan.landing.time);
    }
    if (plan.has_plan) {
      std::snprintf(ex, sizeof ex, "%7.3f", plan.execution_time);
      std::snprintf(mg, sizeof mg, "%+7.3f", plan.margin);
      exec.push_back(plan.execution_time);
    }
    std::snprintf(line, sizeof line, "%4zu  %-21s %-21s %-12s %7s  %-21s %7s %7s %8.1f", i, p, v,
                  pavise::status_name(plan.status), ts, lp, ex, mg, dt);
    if (o.throws <= 200) std::printf("%s\n", line);
    bar.update(i + 1);
  }
  bar.finish();
  std::sort(us.begin(), us.end());
  double mean_exec = 0;
  for (double e : exec) mean_exec += e;
  if (!exec.empty()) mean_exec /= static_cast<double>(exec.size());
  std::printf("\nsummary:");
  for (const auto& [name, n] : counts) std::printf("  %s %zu", name.c_str(), n);
  std::printf("\nplanning time [us]: p50 %.1f, max %.1f   mean execution time of the plans: %.3f s\n",
              us[us.size() / 2], us.back(), mean_exec);
  std::printf(
      "(ok: the shield is at the goal before the object arrives; late: a plan exists but arrives after it;\n"
      " outside_cap: the object reaches the sphere above the cap's rim, docs/protocol.md)\n");
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* c = app.add_subcommand("demo", "Plan blocks for throws of the paper's §IV protocol on the default table");
  c->add_option("--throws", opts->throws, "number of throws")->check(CLI::Range(1, 1000000));
  c->add_option("--seed", opts->seed, "seed of the throw sequence");
  c->add_option("--table", opts->table, "table name (default: the default table)");
  c->callback([opts]() { pavise_cli::exit_code_ref() = run_demo(*opts); });
});

}  // namespace
