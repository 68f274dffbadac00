// `pavise track [--input FILE.jsonl] [--table NAME] [--latency S] [--sigma M]`: one throw's measurement stream through
// pavise::Blocker (docs/blocker.md). Input lines {"t": s, "p": [x, y, z]} in capture order, optionally "cov" (3x3
// [m^2], nested or 9 numbers row-major) and "now" (when the measurement is processed [s]; default t + --latency).
// Without "cov" the covariance is --sigma^2 I when given, else the stereo sensor model's at that point (default
// camera and noise, docs/estimation.md). Prints one JSON line per input line (the update: statuses, the filter's
// estimate, the landing with its uncertainty, whether the plan changed, update_us measured with steady_clock), then
// the executed trajectory sampled every 10 ms: {"samples": [{"t", "q", "qd"}], "motions": [...], "replans"}.
#include <pavise/blocker.hpp>
#include <pavise/tables.hpp>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "closed_loop.hpp"
#include "commands.hpp"
#include "stereo_sensor.hpp"

namespace {

struct TrackOptions {
  std::string table;
  std::string input = "-";
  double latency = 0.020;  // [s] the stereo model's default
  double sigma = 0.0;      // [m] 0: the stereo model's covariance
  double step = 0.01;      // [s]
};

const char* action_name(pavise::BlockerAction a) {
  switch (a) {
    case pavise::BlockerAction::kNone:
      return "none";
    case pavise::BlockerAction::kStarted:
      return "started";
    case pavise::BlockerAction::kReplanned:
      return "replanned";
    case pavise::BlockerAction::kPlanFailed:
      return "plan_failed";
    case pavise::BlockerAction::kDeferred:
      return "deferred";
  }
  return "unknown";
}

const char* phase_name(pavise::BlockerPhase p) {
  switch (p) {
    case pavise::BlockerPhase::kWaiting:
      return "waiting";
    case pavise::BlockerPhase::kMoving:
      return "moving";
    case pavise::BlockerPhase::kFinal:
      return "final";
  }
  return "unknown";
}

nlohmann::json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(v(k));
  return a;
}

pavise::Vec3 vec3_field(const nlohmann::json& j, const char* name) {
  const nlohmann::json& a = j.at(name);
  if (!a.is_array() || a.size() != 3) throw std::invalid_argument(std::string("\"") + name + "\" needs 3 numbers");
  return pavise::Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

pavise::Mat3 cov_field(const nlohmann::json& a) {
  pavise::Mat3 c;
  if (a.is_array() && a.size() == 9) {
    for (int k = 0; k < 9; ++k) c(k / 3, k % 3) = a[static_cast<std::size_t>(k)].get<double>();
  } else if (a.is_array() && a.size() == 3) {
    for (int r = 0; r < 3; ++r) {
      const nlohmann::json& row = a[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.size() != 3) throw std::invalid_argument("\"cov\" needs 3 rows of 3 numbers");
      for (int k = 0; k < 3; ++k) c(r, k) = row[static_cast<std::size_t>(k)].get<double>();
    }
  } else {
    throw std::invalid_argument("\"cov\" needs 3x3 or 9 numbers");
  }
  return c;
}

nlohmann::json landing_json(const pavise::LandingEstimate& l) {
  nlohmann::json j = {{"status", pavise::to_string(l.status)}, {"on_cap", l.on_cap}};
  if (l.has_landing) {
    j["time"] = l.time;
    j["point"] = vec(l.point);
  }
  if (l.has_covariance) {
    j["time_std"] = l.time_std;
    const Eigen::SelfAdjointEigenSolver<pavise::Mat2> es(l.tangent_covariance, Eigen::EigenvaluesOnly);
    // The tangent-plane standard deviations along the principal axes, larger first [m].
    j["tangent_std"] = {std::sqrt(std::fmax(0.0, es.eigenvalues()(1))), std::sqrt(std::fmax(0.0, es.eigenvalues()(0)))};
    nlohmann::json c = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) c.push_back(vec(l.point_covariance.row(r).transpose()));
    j["point_covariance"] = c;
  }
  return j;
}

