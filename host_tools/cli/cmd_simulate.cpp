// `pavise simulate`: the paper's §IV protocol on the committed tables (200 seeded throws each by default), every
// plan verified independently, the baselines side by side on the same throws (OMPL RRTConnect online, the paper's
// first-candidate choice, KDL numeric IK), a Table II-style report, plots and a replay file for the 3D page.
// docs/results.md shows its output and the command that made it; docs/protocol.md states every interpretation.
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "commands.hpp"

#include "evaluation.hpp"
#include "limit_profile.hpp"
#include "replay_export.hpp"
#include "simulate_stereo.hpp"
#include "table_file.hpp"
#include "throws.hpp"

namespace {

struct SimulateOptions {
  pavise_host::EvaluationOptions eval;
  std::vector<std::string> tables;       //!< names; empty = every committed table (unless table_files are given)
  std::vector<std::string> table_files;  //!< host-side table files (gen/table_*.pvtable)
  std::string landings = "straight";     //!< the throw distribution: "straight" (§IV as written) or "cap"
  bool no_baselines = false, no_verify = false, quiet = false, no_direct_goals = false;
  std::string markdown_path, json_path, plots_dir;
  std::string export_path;  //!< replay file (JSON) of the first export_throws planned throws per table
  std::size_t export_throws = 3;
  //! "none": the paper's perfect object state; "stereo": the closed loop through the stereo sensor model
  std::string perception = "none";
  std::string limits;  //!< --limits; empty: the profile the tables were made with
  //! --ceiling-home: table configs whose home_joints give the "ceiling over homes" column
  std::vector<std::string> ceiling_homes{std::string(PAVISE_SOURCE_DIR) + "/host_tools/tables/home_opt.json"};
  bool allow_limit_mismatch = false;
  pavise_cli::StereoSimulateOptions stereo;
};

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) {
    std::fprintf(stderr, "pavise simulate: cannot write %s\n", path.c_str());
    return false;
  }
  return true;
}

