#include "simulate_stereo.hpp"

#include <pavise/tables.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "commands.hpp"
#include "replay_export.hpp"
#include "svg_plot.hpp"

namespace pavise_cli {
namespace {

const char* const kColours[pavise_host::kPolicyCount] = {"#1f77b4", "#d62728", "#ff7f0e", "#2ca02c"};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

nlohmann::json outcomes_json(const std::vector<pavise_host::ClosedLoopThrow>& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const pavise_host::ClosedLoopThrow& t : r) {
    nlohmann::json j = {{"index", t.th.index}, {"on_cap", t.on_cap}};
    if (t.on_cap) {
      j["arrival"] = t.arrival;
      j["measurements"] = t.measurements;
      j["detection_time"] = t.detection_time;
      for (int p = 0; p < pavise_host::kPolicyCount; ++p) {
        const pavise_host::PolicyOutcome& o = t.policy[p];
        j[pavise_host::policy_name(static_cast<pavise_host::Policy>(p))] = {
            {"moved", o.moved},
            {"arm", o.arm == pavise::Arm::kLeft ? "left" : "right"},
            {"blocked", o.blocked},
            {"in_time", o.in_time},
            {"replans", o.replans},
            {"verified", o.verified},
            {"failure", o.verify_failure},
            {"status", pavise::to_string(o.status)},
            {"start_time", o.start_time},
            {"end_time", o.end_time},
            {"crossing_distance",
             std::isfinite(o.crossing_distance) ? nlohmann::json(o.crossing_distance) : nlohmann::json(nullptr)},
            {"crossing_time", o.crossing_time}};
      }
    }
    a.push_back(j);
  }
  return a;
}

// The landing error of the blocker's estimates and their predicted sigma, RMS per bin of time to impact.
std::string landing_error_svg(const std::vector<pavise_host::ClosedLoopThrow>& r) {
  constexpr double kBin = 0.05;  // [s]
  std::vector<double> se, ss, n;
  for (const pavise_host::ClosedLoopThrow& t : r) {
    for (const pavise_host::EstimateSample& e : t.estimates) {
      if (!(e.time_to_impact >= 0.0)) continue;
      const std::size_t b = static_cast<std::size_t>(e.time_to_impact / kBin);
      if (b >= se.size()) se.resize(b + 1, 0.0), ss.resize(b + 1, 0.0), n.resize(b + 1, 0.0);
      se[b] += e.error * e.error;
      ss[b] += e.sigma * e.sigma;
      n[b] += 1.0;
    }
  }
  pavise_host::LineSeries err{"RMS landing error (estimate vs true landing)", "#d62728", {}, {}, false};
  pavise_host::LineSeries sig{"RMS predicted sigma (sqrt trace of the landing covariance)", "#1f77b4", {}, {}, true};
  for (std::size_t b = 0; b < n.size(); ++b) {
    if (n[b] < 5) continue;  // too few estimates for an RMS
    const double x = (static_cast<double>(b) + 0.5) * kBin;
    err.x.push_back(x);
    err.y.push_back(std::sqrt(se[b] / n[b]));
    sig.x.push_back(x);
    sig.y.push_back(std::sqrt(ss[b] / n[b]));
  }
  pavise_host::LineSpec spec;
  spec.title = "Blocker: landing estimate error and its predicted sigma";
  spec.x_label = "time to impact [s] (bins of 50 ms)";
  spec.y_label = "landing point error [m]";
  spec.log_y = true;
  spec.x_min = 0.0;
  return pavise_host::line_svg(spec, {err, sig});
}

}  // namespace

