// `pavise optimize-home`: the home configuration that maximises the in-time share of on-cap §IV throws, written as
// a table config (host_tools/tables/), with the fit and held-out figures (docs/tables.md, "Optimising the home").
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "collision_world.hpp"
#include "commands.hpp"
#include "emit_constants.hpp"
#include "home_optimizer.hpp"
#include "limit_profile.hpp"

namespace {

struct OptimizeHomeCli {
  pavise_host::HomeOptimizerOptions opt;
  std::string reference;                   //!< table whose goal region and lattice are used; default: the default table
  std::vector<std::string> starts;         //!< tables whose homes start the search; default: every committed table
  std::vector<std::string> start_configs;  //!< table configs (JSON with home_joints) whose homes start it too
  std::string limits = "moveit";
  std::string name = "home_opt";
  std::string out;   //!< config path; default host_tools/tables/<name>.json
  std::string json;  //!< the result as JSON
  bool quiet = false;
  bool no_mirror = false;
  bool evaluate_only = false;
  double offset_radius = 0.0;    //!< --offset-radius [m]: a study of shield-centre offsets (evaluate only)
  double cone_deg = 0.0;         //!< --cone-deg: a study of a wider blocking cone (evaluate only)
  std::vector<int> free_window;  //!< --free-window LO HI: the reference's free-angle window widened (a study)
  std::vector<int> rolls;        //!< --rolls: the reference's roll indices replaced (a study)
};

std::string pct(std::size_t a, std::size_t b) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", b ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0);
  return buf;
}

std::string num(double v, int prec) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string joints(const pavise::JointVector& q) {
  std::string s = "[";
  for (int j = 0; j < pavise::kArmJoints; ++j) s += (j ? ", " : "") + num(q(j), 4);
  return s + "]";
}

std::string row(const std::string& what, const pavise_host::HomeScore& fit, const pavise_host::HomeScore* test) {
  std::string s = "| " + what + " | ";
  if (!fit.feasible) return s + "infeasible: " + fit.infeasible + " | | | |\n";
  s += pct(fit.in_time, fit.on_cap) + " (" + std::to_string(fit.in_time) + " / " + std::to_string(fit.on_cap) + ") | ";
  s += test != nullptr ? pct(test->in_time, test->on_cap) + " (" + std::to_string(test->in_time) + " / " +
                             std::to_string(test->on_cap) + ")"
                       : std::string("-");
  s += " | " + num((test != nullptr ? test->mean_execution : fit.mean_execution) * 1e3, 0) + " | " +
       num(fit.home_clearance * 1e3, 1) + " / " + num(fit.mirror_clearance * 1e3, 1) + " |\n";
  return s;
}

nlohmann::json score_json(const pavise_host::HomeScore& s) {
  return {{"feasible", s.feasible},
          {"infeasible", s.infeasible},
          {"on_cap", s.on_cap},
          {"in_time", s.in_time},
          {"share", s.share()},
          {"mean_execution_s", s.mean_execution},
          {"score", s.score},
          {"home_clearance_m", s.home_clearance},
          {"mirror_clearance_m", s.mirror_clearance}};
}