int run_simulate(SimulateOptions o) {
  if (o.perception == "stereo") {
    if (!o.limits.empty() && o.limits != "moveit")
      throw std::runtime_error("--perception stereo runs with the moveit limit profile only");
    if (o.tables.size() > 1) throw std::runtime_error("--perception stereo takes one --table");
    pavise_cli::StereoSimulateOptions& s = o.stereo;
    s.loop.throws = o.eval.throws;
    s.loop.seed = o.eval.seed;
    s.loop.verify = !o.no_verify;
    s.loop.direct_goals = !o.no_direct_goals;
    s.loop.shield_offset = o.eval.shield_offset;
    // --arc full: the whole arc of starts [-alpha, alpha] (both halves), as without perception.
    if (o.eval.full_arc) s.loop.distribution.azimuth_max = -s.loop.distribution.azimuth_min;
    if (o.landings == "cap") throw std::runtime_error("--perception stereo runs the straight §IV throws only");
    s.table = o.tables.empty() ? std::string() : o.tables.front();
    s.markdown_path = o.markdown_path;
    s.json_path = o.json_path;
    s.plots_dir = o.plots_dir;
    s.export_path = o.export_path;
    s.export_throws = o.export_throws;
    s.quiet = o.quiet;
    return pavise_cli::run_simulate_stereo(s);
  }
  // Outputs are written after the whole run: refuse missing folders before it.
  pavise_cli::require_output_folder(o.markdown_path, "--markdown");
  pavise_cli::require_output_folder(o.json_path, "--json");
  pavise_cli::require_output_folder(o.export_path, "--export");
  if (!o.plots_dir.empty()) pavise_cli::require_directory(o.plots_dir, "--plots");
  std::vector<const pavise::Table*> tables;
  std::vector<std::unique_ptr<pavise_host::LoadedTable>> loaded;  // outlive the evaluation
  for (const std::string& path : o.table_files) {
    pavise_host::TableFileResult r = pavise_host::load_table_file(path);
    if (r.status != pavise::Status::kOk) {
      std::fprintf(stderr, "pavise simulate: %s (%s)\n", r.message.c_str(), pavise::status_name(r.status));
      return 2;
    }
    loaded.push_back(std::move(r.table));
  }
  o.eval.distribution.landing =
      o.landings == "cap" ? pavise_host::LandingMode::kUniformCap : pavise_host::LandingMode::kStraightAtRobot;
  if (o.landings == "cap" && o.eval.full_arc) {
    // cap draws its headings, not an arc of starts: --arc would be ignored, so it is refused.
    std::fprintf(stderr, "pavise simulate: --arc full does not apply to --landings cap (its headings span +-50 deg)\n");
    return 2;
  }
  if (o.tables.empty() && o.table_files.empty()) {
    for (std::size_t i = 0; i < pavise::table_count(); ++i) tables.push_back(pavise::table_at(i));
  } else {
    for (const std::string& name : o.tables) {
      const pavise::Table* t = pavise::find_table(name.c_str());
      if (t == nullptr) {
        std::fprintf(stderr, "pavise simulate: no table named '%s' (see gen/)\n", name.c_str());
        return 2;
      }
      tables.push_back(t);
    }
  }
  for (const auto& l : loaded) tables.push_back(&l->table);
  // The in-time figures of a table are only its own under the profile it was made with: refuse another unless asked.
  if (o.limits.empty()) {
    // The profile the tables' in-time figures were made with; a user-file profile needs its file.
    o.limits = pavise_host::table_limit_profile(*tables.front());
    for (const pavise::Table* t : tables) {
      if (pavise_host::table_limit_profile(*t) != o.limits)
        throw std::runtime_error("the tables were made with different limit profiles: give --limits");
    }
    if (o.limits != "moveit" && o.limits != "urdf")
      throw std::runtime_error("table " + std::string(tables.front()->name) + " was made with the limit profile '" +
                               o.limits + "': give its file with --limits FILE");
  }
  o.eval.limits = pavise_host::parse_limit_profile(o.limits);
  for (const pavise::Table* t : tables) {
    const std::string mismatch = pavise_host::limit_profile_mismatch(o.eval.limits, *t);
    if (mismatch.empty()) continue;
    if (!o.allow_limit_mismatch) {
      std::fprintf(stderr, "pavise simulate: %s (--allow-limit-mismatch to run anyway)\n", mismatch.c_str());
      return 2;
    }
    std::fprintf(stderr, "pavise simulate: warning: %s\n", mismatch.c_str());
  }
  for (const std::string& path : o.ceiling_homes) {
    std::ifstream in(path);
    if (!in) continue;  // no optimised home committed: no column
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.contains("home_joints")) throw std::runtime_error(path + ": no home_joints");
    pavise_host::EvaluationOptions::CeilingHome h;
    h.name = j.value("name", path);
    for (int k = 0; k < pavise::kArmJoints; ++k)
      h.home(k) = j.at("home_joints").at(static_cast<std::size_t>(k)).get<double>();
    h.mirror = j.value("other_arm", std::string()) == "mirrored_home";
    o.eval.ceiling_homes.push_back(h);
  }
  if (o.no_baselines) o.eval.ompl = o.eval.kdl = o.eval.first_candidate = o.eval.ceiling = o.eval.paper_method = false;
  if (o.no_verify) o.eval.verify = false;
  if (o.no_direct_goals) o.eval.direct_goals = false;
  o.eval.progress = !o.quiet;
  std::printf("pavise simulate: %zu throws (%s) on %zu table(s), seed %llu%s%s\n\n", o.eval.throws,
              o.landings == "cap" ? "landings uniform over the right half of the cap" : "the §IV protocol",
              tables.size(), static_cast<unsigned long long>(o.eval.seed),
              o.eval.verify ? ", every plan verified (FCL every 2 ms, limits, continuity, block)" : "",
              o.no_baselines ? "" : ", baselines side by side");
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<pavise_host::TableEvaluation> ev = pavise_host::evaluate(tables, o.eval);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string md = pavise_host::evaluation_markdown(ev, o.eval);
  std::printf("%s\n(%.1f s)\n", md.c_str(), seconds);
  if (!o.markdown_path.empty() && !write_file(o.markdown_path, md)) return 1;
  if (!o.json_path.empty() && !write_file(o.json_path, pavise_host::evaluation_json(ev, o.eval).dump(1) + "\n"))
    return 1;
  if (!o.plots_dir.empty()) {
    for (const std::string& p : pavise_host::write_evaluation_plots(ev, o.plots_dir))
      std::printf("plot: %s\n", p.c_str());
  }
  if (!o.export_path.empty()) {
    // Re-plans the first planned throws of each table (plan_block is deterministic) for the replay page.
    std::vector<pavise_host::ReplayThrow> replay;
    for (std::size_t k = 0; k < ev.size(); ++k) {
      std::size_t taken = 0;
      for (const pavise_host::ThrowRecord& r : ev[k].records) {
        if (!r.planned || taken >= o.export_throws) continue;
        pavise_host::ReplayThrow rt;
        rt.table = tables[k];
        rt.th = r.th;
        pavise::plan_block(*tables[k], r.th.start, o.eval.plan_options(*tables[k]), &rt.plan);
        rt.plan_us = r.plan_us;
        replay.push_back(rt);
        ++taken;
      }
    }
    if (!write_file(o.export_path, pavise_host::replay_json(replay, 0.01, &pavise::default_table()).dump() + "\n"))
      return 1;
    std::printf("replay file: %s (%zu throws)\n", o.export_path.c_str(), replay.size());
  }
  // A failed verification is a failed run: the report says which throws.
  for (const pavise_host::TableEvaluation& t : ev) {
    for (const pavise_host::ThrowRecord& r : t.records) {
      if (o.eval.verify && r.planned && !r.verified) {
        std::fprintf(stderr, "pavise simulate: %s throw %llu failed verification: %s\n", t.table.c_str(),
                     static_cast<unsigned long long>(r.index), r.verify_failure.c_str());
        return 1;
      }
      if (o.eval.verify && r.pm_planned && !r.pm_verified) {
        std::fprintf(stderr, "pavise simulate: %s throw %llu: the paper's-method plan failed verification\n",
                     t.table.c_str(), static_cast<unsigned long long>(r.index));
        return 1;
      }
    }
  }
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* c = app.add_subcommand("simulate", "The paper's §IV protocol: Table II, verification, baselines, plots");
  c->add_option("--throws", o->eval.throws, "throws per table")->check(CLI::Range(1, 1000000));
  c->add_option("--seed", o->eval.seed, "seed of the throw sequence (the same throws for every table)");
  c->add_option("--table", o->tables, "table name(s), e.g. home_070 (default: every committed table)");
  c->add_option("--table-file", o->table_files,
                "host-side table file(s) (gen/table_*.pvtable), checked by validate_table and check_table_integrity "
                "before use; with no --table only these are run");
  c->add_option("--landings", o->landings,
                "straight: §IV as written (the object flies at the robot); cap: landings uniform over the right half "
                "of the cap, horizontal headings and arrival elevations uniform in +-50 deg (docs/protocol.md)")
      ->check(CLI::IsMember({"straight", "cap"}));
  c->add_option("--repeats", o->eval.timing_repeats, "timed runtime calls are repeated; the median is kept")
      ->check(CLI::Range(1, 1000));
  c->add_flag("--no-baselines", o->no_baselines, "skip OMPL, first-candidate and KDL baselines");
  c->add_flag("--no-verify", o->no_verify, "skip the independent verification of the plans");
  c->add_flag("--no-direct-goals", o->no_direct_goals,
              "plan on the table's own goal window only (not its committed direct goal states)");
  c->add_option("--shield-offset", o->eval.shield_offset,
                "shield-centre offsets up to R [m] where the direct goal states allow them (0: centred goals only)")
      ->check(CLI::Range(0.0, pavise::kMaxShieldOffset));
  c->add_option_function<std::string>(
       "--arc", [o](const std::string& a) { o->eval.full_arc = a == "full"; },
       "right: the paper's right half [-alpha, 0] (default); full: [-alpha, alpha], both halves of the cap")
      ->check(CLI::IsMember({"right", "full"}));
  c->add_option("--ompl-time-cap", o->eval.ompl_time_cap, "wall-clock cap per OMPL RRTConnect call [s]")
      ->check(CLI::PositiveNumber);
  c->add_option("--markdown", o->markdown_path, "also write the report tables to this file");
  c->add_option("--json", o->json_path, "write every throw's measurements as JSON");
  c->add_option("--plots", o->plots_dir,
                "write the SVG plots (latency, execution; all homes and per table) into this directory");
  c->add_option("--export", o->export_path,
                "write a replay file (JSON) for the 3D replay page (stereo: the blocker's replanned throws)");
  c->add_option("--export-throws", o->export_throws,
                "planned throws per table in the replay file (stereo: replanned throws)")
      ->check(CLI::Range(1, 1000));
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->add_option("--limits", o->limits,
                "limit profile every plan is timed and verified with (default: the tables' own): moveit, urdf (URDF "
                "velocities, MoveIt "
                "accelerations), or a JSON file {name, max_velocity[7], max_acceleration[7]}");
  c->add_option("--ceiling-home", o->ceiling_homes,
                "table configs (JSON with home_joints) for the ceiling-over-homes column (default "
                "host_tools/tables/home_opt.json when present)");
  c->add_flag("--allow-limit-mismatch", o->allow_limit_mismatch,
              "run although the profile differs from the one a table was made with (refused otherwise)");
  // The closed loop (docs/blocker.md, "Closed-loop evaluation").
  c->add_option("--perception", o->perception,
                "none: plan from the true object state (the paper); stereo: the closed loop through the stereo sensor "
                "model, policies (a)-(d)")
      ->check(CLI::IsMember({"none", "stereo"}));
  pavise_host::StereoSensorOptions& so = o->stereo.loop.sensor;
  c->add_option("--rate", so.rate, "stereo: frames per second [Hz]")->check(CLI::Range(1.0, 10000.0));
  c->add_option("--latency", so.latency, "stereo: capture-to-arrival latency [s]")->check(CLI::Range(0.0, 1.0));
  c->add_option("--noise-scale", so.noise_scale, "stereo: multiplies the noise standard deviations")
      ->check(CLI::Range(0.0, 100.0));
  c->add_option("--outlier-rate", so.outlier_rate, "stereo: probability of an outlier measurement")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--detection-range", so.detection_range, "stereo: range of the first detection [m]")
      ->check(CLI::Range(0.5, 100.0));
  c->add_option("--noise-sweep", o->stereo.noise_sweep,
                "stereo: also run at these noise scales (blocked share table and plot), e.g. 0.5 1 2 4")
      ->check(CLI::Range(0.0, 100.0));
  pavise::BlockerOptions& bo = o->stereo.loop.blocker;
  c->add_option("--start-std", bo.start_time_std,
                "stereo: the blocker starts the arm once the landing time's std is at most this [s]")
      ->check(CLI::Range(1e-6, 10.0));
  c->add_option("--replan-fraction", bo.replan_radius_fraction,
                "stereo: the blocker replans only for a landing change beyond this fraction of the disc radius")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--replan-sigma", bo.replan_sigma,
                "stereo: ... and beyond this many std of the estimate along the change")
      ->check(CLI::Range(0.0, 10.0));
  c->add_option("--side-sigma", bo.side_sigma,
                "stereo: with two arms, the blocker defers a start while the landing's y is within this many std of "
                "the middle (0: never)")
      ->check(CLI::Range(0.0, 10.0));
  c->add_option("--side-slack", bo.side_slack,
                "stereo: ... as long as the plan is at rest this long before the estimated arrival [s] (negative: "
                "late by less)")
      ->check(CLI::Range(-3.0, 1.0));
  c->add_option("--reaction-latency", bo.reaction_latency, "stereo: the blocker's reaction latency [s]")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--export-measurements", o->stereo.export_measurements,
                "stereo: write one throw's measurement stream (JSON lines for pavise track)");
  c->add_option("--export-throw", o->stereo.export_throw, "stereo: index of the exported throw in the sequence");
  c->callback([o]() { pavise_cli::exit_code_ref() = run_simulate(*o); });
});

}  // namespace
