// `pavise survey-free-angles`: which free angles (upper-arm roll) reach the goal region collision free. Used to
// choose a table's free-angle window (docs/tables.md): the generator covers only a window, the coverage map
// measures the cost of that choice. With --mount-offset it answers the same for another shield mount (the disc
// centre that far ahead of the tool frame along tool x, normal still along tool x), for the parameter study of
// docs/tables.md: the runtime IK is built for the URDF's mount, so the goal pose is moved back along its normal by
// the difference (same wrist pose, same configuration) and FCL checks the robot with the disc where that mount puts it.
#include <pavise/ctmp/lattice.hpp>
#include <pavise/ik.hpp>
#include <pavise/robot.hpp>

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
  int stride = 3;  // every stride-th position cell
  int window = 3;  // free-angle indices per window for the suggestion
  int threads = 2;
  double mount_offset = pavise::pr2::kShieldMountPosition[0];  // [m] disc centre ahead of the tool frame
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
  const double d0 = pavise::pr2::kShieldMountPosition[0];
  const bool default_mount = o.mount_offset == d0;
  if (pavise::pr2::kShieldMountPosition[1] != 0.0 || pavise::pr2::kShieldMountPosition[2] != 0.0 ||
      pavise::pr2::kShieldMountRotation[0] != 1.0 || pavise::pr2::kShieldMountRotation[4] != 1.0 ||
      pavise::pr2::kShieldMountRotation[8] != 1.0) {
    std::fprintf(stderr, "survey-free-angles: --mount-offset assumes the URDF mount is a pure offset along tool x\n");
    return 2;
  }
  pavise_host::CollisionWorldOptions wo;
  if (!default_mount) {
    Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
    mount.translation() = Eigen::Vector3d(o.mount_offset, 0.0, 0.0);
    wo.joint_origins["shield_joint"] = mount;
  }
  pavise_host::CollisionWorld world{wo};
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
          // The URDF-mount shield pose whose wrist pose puts the studied mount's disc at this state's pose.
          pose.position -= (o.mount_offset - d0) * pose.rotation.col(0);
          if (pavise::ik_selected(pose, fa, &q) != pavise::Status::kOk) continue;
          if (world.is_valid(q)) valid[static_cast<std::size_t>(f)]++;
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  nlohmann::json out;
  out["sampled_states_per_free_angle"] = sample.size();
  out["mount_offset"] = o.mount_offset;
  nlohmann::json rows = nlohmann::json::array();
  int best = 0, best_sum = -1;
  for (int f = 0; f < n_free; ++f) {
    rows.push_back({{"index", f},
                    {"free_angle", pavise::axis_value(spec.axis[pavise::kAxisFree], f)},
                    {"valid", valid[static_cast<std::size_t>(f)].load()}});
    if (f + o.window <= n_free) {
      int sum = 0;
      for (int g = f; g < f + o.window; ++g) sum += valid[static_cast<std::size_t>(g)].load();
      if (sum > best_sum) best_sum = sum, best = f;
    }
  }
  out["per_free_angle"] = rows;
  out["best_window"] = {best, best + o.window - 1};
  out["best_window_valid"] = best_sum;
  long total = 0;
  for (const auto& v : valid) total += v.load();
  out["all_free_angles_valid"] = total;
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}

const bool registered = pavise_cli::add([](CLI::App& app) {
  auto o = std::make_shared<SurveyOptions>();
  CLI::App* c = app.add_subcommand("survey-free-angles", "Valid goal states per free-angle index (JSON)");
  c->add_option("--stride", o->stride, "subsample the goal region's states")->check(CLI::Range(1, 1000000));
  c->add_option("--window", o->window, "window width for the suggested free-angle range")->check(CLI::Range(1, 102));
  c->add_option("--threads", o->threads, "worker threads")->check(CLI::Range(1, 64));
  c->add_option("--mount-offset", o->mount_offset,
                "study another shield mount: disc centre this far ahead of the tool frame along tool x [m]")
      ->check(CLI::Range(0.0, 0.5));
  c->callback([o]() { pavise_cli::exit_code_ref() = run_survey(*o); });
});

}  // namespace