int run(OptimizeHomeCli c) {
  const pavise::Table* ref = c.reference.empty() ? &pavise::default_table() : pavise::find_table(c.reference.c_str());
  if (ref == nullptr) throw std::runtime_error("no table named '" + c.reference + "'");
  c.opt.limits = pavise_host::parse_limit_profile(c.limits);
  std::vector<std::string> start_names = c.starts;
  if (start_names.empty() && c.start_configs.empty()) {
    for (std::size_t i = 0; i < pavise::table_count(); ++i) start_names.push_back(pavise::table_at(i)->name);
  }
  for (const std::string& s : start_names) {
    const pavise::Table* t = pavise::find_table(s.c_str());
    if (t == nullptr) throw std::runtime_error("--start: no table named '" + s + "'");
    c.opt.starts.push_back(pavise::table_home(*t));
  }
  for (const std::string& path : c.start_configs) {
    const nlohmann::json j = nlohmann::json::parse(pavise_host::read_file_text(path));
    if (!j.contains("home_joints") || !j.at("home_joints").is_array() || j.at("home_joints").size() != 7)
      throw std::runtime_error(path + ": needs \"home_joints\" (7 numbers)");
    pavise::JointVector h;
    for (int k = 0; k < pavise::kArmJoints; ++k)
      h(k) = j.at("home_joints").at(static_cast<std::size_t>(k)).get<double>();
    c.opt.starts.push_back(h);
    start_names.push_back(j.value("name", path));
  }
  const std::string out =
      c.out.empty() ? std::string(PAVISE_SOURCE_DIR) + "/host_tools/tables/" + c.name + ".json" : c.out;
  pavise_cli::require_output_folder(out, "--out");
  pavise_cli::require_output_folder(c.json, "--json");
  // The reference table's own config: the optimised table keeps its goal region and generator parameters.
  const std::string ref_config = std::string(PAVISE_SOURCE_DIR) + "/host_tools/tables/" + ref->name + ".json";
  nlohmann::json cfg = nlohmann::json::parse(pavise_host::read_file_text(ref_config));

  c.opt.progress = !c.quiet;
  c.opt.mirror = !c.no_mirror;
  const pavise_host::CollisionWorld world;  // the tables' planning world (the generator's)
  std::printf(
      "pavise optimize-home: %zu fit throws (seed %llu), %zu held-out throws (seed %llu), %zu evaluations "
      "from %zu start(s), %s limits, %d thread(s)\n",
      c.opt.fit_throws, static_cast<unsigned long long>(c.opt.fit_seed), c.opt.test_throws,
      static_cast<unsigned long long>(c.opt.test_seed), c.opt.evaluations, c.opt.starts.size(),
      c.opt.limits.name.c_str(), c.opt.threads);
  std::fflush(stdout);
  const pavise::Table* const original = ref;
  pavise::Table widened = *ref;  // the goal set of --free-window / --rolls (only the window fields change)
  if (!c.free_window.empty() || !c.rolls.empty()) {
    const pavise::LatticeAxis& fa = ref->spec.axis[pavise::kAxisFree];
    if (!c.free_window.empty()) {
      if (c.free_window.size() != 2 || c.free_window[0] < 0 || c.free_window[1] < c.free_window[0] ||
          c.free_window[1] >= fa.count)
        throw std::runtime_error("--free-window: two indices 0 <= LO <= HI < " + std::to_string(fa.count));
      widened.goal.free_min = c.free_window[0];
      widened.goal.free_max = c.free_window[1];
    }
    if (!c.rolls.empty()) {
      widened.goal.roll_mask = 0;
      for (int r : c.rolls) {
        if (r < 0 || r >= ref->spec.axis[pavise::kAxisRoll].count) throw std::runtime_error("--rolls: bad index");
        widened.goal.roll_mask |= std::uint64_t{1} << r;
      }
    }
    std::printf("goal set: free-angle indices %d..%d, %d roll(s)\n", widened.goal.free_min, widened.goal.free_max,
                pavise::roll_mask_count(widened.goal.roll_mask));
    ref = &widened;
  }
  if (c.evaluate_only) {
    const double cone = c.cone_deg * pavise::robot::kPi / 180.0;
    if (cone > 0.0)
      std::printf("goal set: also every lattice orientation within %.1f deg of the ideal normal\n", c.cone_deg);
    // Offsets: the planner's goal set with the reference's direct goal states and their offset bounds.
    const pavise::DirectGoals* dg = nullptr;
    if (c.offset_radius > 0.0) {
      if (ref != original) throw std::runtime_error("--offset-radius: not with --free-window or --rolls");
      dg = pavise::find_direct_goals(*ref);
      if (dg == nullptr || dg->offset_bound_count == 0)
        throw std::runtime_error("--offset-radius: the reference table has no direct goal states with offset bounds");
      std::printf("goal set: the planner's with direct goal states and shield-centre offsets up to %.3f m\n",
                  c.offset_radius);
    }
    const pavise_host::ThrowGoals fit = pavise_host::precompute_throw_goals(
        *ref, world, c.opt.fit_seed, c.opt.fit_throws, c.opt.threads, {}, dg, c.offset_radius, cone);
    const pavise_host::ThrowGoals test = pavise_host::precompute_throw_goals(
        *ref, world, c.opt.test_seed, c.opt.test_throws, c.opt.threads, {}, dg, c.offset_radius, cone);
    std::printf(
        "\n| home | in time / on cap, seed %llu | seed %llu | mean execution of in-time throws [ms] | "
        "clearance: world / mirror [mm] |\n|---|---|---|---|---|\n",
        static_cast<unsigned long long>(c.opt.fit_seed), static_cast<unsigned long long>(c.opt.test_seed));
    for (std::size_t k = 0; k < c.opt.starts.size(); ++k) {
      const pavise_host::HomeScore a = pavise_host::score_home(fit, world, c.opt.starts[k], c.opt);
      const pavise_host::HomeScore b = pavise_host::score_home(test, world, c.opt.starts[k], c.opt);
      std::printf("%s", row(start_names[k] + " " + joints(c.opt.starts[k]), a, &b).c_str());
    }
    return 0;
  }
  const pavise_host::HomeOptimizerResult r = pavise_host::optimize_home(*ref, world, c.opt);

  std::ostringstream md;
  md << "| home | in time / on cap, fit (seed " << c.opt.fit_seed << ") | held out (seed " << c.opt.test_seed
     << ") | mean execution of in-time throws [ms] | clearance: world / mirror [mm] |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < r.starts.size(); ++k) {
    md << row(start_names[k] + " " + joints(r.starts[k]), r.starts_fit[k],
              k < r.starts_held_out.size() ? &r.starts_held_out[k] : nullptr);
  }
  md << row("**optimised** " + joints(r.home), r.fit, c.opt.test_throws > 0 ? &r.held_out : nullptr);
  std::printf(
      "\n%s\n%zu evaluations, %.1f s. Each figure: straight segment home -> goal over the planner's goal "
      "candidates, timed by the runtime's law, FCL world + mirrored home (the ceiling for that home).\n",
      md.str().c_str(), r.evaluations, r.seconds);
  if (!r.fit.feasible) throw std::runtime_error("no feasible home found");

  cfg.erase("home_shield");
  cfg["name"] = c.name;
  std::vector<double> hj;
  for (int j = 0; j < pavise::kArmJoints; ++j) hj.push_back(r.home(j));
  cfg["home_joints"] = hj;
  cfg["other_arm"] = "mirrored_home";
  cfg["limit_profile"] = c.opt.limits.name;
  char comment[512];
  std::snprintf(comment, sizeof comment,
                "Home from `pavise optimize-home` (fit seed %llu, %zu throws; held-out seed %llu: %.1f %% of on-cap "
                "throws in time by direct segments, the ceiling for this home; search seed %llu, %zu evaluations). "
                "Goal region of %s. Parameters: docs/tables.md.",
                static_cast<unsigned long long>(c.opt.fit_seed), c.opt.fit_throws,
                static_cast<unsigned long long>(c.opt.test_seed), 100.0 * r.held_out.share(),
                static_cast<unsigned long long>(c.opt.seed), r.evaluations, ref->name);
  cfg["comment"] = comment;
  {
    std::ofstream f(out);
    f << cfg.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + out);
  }
  std::printf("config: %s\n", out.c_str());
  if (!c.json.empty()) {
    nlohmann::json j = {{"home", hj},
                        {"fit", score_json(r.fit)},
                        {"held_out", score_json(r.held_out)},
                        {"evaluations", r.evaluations},
                        {"seconds", r.seconds},
                        {"limit_profile", c.opt.limits.name}};
    j["starts"] = nlohmann::json::array();
    for (std::size_t k = 0; k < r.starts.size(); ++k) {
      j["starts"].push_back(
          {{"table", start_names[k]},
           {"fit", score_json(r.starts_fit[k])},
           {"held_out", k < r.starts_held_out.size() ? score_json(r.starts_held_out[k]) : nlohmann::json()}});
    }
    j["trace"] = nlohmann::json::array();
    for (const auto& t : r.trace) j["trace"].push_back({t.evaluation, t.best_score});
    std::ofstream f(c.json);
    f << j.dump(1) << "\n";
    if (!f) throw std::runtime_error("cannot write " + c.json);
  }
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<OptimizeHomeCli>();
  CLI::App* c = app.add_subcommand(
      "optimize-home", "Search the home configuration (7 joints) for the most on-cap throws blocked in time");
  pavise_host::HomeOptimizerOptions& p = o->opt;
  c->add_option("--name", o->name, "table name of the result (config host_tools/tables/<name>.json)");
  c->add_option("--out", o->out, "config path (default host_tools/tables/<name>.json)");
  c->add_option("--json", o->json, "also write the result (figures, trace) as JSON");
  c->add_option("--reference-table", o->reference, "table whose goal region is used (default: the default table)");
  c->add_option("--start", o->starts, "tables whose homes start the search (default: every committed table)");
  c->add_option("--start-config", o->start_configs,
                "table configs (JSON with home_joints, e.g. an earlier result) whose homes start the search too");
  c->add_option("--fit-seed", p.fit_seed, "seed of the throws searched over");
  c->add_option("--fit-throws", p.fit_throws, "throws searched over")->check(CLI::Range(1, 1000000));
  c->add_option("--test-seed", p.test_seed, "seed of the held-out throws");
  c->add_option("--test-throws", p.test_throws, "held-out throws (0: none)")->check(CLI::Range(0, 1000000));
  c->add_option("--seed", p.seed, "seed of the search");
  c->add_option("--threads", p.threads, "threads (the result is the same for any count)")->check(CLI::Range(1, 256));
  c->add_option("--evaluations", p.evaluations, "objective evaluations of the search, all starts together")
      ->check(CLI::Range(4, 1000000));
  c->add_option("--population", p.population, "CMA-ES population per generation")->check(CLI::Range(4, 1000));
  c->add_option("--sigma", p.sigma, "initial CMA-ES step [rad]")->check(CLI::Range(1e-6, 3.0));
  c->add_option("--home-margin", p.home_margin, "home clearance in the FCL world [m]")->check(CLI::Range(0.0, 0.5));
  c->add_option("--mirror-margin", p.mirror_margin, "home vs its mirror image (the other arm's home) [m]")
      ->check(CLI::Range(0.0, 0.5));
  c->add_option("--motion-mirror-margin", p.motion_mirror_margin,
                "goals and segments vs the mirrored home (on top of the 1 cm padding) [m]")
      ->check(CLI::Range(0.0, 0.5));
  c->add_option("--time-weight", p.time_weight,
                "tie-break: score = in-time share - W * mean execution time of in-time throws [1/s]")
      ->check(CLI::Range(0.0, 10.0));
  c->add_option("--limits", o->limits, "limit profile: moveit (default), urdf, or a JSON file");
  c->add_flag("--no-mirror", o->no_mirror, "one arm only: no mirrored-home constraint or checks");
  c->add_flag("--evaluate-only", o->evaluate_only, "score the start homes only (fit and held out), no search");
  c->add_option("--free-window", o->free_window,
                "the reference's free-angle window widened to indices LO HI (a goal-set study; the written config "
                "keeps the reference's own window)")
      ->expected(2);
  c->add_option("--rolls", o->rolls, "the reference's roll indices replaced (a goal-set study)");
  c->add_option("--offset-radius", o->offset_radius,
                "with --evaluate-only: the planner's goal set with the reference's direct goal states and "
                "shield-centre offsets up to R [m] (PlanOptions::shield_offset)")
      ->check(CLI::Range(0.0, pavise::kMaxShieldOffset));
  c->add_option("--cone-deg", o->cone_deg,
                "with --evaluate-only: also every lattice orientation within D deg of the ideal normal beyond the "
                "planner's +-1 neighbours, at the landing cell (a goal-set study of the blocking cone)")
      ->check(CLI::Range(0.0, 45.0));
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->callback([o]() { pavise_cli::exit_code_ref() = run(*o); });
});

}  // namespace