int run_simulate_stereo(const StereoSimulateOptions& in) {
  StereoSimulateOptions o = in;
  require_output_folder(o.markdown_path, "--markdown");
  require_output_folder(o.json_path, "--json");
  require_output_folder(o.export_measurements, "--export-measurements");
  require_output_folder(o.export_path, "--export");
  if (!o.plots_dir.empty()) require_directory(o.plots_dir, "--plots");
  const pavise::Table* table = o.table.empty() ? &pavise::default_table() : pavise::find_table(o.table.c_str());
  if (table == nullptr) {
    std::fprintf(stderr, "pavise simulate: no table named '%s' (see gen/)\n", o.table.c_str());
    return 2;
  }
  o.loop.progress = !o.quiet;
  o.loop.record_estimates = !o.plots_dir.empty() || !o.export_path.empty();
  o.loop.keep_chains = !o.export_path.empty();
  if (!o.export_measurements.empty()) {
    // One throw's measurement stream, as `pavise track` reads it.
    if (o.export_throw >= o.loop.throws) throw std::runtime_error("--export-throw must be below --throws");
    pavise_host::ThrowSampler sampler(o.loop.seed);
    pavise_host::Throw th;
    for (std::size_t k = 0; k <= o.export_throw; ++k) th = sampler.next();
    const pavise::LandingPrediction truth = pavise::predict_landing(th.start, pavise::default_surface());
    pavise_host::StereoSensorOptions so = o.loop.sensor;
    so.seed = pavise_host::sensor_seed(o.loop.seed, th.index);
    const double t_end = truth.has_landing ? truth.time : th.aimed_time;
    std::string text;
    for (const pavise_host::StereoMeasurement& m : pavise_host::stereo_measurements(so, th.start, t_end)) {
      const pavise::Mat3& c = m.measurement.covariance;
      const nlohmann::json j = {
          {"t", m.measurement.time},
          {"p", {m.measurement.position.x(), m.measurement.position.y(), m.measurement.position.z()}},
          {"cov", {{c(0, 0), c(0, 1), c(0, 2)}, {c(1, 0), c(1, 1), c(1, 2)}, {c(2, 0), c(2, 1), c(2, 2)}}},
          {"now", m.arrival_time},
          {"true", {m.true_position.x(), m.true_position.y(), m.true_position.z()}},
          {"outlier", m.outlier}};
      text += j.dump() + "\n";
    }
    write_text(o.export_measurements, text);
    std::printf("measurements of throw %zu: %s (true landing %s at t = %.4f s)\n", o.export_throw,
                o.export_measurements.c_str(), pavise::to_string(truth.status), truth.time);
  }
  std::printf(
      "pavise simulate --perception stereo: %zu throws of the §IV protocol on %s, seed %llu; policies (a)-(d) on the "
      "same throws and noise draws, every executed chain verified (FCL every 2 ms, limits, continuity at splices)\n\n",
      o.loop.throws, table->name, static_cast<unsigned long long>(o.loop.seed));
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<pavise_host::ClosedLoopThrow> r = pavise_host::run_closed_loop(*table, o.loop);
  std::string md = pavise_host::closed_loop_markdown(r, o.loop, table->name);
  // The sweep: the same throws and draws at each noise scale.
  pavise_host::LineSpec sweep_spec;
  std::vector<pavise_host::LineSeries> sweep(pavise_host::kPolicyCount);
  if (!o.noise_sweep.empty()) {
    md += "\nBlocked share against the noise scale (same throws, same draws scaled):\n\n| noise scale |";
    for (int p = 0; p < pavise_host::kPolicyCount; ++p) {
      md += std::string(" ") + pavise_host::policy_name(static_cast<pavise_host::Policy>(p)) + " |";
      sweep[p].name = pavise_host::policy_label(static_cast<pavise_host::Policy>(p));
      sweep[p].colour = kColours[p];
    }
    md += "\n|---|---|---|---|---|\n";
    for (double scale : o.noise_sweep) {
      pavise_host::ClosedLoopOptions so = o.loop;
      so.sensor.noise_scale = scale;
      so.record_estimates = false;
      const auto s = pavise_host::summarise(pavise_host::run_closed_loop(*table, so));
      char buf[64];
      std::snprintf(buf, sizeof buf, "| %g |", scale);
      md += buf;
      for (int p = 0; p < pavise_host::kPolicyCount; ++p) {
        std::snprintf(buf, sizeof buf, " %.1f %%%s |", 100.0 * s[p].blocked_share(),
                      s[p].verify_failures ? " (verification failures!)" : "");
        md += buf;
        sweep[p].x.push_back(scale);
        sweep[p].y.push_back(100.0 * s[p].blocked_share());
      }
      md += "\n";
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s\n(%.1f s)\n", md.c_str(), seconds);
  if (!o.markdown_path.empty()) write_text(o.markdown_path, md);
  if (!o.json_path.empty()) write_text(o.json_path, outcomes_json(r).dump(1) + "\n");
  if (!o.export_path.empty()) {
    // The replay page's file: the blocker's throws that replanned at least once (the predicted landing moving, the
    // shield changing course), the first export_throws of them.
    std::vector<pavise_host::ReplayClosedLoopThrow> replay;
    for (const pavise_host::ClosedLoopThrow& t : r) {
      if (replay.size() >= o.export_throws) break;
      if (t.on_cap && t.policy[static_cast<int>(pavise_host::Policy::kBlocker)].replans > 0)
        replay.push_back(pavise_host::ReplayClosedLoopThrow{table, &t});
    }
    write_text(o.export_path, pavise_host::replay_closed_loop_json(replay, 0.01, table).dump() + "\n");
    std::printf("replay file: %s (%zu of the blocker's replanned throws)\n", o.export_path.c_str(), replay.size());
  }
  if (!o.plots_dir.empty()) {
    const std::string p1 = o.plots_dir + "/closed_loop_landing_error.svg";
    write_text(p1, landing_error_svg(r));
    std::printf("plot: %s\n", p1.c_str());
    if (!o.noise_sweep.empty()) {
      sweep_spec.title = "Blocked share against stereo noise scale";
      sweep_spec.x_label = "noise scale (1 = the default stereo model)";
      sweep_spec.y_label = "blocked [% of on-cap throws]";
      sweep_spec.y_min = 0.0;
      sweep_spec.y_max = 100.0;
      const std::string p2 = o.plots_dir + "/closed_loop_noise.svg";
      write_text(p2, pavise_host::line_svg(sweep_spec, sweep));
      std::printf("plot: %s\n", p2.c_str());
    }
  }
  // A failed verification is a failed run.
  for (const pavise_host::ClosedLoopThrow& t : r) {
    for (int p = 0; p < pavise_host::kPolicyCount; ++p) {
      if (t.policy[p].moved && !t.policy[p].verified) {
        std::fprintf(stderr, "pavise simulate: throw %llu, policy %s: executed chain failed verification: %s\n",
                     static_cast<unsigned long long>(t.th.index),
                     pavise_host::policy_name(static_cast<pavise_host::Policy>(p)), t.policy[p].verify_failure.c_str());
        return 1;
      }
    }
  }
  return 0;
}

}  // namespace pavise_cli
