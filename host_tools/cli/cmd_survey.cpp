// `pavise survey-free-angles`: which free angles (upper-arm roll) reach the goal region collision free. Used to
// choose a table's free-angle window (docs/tables.md): the generator covers only a window, the coverage map
// measures the cost of that choice.
#include <pavise/ik.hpp>
#include <pavise/lattice.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "collision_world.hpp"
#include "commands.hpp"
#include "ctmp_preprocess.hpp"

namespace {

struct SurveyOptions {
  int stride = 3;        // every stride-th position cell
  int window = 3;        // free-angle indices per window for the suggestion
  int threads = 2;
};

int run_survey(const SurveyOptions& o) {
  const pavise::LatticeSpec spec = pavise::paper_lattice_spec();
  pavise::CapGoalParams p;
  p.yaw_first = 33;  // -30 deg
  p.yaw_length = 5;
  p.pitch_min = 3;
  p.pitch_max = 15;
  p.free_min = 0;
  p.free_max = 0;
  pavise::CapGoalRegion region;
  if (pavise::make_cap_goal_region(spec, p, &region) != pavise::Status::kOk) return 2;
  // Position cells x orientations of G_S at free index 0, subsampled; then every free index for each.
  std::vector<pavise::LatticeState> base = pavise_host::enumerate_cap_goal_states(region);
  std::vector<pavise::LatticeState> sample;
  for (std::size_t k = 0; k < base.size(); k += static_cast<std::size_t>(o.stride)) sample.push_back(base[k]);
  pavise_host::CollisionWorld world{pavise_host::CollisionWorldOptions{}};
  const int n_free = spec.axis[pavise::kAxisFree].count;
  std::vector<std::atomic<int>> valid(static_cast<std::size_t>(n_free));
  for (auto& v : valid) v = 0;
  std::vector<std::thread> pool;
  for (int t = 0; t < o.threads; ++t) {
    pool.emplace_back([&, t]() {
      for (std::size_t k = static_cast<std::size_t>(t); k < sample.size(); k += static_cast<std::size_t>(o.threads)) {
        for (int f = 0; f < n_free; ++f) {
          pavise::LatticeState s = sample[k];
          s.i[pavise::kAxisFree] = static_cast<std::int16_t>(f);
          pavise::Pose pose;
          double fa;
          pavise::JointVector q;
          if (pavise::state_to_pose(spec, s, &pose, &fa) != pavise::Status::kOk) continue;
          if (pavise::ik_selected(pose, fa, q) != pavise::Status::kOk) continue;
          if (world.is_valid(q)) valid[static_cast<std::size_t>(f)]++;
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  nlohmann::json out;
  out["sampled_states_per_free_angle"] = sample.size();
  nlohmann::json rows = nlohmann::json::array();
  int best = 0, best_sum = -1;
  for (int f = 0; f < n_free; ++f) {
    rows.push_back({{"index", f}, {"free_angle", pavise::axis_value(spec.axis[pavise::kAxisFree], f)},
                    {"valid", valid[static_cast<std::size_t>(f)].load()}});
    if (f + o.window <= n_free) {
      int sum = 0;
      for (int g = f; g < f + o.window; ++g) sum += valid[static_cast<std::size_t>(g)].load();
      if (sum > best_sum) best_sum = sum, best = f;
    }
  }
  out["per_free_angle"] = rows;
  out["best_window"] = {best, best + o.window - 1};
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<SurveyOptions>();
  CLI::App* c = app.add_subcommand("survey-free-angles", "Valid goal states per free-angle index (JSON)");
  c->add_option("--stride", o->stride, "subsample the goal region's states");
  c->add_option("--window", o->window, "window width for the suggested free-angle range");
  c->add_option("--threads", o->threads, "worker threads");
  c->callback([o]() { pavise_cli::exit_code_ref() = run_survey(*o); });
});

}  // namespace