int run_track(const TrackOptions& o) {
  const pavise::Table* table = o.table.empty() ? &pavise::default_table() : pavise::find_table(o.table.c_str());
  if (table == nullptr) {
    std::fprintf(stderr, "pavise track: no table named '%s'\n", o.table.c_str());
    return 2;
  }
  static pavise::Planner planner;
  if (planner.setup(*table) != pavise::Status::kOk) {
    std::fprintf(stderr, "pavise track: table '%s' does not set up\n", table->name);
    return 2;
  }
  auto blocker = std::make_unique<pavise::Blocker>();
  if (blocker->setup(&planner) != pavise::Status::kOk) {
    std::fprintf(stderr, "pavise track: the blocker does not set up\n");
    return 2;
  }
  std::ifstream file;
  if (o.input != "-") {
    file.open(o.input);
    if (!file) {
      std::fprintf(stderr, "pavise track: cannot read %s\n", o.input.c_str());
      return 2;
    }
  }
  std::istream& in = o.input == "-" ? std::cin : file;
  const pavise_host::StereoSensorOptions sensor;
  pavise_host::ExecutedChain chain;
  chain.home = planner.home();
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json out;
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      pavise::Measurement m;
      m.time = j.at("t").get<double>();
      m.position = vec3_field(j, "p");
      if (j.contains("cov"))
        m.covariance = cov_field(j.at("cov"));
      else if (o.sigma > 0.0)
        m.covariance = pavise::Mat3::Identity() * (o.sigma * o.sigma);
      else
        m.covariance = pavise_host::stereo_covariance(sensor, m.position);
      const double now = j.contains("now") ? j.at("now").get<double>() : m.time + o.latency;
      pavise::BlockerUpdate u;
      const auto t0 = std::chrono::steady_clock::now();
      blocker->update(m, now, &u);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      if (u.plan_changed) {
        const pavise::BlockerMotion bm = blocker->current();
        pavise_host::ExecutedMotion em;
        em.start = bm.start;
        em.is_plan = bm.motion.path != nullptr;
        if (em.is_plan)
          em.plan = *bm.motion.path;
        else if (bm.motion.transition != nullptr)
          em.transition = *bm.motion.transition;
        em.arm = bm.motion.arm;
        if (chain.motions.empty()) {
          chain.arm = em.arm;
          chain.home = planner.home(em.arm);
        }
        chain.motions.push_back(em);
      }
      out = {{"line", lineno},
             {"t", m.time},
             {"now", now},
             {"status", pavise::to_string(u.status)},
             {"filter_status", pavise::to_string(u.filter_status)},
             {"action", action_name(u.action)},
             {"plan_status", pavise::to_string(u.plan_status)},
             {"phase", phase_name(u.phase)},
             {"plan_changed", u.plan_changed},
             {"replans", blocker->replans()},
             {"landing_change", u.landing_change},
             {"change_std", u.change_std},
             {"execution_time", blocker->execution_time()},
             {"update_us", us}};
      const pavise::BallisticFilter& f = blocker->filter();
      if (f.phase() == pavise::TrackPhase::kTracking) {
        out["estimate"] = {{"time", f.last_time()},
                           {"p", vec(f.mean().head<3>())},
                           {"v", vec(f.mean().tail<3>())},
                           {"position_std", vec(f.covariance().diagonal().head<3>().cwiseSqrt())},
                           {"velocity_std", vec(f.covariance().diagonal().tail<3>().cwiseSqrt())}};
      } else {
        out["estimate"] = nullptr;
      }
      out["landing"] = landing_json(u.landing);
    } catch (const std::exception& e) {
      out = {{"line", lineno},
             {"status", "invalid_input"},
             {"message", std::string("line ") + std::to_string(lineno) + ": " + e.what()}};
    }
    std::cout << out.dump() << '\n';
  }
  // The executed trajectory: from the first motion's start to the shield at its final goal at rest.
  nlohmann::json samples = nlohmann::json::array(), motions = nlohmann::json::array();
  for (const pavise_host::ExecutedMotion& m : chain.motions) {
    motions.push_back({{"start", m.start}, {"kind", m.is_plan ? "plan" : "transition"}, {"duration", m.duration()}});
  }
  if (chain.moved()) {
    const double a = chain.motions.front().start, b = chain.end_time();
    const std::size_t n = static_cast<std::size_t>(std::ceil((b - a) / o.step - 1e-9));
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = k == n ? b : a + static_cast<double>(k) * o.step;
      pavise::TrajectorySample s;
      chain.sample(t, &s);
      samples.push_back({{"t", t}, {"q", vec(s.position)}, {"qd", vec(s.velocity)}});
    }
  }
  const nlohmann::json end = {
      {"samples", samples}, {"motions", motions}, {"replans", blocker->replans()}, {"home", vec(planner.home())}};
  std::cout << end.dump() << '\n';
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* c = app.add_subcommand(
      "track", "One throw's measurements {\"t\", \"p\"[, \"cov\", \"now\"]} through the Blocker -> JSON lines");
  c->add_option("--input", o->input, "JSON lines file, or - for stdin (the default)");
  c->add_option("--table", o->table, "table name (default: the default table)");
  c->add_option("--latency", o->latency, "a line without \"now\" is processed at t + this [s]")
      ->check(CLI::Range(0.0, 10.0));
  c->add_option("--sigma", o->sigma,
                "isotropic measurement standard deviation [m] for lines without \"cov\" (default: the stereo model's "
                "covariance at the point)")
      ->check(CLI::Range(0.0, 1000.0));
  c->callback([o]() { pavise_cli::exit_code_ref() = run_track(*o); });
});

}  // namespace
