// The table generator: G_S, the robot oracle (runtime IK + FCL collision world), CTMP preprocessing, the exact
// lookup index, an end-to-end re-verification through the runtime's own lookup and greedy walk, and emission.
#include "generator.hpp"

#include <pavise/greedy_search.hpp>
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>

#include "collision_world.hpp"
#include "ctmp_preprocess.hpp"
#include "emit_constants.hpp"
#include "hash.hpp"
#include "home_planner_hook.hpp"
#include "progress.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace pavise_host {

using pavise::JointVector;
using pavise::LatticeState;
using pavise::Status;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr const char* kGeneratorVersion = "pavise-generate 1";

// ---------------------------------------------------------------------------------------------------------------
// Joint-space helpers shared by every check: continuous joints take the short way, exactly as the runtime
// planner unwraps consecutive waypoints.
using pavise::robot::unwrap_toward;

Status state_joints(const pavise::LatticeSpec& spec, const LatticeState& s, JointVector* q) {
  pavise::Pose pose;
  double fa = 0.0;
  const Status st = pavise::state_to_pose(spec, s, &pose, &fa);
  if (st != Status::kOk) return st;
  return pavise::ik_selected(pose, fa, *q);
}

int yaw_index(int deg) { return ((deg / 10) % 36 + 36) % 36; }
int pitch_index(int deg) { return (deg + 90) / 10; }

// f(k) for k in [0, n) on `threads` threads, interleaved: each index is computed by exactly one thread, into its
// own slot, so results do not depend on the thread count. Small jobs stay on the calling thread.
template <typename F>
void parallel_for(std::size_t n, int threads, F f) {
  threads = std::max(1, threads);
  if (threads == 1 || n < 256) {
    for (std::size_t k = 0; k < n; ++k) f(k);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t]() {
      for (std::size_t k = static_cast<std::size_t>(t); k < n; k += static_cast<std::size_t>(threads)) f(k);
    });
  }
  for (auto& th : pool) th.join();
}

// Counts finished jobs across threads and redraws a progress bar every `every` of them.
class SharedProgress {
 public:
  SharedProgress(ProgressBar& bar, std::size_t every) : bar_(bar), every_(every) {}
  void tick() {
    const std::size_t n = done_.fetch_add(1) + 1;
    if (n % every_ == 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      bar_.update(n);
    }
  }

 private:
  ProgressBar& bar_;
  std::size_t every_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
};

// ---------------------------------------------------------------------------------------------------------------
// The robot oracle. valid() and edge_ok() are pure functions of the states (IK is deterministic, the collision
// world immutable), so batches can be split over threads without changing any answer.
class RobotOracle final : public CtmpOracle {
 public:
  RobotOracle(const pavise::LatticeSpec& spec, const CollisionWorld& world, const JointVector& home, int threads,
              const HomePlannerHook& planner)
      : spec_(spec), world_(world), home_(home), threads_(std::max(1, threads)), planner_(planner) {}

  bool valid(const LatticeState& s) override {
    JointVector q;
    if (state_joints(spec_, s, &q) != Status::kOk) return false;
    return world_.is_valid(q);
  }

  bool edge_ok(const LatticeState& s, const LatticeState& t) override {
    JointVector a, b;
    if (state_joints(spec_, s, &a) != Status::kOk || state_joints(spec_, t, &b) != Status::kOk) return false;
    // Symmetric: the segment t->s is the same set of configurations shifted by whole turns on continuous joints.
    return world_.check_segment(a, unwrap_toward(a, b), false).valid;
  }

  bool plan_home(const LatticeState& attractor, std::vector<JointVector>* path) override {
    JointVector q;
    if (state_joints(spec_, attractor, &q) != Status::kOk) return false;
    const JointVector goal = unwrap_toward(home_, q);
    path->clear();
    ++home_calls_;
    if (world_.check_segment(home_, goal, false).valid) {
      ++straight_;
      return true;  // empty stored path: the straight segment home -> IK(attractor), short way round
    }
    if (!planner_) return false;
    std::vector<JointVector> waypoints;
    if (!planner_(world_, home_, goal, &waypoints) || waypoints.size() < 2) return false;
    // Stored as executed: every waypoint after home, the last one the attractor (unwrapped along the path).
    // Re-check every stored segment at the motion-check resolution.
    for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
      if (!world_.check_segment(waypoints[k], waypoints[k + 1], true).valid) return false;
    }
    path->assign(waypoints.begin() + 1, waypoints.end());
    ++planned_;
    return true;
  }

  void valid_batch(const std::vector<LatticeState>& states, std::vector<std::uint8_t>* out) override {
    out->assign(states.size(), 0);
    run_parallel(states.size(), [&](std::size_t k) {
      if (cache_keys_ != nullptr) {
        const std::uint64_t key = states[k].key();
        const auto it = std::lower_bound(cache_keys_->begin(), cache_keys_->end(), key);
        if (it != cache_keys_->end() && *it == key) {
          (*out)[k] = (*cache_valid_)[static_cast<std::size_t>(it - cache_keys_->begin())];
          return;
        }
      }
      (*out)[k] = valid(states[k]) ? 1 : 0;
    });
  }

  //! valid() of these states (keys ascending), computed before the preprocessing: valid_batch answers from it
  //! (valid() itself always asks FCL afresh, as the re-verification wants).
  void set_validity_cache(const std::vector<std::uint64_t>* keys, const std::vector<std::uint8_t>* valid) {
    cache_keys_ = keys;
    cache_valid_ = valid;
  }

  void edge_batch(const std::vector<std::pair<LatticeState, LatticeState>>& edges,
                  std::vector<std::uint8_t>* out) override {
    out->assign(edges.size(), 0);
    run_parallel(edges.size(), [&](std::size_t k) { (*out)[k] = edge_ok(edges[k].first, edges[k].second) ? 1 : 0; });
  }

  std::size_t home_calls_ = 0, straight_ = 0, planned_ = 0;

 private:
  template <typename F>
  void run_parallel(std::size_t n, F f) {
    parallel_for(n, threads_, f);
  }

  const pavise::LatticeSpec& spec_;
  const CollisionWorld& world_;
  JointVector home_;
  int threads_;
  HomePlannerHook planner_;
  const std::vector<std::uint64_t>* cache_keys_ = nullptr;
  const std::vector<std::uint8_t>* cache_valid_ = nullptr;
};

struct ProgressContext {
  ProgressBar* bar;
  std::size_t valid;
};

void on_progress(void* context, std::size_t /*regions*/, std::size_t covered) {
  auto* c = static_cast<ProgressContext*>(context);
  c->bar->update(covered);
}

// The home configuration of a shield pose: among the collision-free IK solutions (runtime rule) over the free
// angles of the lattice with at least kHomeMinClearance to the nearest collision, the one whose free angle is
// nearest the middle of the table's free-angle window (every goal configuration has a free angle in that window,
// so a home in the same arm posture family keeps every home path short); ties to the larger clearance, then the
// lower free angle. If none has that clearance, the largest clearance wins. With the disc 0.22 m ahead of the
// wrist, the PR2 cannot fold its elbow (soft limit -2.12 rad) far enough for the paper's nearest homes: if the
// requested pose has no collision-free solution, the home moves forward along +x in 1 mm steps (orientation and
// y, z kept) to the first pose that has one. The table and its report state the pose actually used.
constexpr double kHomeMinClearance = 0.01;  // [m]

JointVector choose_home(const GeneratorConfig& c, const pavise::LatticeSpec& spec, const CollisionWorld& world,
                        double* clearance, double* used_x) {
  pavise::Pose pose;
  pose.rotation = pavise::rotation_zyx(c.home_shield[3] * kDeg, c.home_shield[4] * kDeg, c.home_shield[5] * kDeg);
  const pavise::LatticeAxis& fa = spec.axis[pavise::kAxisFree];
  const double target = 0.5 * (pavise::axis_value(fa, c.free_min) + pavise::axis_value(fa, c.free_max));
  for (int mm = 0; mm <= 300; ++mm) {
    const double x = c.home_shield[0] + 0.001 * mm;
    pose.position = pavise::Vec3(x, c.home_shield[1], c.home_shield[2]);
    bool found = false, found_clear = false;
    double best_clear = -1e300, best_gap = 1e300, best_any = -1e300;
    JointVector q_clear = JointVector::Zero(), q_any = JointVector::Zero();
    for (int i = 0; i < fa.count; ++i) {
      JointVector q;
      const double f = pavise::axis_value(fa, i);
      if (pavise::ik_selected(pose, f, q) != Status::kOk || !world.is_valid(q)) continue;
      const double d = world.min_distance(q);
      found = true;
      if (d > best_any) best_any = d, q_any = q;
      if (d < kHomeMinClearance) continue;
      const double gap = std::fabs(f - target);
      if (!found_clear || gap < best_gap || (gap == best_gap && d > best_clear)) {
        found_clear = true, best_gap = gap, best_clear = d, q_clear = q;
      }
    }
    if (found) {
      *clearance = found_clear ? best_clear : best_any;
      *used_x = x;
      return found_clear ? q_clear : q_any;
    }
  }
  throw std::runtime_error("no collision-free IK solution for the home shield pose within 0.3 m ahead of it");
}

std::uint64_t hash_inputs(const GeneratorConfig& c) {
  std::string all = c.to_json().dump();
  all += read_file_text(default_urdf_path());
  all += read_file_text(default_acm_path());
  all += read_file_text(default_robot_params_path());
  all += kGeneratorVersion;
  return fnv1a64(all);
}

// The task-space coverage grid (issue 4): every 2 cm cell of the right half of the cap that holds a point of the
// surface (sampled densely), "right half" by the same rule as G_S (cell centre y < 0), in index order.
std::vector<std::array<int, 3>> surface_cells(const pavise::CapGoalParams& goal, const pavise::LatticeSpec& spec) {
  std::set<std::array<int, 3>> cells;
  const pavise::SphericalCap cap = goal.surface;
  for (int a = 0; a <= 800; ++a) {  // polar angle about the axis, 0 .. half_angle
    const double th = cap.half_angle * a / 800.0;
    const int n_az = std::max(1, static_cast<int>(2400 * std::sin(th)));
    for (int b = 0; b < n_az; ++b) {
      const double ph = 2.0 * kPi * b / n_az;
      const pavise::Vec3 p =
          cap.centre + cap.radius * pavise::Vec3(std::cos(th), std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph));
      std::array<int, 3> idx;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const pavise::LatticeAxis& axk = spec.axis[static_cast<std::size_t>(k)];
        idx[static_cast<std::size_t>(k)] = static_cast<int>(std::floor((p(k) - axk.origin) / axk.res));
        if (idx[static_cast<std::size_t>(k)] < axk.min_index || idx[static_cast<std::size_t>(k)] >= axk.min_index + axk.count) {
          inside = false;
        }
      }
      if (!inside) continue;
      if (goal.right_half && !(pavise::axis_value(spec.axis[pavise::kAxisY], idx[1]) < 0.0)) continue;
      cells.insert(idx);
    }
  }
  return std::vector<std::array<int, 3>>(cells.begin(), cells.end());
}

// (cell, direction) pairs: the §IV directions on a 10 deg grid (yaw 0, -10, -20; pitch -50 .. 50), cells in order.
std::vector<CoverageCell> coverage_pairs(const std::vector<std::array<int, 3>>& cells) {
  std::vector<CoverageCell> jobs;
  for (const auto& cell : cells) {
    for (int yaw = 0; yaw >= -20; yaw -= 10) {
      for (int pitch = -50; pitch <= 50; pitch += 10) {
        CoverageCell cc;
        cc.ix = cell[0];
        cc.iy = cell[1];
        cc.iz = cell[2];
        cc.yaw_deg = yaw;
        cc.pitch_deg = pitch;
        jobs.push_back(cc);
      }
    }
  }
  return jobs;
}

// The landing the planner would see for a pair: the cell centre, the object moving against the normal of the
// direction. goal_candidates() of it are exactly the planner's candidates for any throw landing in that cell from
// a direction that snaps to that lattice orientation.
pavise::LandingPrediction pair_landing(const pavise::LatticeSpec& spec, const CoverageCell& cc) {
  pavise::LandingPrediction l;
  l.status = Status::kOk;
  l.has_landing = true;
  l.on_cap = true;
  l.point = pavise::Vec3(pavise::axis_value(spec.axis[pavise::kAxisX], cc.ix),
                         pavise::axis_value(spec.axis[pavise::kAxisY], cc.iy),
                         pavise::axis_value(spec.axis[pavise::kAxisZ], cc.iz));
  const pavise::Mat3 r = pavise::rotation_zyx(0.0, cc.pitch_deg * kDeg, cc.yaw_deg * kDeg);
  l.velocity = -r.col(0);
  return l;
}

}  // namespace

double free_angle_of_index(int index) {
  return pavise::axis_value(pavise::paper_lattice_spec().axis[pavise::kAxisFree], index);
}

// ---------------------------------------------------------------------------------------------------------------
GeneratorConfig GeneratorConfig::from_json(const nlohmann::json& j) {
  GeneratorConfig c;
  const std::set<std::string> known = {"name", "home_shield", "metric", "weights", "r_max", "tie_tolerance", "shell",
                                       "angle_margin", "yaw_deg", "pitch_deg", "roll_indices", "free_angle_indices",
                                       "patch", "seed", "threads", "planner_seed", "planner_max_iterations",
                                       "coverage", "extra_goal_states", "comment"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (known.count(it.key()) == 0) throw std::runtime_error("unknown generator config key: " + it.key());
  }
  c.name = j.value("name", c.name);
  if (j.contains("home_shield")) c.home_shield = j.at("home_shield").get<std::array<double, 6>>();
  c.metric = j.value("metric", c.metric);
  if (j.contains("weights")) c.weights = j.at("weights").get<std::array<std::uint32_t, 7>>();
  c.r_max = j.value("r_max", c.r_max);
  c.tie_tolerance = j.value("tie_tolerance", c.tie_tolerance);
  c.shell = j.value("shell", c.shell);
  c.angle_margin = j.value("angle_margin", c.angle_margin);
  if (j.contains("yaw_deg")) {
    c.yaw_min_deg = j.at("yaw_deg").at(0).get<int>();
    c.yaw_max_deg = j.at("yaw_deg").at(1).get<int>();
  }
  if (j.contains("pitch_deg")) {
    c.pitch_min_deg = j.at("pitch_deg").at(0).get<int>();
    c.pitch_max_deg = j.at("pitch_deg").at(1).get<int>();
  }
  if (j.contains("roll_indices")) c.roll_indices = j.at("roll_indices").get<std::vector<int>>();
  if (j.contains("free_angle_indices")) {
    c.free_min = j.at("free_angle_indices").at(0).get<int>();
    c.free_max = j.at("free_angle_indices").at(1).get<int>();
  }
  if (j.contains("patch")) c.patch = j.at("patch").get<std::vector<double>>();
  c.seed = j.value("seed", c.seed);
  c.threads = j.value("threads", c.threads);
  c.planner_seed = j.value("planner_seed", c.planner_seed);
  c.planner_max_iterations = j.value("planner_max_iterations", c.planner_max_iterations);
  c.coverage = j.value("coverage", c.coverage);
  c.extra_goal_states = j.value("extra_goal_states", c.extra_goal_states);
  return c;
}

nlohmann::json GeneratorConfig::to_json() const {
  // `threads` is deliberately not part of the identity: the output does not depend on it.
  nlohmann::json j;
  j["name"] = name;
  j["home_shield"] = home_shield;
  j["metric"] = metric;
  j["weights"] = weights;
  j["r_max"] = r_max;
  j["tie_tolerance"] = tie_tolerance;
  j["shell"] = shell;
  j["angle_margin"] = angle_margin;
  j["yaw_deg"] = {yaw_min_deg, yaw_max_deg};
  j["pitch_deg"] = {pitch_min_deg, pitch_max_deg};
  j["roll_indices"] = roll_indices;
  j["free_angle_indices"] = {free_min, free_max};
  j["patch"] = patch;
  j["seed"] = seed;
  j["planner_seed"] = planner_seed;
  j["planner_max_iterations"] = planner_max_iterations;
  j["coverage"] = coverage;
  j["extra_goal_states"] = extra_goal_states;
  return j;
}

pavise::Table GeneratedTable::view() const {
  pavise::Table t{};
  t.schema_version = pavise::kTableSchemaVersion;
  t.name = config.name.c_str();
  t.inputs_hash = inputs_hash;
  t.urdf_hash = pavise::pr2::kUrdfHash;
  t.robot_config_hash = pavise::pr2::kConfigHash;
  for (int k = 0; k < 6; ++k) t.home_shield[k] = config.home_shield[static_cast<std::size_t>(k)] * (k >= 3 ? kDeg : 1.0);
  t.home_shield[0] = home_x;
  for (int k = 0; k < pavise::kArmJoints; ++k) t.home_joints[k] = home_q(k);
  t.spec = spec;
  t.metric = config.metric == "joint" ? pavise::Metric::kJoint : pavise::Metric::kLattice;
  for (int k = 0; k < 7; ++k) t.weights[k] = config.weights[static_cast<std::size_t>(k)];
  t.tie_tolerance = config.tie_tolerance;
  t.r_max = config.r_max;
  for (int k = 0; k < 3; ++k) {
    t.goal.centre[k] = goal.surface.centre(k);
    t.goal.axis[k] = goal.surface.axis(k);
  }
  t.goal.radius = goal.surface.radius;
  t.goal.half_angle = goal.surface.half_angle;
  t.goal.shell = goal.shell;
  t.goal.angle_margin = goal.angle_margin;
  t.goal.right_half = goal.right_half ? 1u : 0u;
  t.goal.yaw_first = goal.yaw_first;
  t.goal.yaw_length = goal.yaw_length;
  t.goal.pitch_min = goal.pitch_min;
  t.goal.pitch_max = goal.pitch_max;
  t.goal.roll_mask = goal.roll_mask;
  t.goal.free_min = goal.free_min;
  t.goal.free_max = goal.free_max;
  t.cell_begin = cell_begin.data();
  t.cell_count = static_cast<std::uint32_t>(cell_begin.size() - 1);
  t.position_code = position_code.data();
  t.state_region = state_region.data();
  t.state_count = static_cast<std::uint32_t>(position_code.size());
  t.regions = regions.data();
  t.region_count = static_cast<std::uint32_t>(regions.size());
  t.waypoints = waypoints.data();
  t.waypoint_count = static_cast<std::uint32_t>(waypoints.size() / pavise::kArmJoints);
  t.extra_key = extra_key.data();
  t.extra_region = extra_region.data();
  t.extra_count = static_cast<std::uint32_t>(extra_key.size());
  t.max_extra_per_pose = max_extra_per_pose;
  t.max_chain = max_chain;
  t.max_path_count = max_path_count;
  t.max_cell_states = max_cell_states;
  return t;
}

// ---------------------------------------------------------------------------------------------------------------
GeneratedTable generate_table(const GeneratorConfig& c, bool show_progress) {
  const auto t0 = std::chrono::steady_clock::now();
  GeneratedTable out;
  out.config = c;
  out.inputs_hash = hash_inputs(c);

  // Lattice, optionally narrowed to a patch of the surface (the spec's own ranges, so that the runtime's greedy
  // step sees exactly the states the generator saw).
  out.spec = pavise::paper_lattice_spec();
  if (!c.patch.empty()) {
    if (c.patch.size() != 6) throw std::runtime_error("patch needs x0, x1, y0, y1, z0, z1");
    for (int a = 0; a < 3; ++a) {
      pavise::LatticeAxis& ax = out.spec.axis[static_cast<std::size_t>(a)];
      const int lo = static_cast<int>(std::ceil(c.patch[2 * a] / ax.res - 0.5));
      const int hi = static_cast<int>(std::floor(c.patch[2 * a + 1] / ax.res - 0.5));
      const int new_min = std::max(lo, ax.min_index), new_max = std::min(hi, ax.min_index + ax.count - 1);
      if (new_max < new_min) throw std::runtime_error("patch selects no cells");
      ax.min_index = new_min;
      ax.count = new_max - new_min + 1;
    }
  }
  if (c.yaw_max_deg < c.yaw_min_deg || c.pitch_max_deg < c.pitch_min_deg || c.yaw_min_deg % 10 != 0 ||
      c.yaw_max_deg % 10 != 0 || c.pitch_min_deg % 10 != 0 || c.pitch_max_deg % 10 != 0) {
    throw std::runtime_error("yaw_deg / pitch_deg must be ordered multiples of 10");
  }
  out.goal = pavise::CapGoalParams{};
  out.goal.shell = c.shell;
  out.goal.angle_margin = c.angle_margin;
  out.goal.yaw_first = yaw_index(c.yaw_min_deg);
  out.goal.yaw_length = (c.yaw_max_deg - c.yaw_min_deg) / 10 + 1;
  out.goal.pitch_min = pitch_index(c.pitch_min_deg);
  out.goal.pitch_max = pitch_index(c.pitch_max_deg);
  out.goal.roll_mask = 0;
  for (int r : c.roll_indices) {
    if (r < 0 || r >= 36) throw std::runtime_error("roll index out of range");
    out.goal.roll_mask |= std::uint64_t{1} << r;
  }
  out.goal.free_min = c.free_min;
  out.goal.free_max = c.free_max;
  pavise::CapGoalRegion region;
  if (pavise::make_cap_goal_region(out.spec, out.goal, &region) != Status::kOk) {
    throw std::runtime_error("malformed goal region parameters");
  }

  pavise::Heuristic h;
  if (c.metric == "lattice") {
    h.metric = pavise::Metric::kLattice;
    h.weights = c.weights;
    h.tie_tolerance = c.tie_tolerance;
  } else if (c.metric == "joint") {
    // The paper's heuristic: the Euclidean distance of the two states' configurations by the runtime IK rule, the
    // same function the runtime's table_heuristic() uses. Greedy choices within tie_tolerance of each other count
    // as ties: every tied successor must lead to verified states (ctmp.md), so no choice hinges on last bits.
    if (!(c.tie_tolerance > 0.0)) throw std::runtime_error("metric \"joint\" needs tie_tolerance > 0 (e.g. 1e-9)");
    h = pavise::joint_heuristic(pavise::ik_joint_map_of(out.spec));
    h.tie_tolerance = c.tie_tolerance;
  } else {
    throw std::runtime_error("metric must be \"lattice\" or \"joint\"");
  }

  CollisionWorld world{CollisionWorldOptions{}};
  out.home_q = choose_home(c, out.spec, world, &out.home_clearance, &out.home_x);

  // G_S, and the proof that no membership decision hinges on the last bits of sqrt/cos on any platform: every
  // state of G_S and every lattice neighbour of one is at least kMembershipMargin from both thresholds.
  const std::vector<LatticeState> window_states = enumerate_cap_goal_states(region);  // key order
  RobotOracle oracle(out.spec, world, out.home_q, c.threads, make_home_planner(c.planner_seed, c.planner_max_iterations));

  // Validity of the window, computed once here (the extra-state search needs it) and handed to the
  // preprocessing's prefetch.
  std::vector<std::uint64_t> window_keys(window_states.size());
  for (std::size_t k = 0; k < window_states.size(); ++k) window_keys[k] = window_states[k].key();
  std::vector<std::uint8_t> window_valid(window_states.size(), 0);
  {
    ProgressBar valid_bar("validity " + c.name, window_states.size(), show_progress);
    SharedProgress progress(valid_bar, 4096);
    parallel_for(window_states.size(), c.threads, [&](std::size_t k) {
      window_valid[k] = oracle.valid(window_states[k]) ? 1 : 0;
      progress.tick();
    });
    valid_bar.finish();
  }
  oracle.set_validity_cache(&window_keys, &window_valid);

  // ---- extra goal states E --------------------------------------------------------------------------------
  // For every (surface cell, direction) pair whose planner candidates in the window are all invalid: the valid
  // lattice state nearest the window among the same candidate orientations (free angles free_min - d and
  // free_max + d for d = 1, 2, ..., orientations in the planner's order, rolls of the mask ascending), unless an
  // extra state chosen for an earlier pair is already among this pair's candidates. At most kMaxExtraPerPose per
  // (cell, yaw, pitch). Deterministic: pairs in index order; the parallel pass only lists each pair's options.
  std::vector<std::uint64_t> extra_keys;        // canonical keys, ascending
  std::size_t extra_pairs_needing = 0, extra_pairs_shared = 0, extra_pairs_unrescued = 0;
  std::map<int, std::size_t> extra_distance_hist;  // free-angle distance from the window -> extra states
  if (c.extra_goal_states) {
    const pavise::Table geometry = out.view();  // spec and window only: the candidates' geometry
    std::vector<CoverageCell> pairs = coverage_pairs(surface_cells(out.goal, out.spec));
    auto in_window_valid = [&](const LatticeState& s) {
      const auto it = std::lower_bound(window_keys.begin(), window_keys.end(), s.key());
      return it != window_keys.end() && *it == s.key() && window_valid[static_cast<std::size_t>(it - window_keys.begin())] != 0;
    };
    struct PairOptions {
      bool needs = false;
      std::vector<std::array<std::int16_t, 2>> orientations;  // (yaw, pitch) in candidate order
      std::vector<LatticeState> options;                      // valid extra states, nearest first
    };
    constexpr std::size_t kOptionsPerPair = 4;  // kMaxExtraPerPose + 1: enough when every earlier pose is full
    std::vector<PairOptions> opt(pairs.size());
    const pavise::LatticeAxis& fa_axis = out.spec.axis[pavise::kAxisFree];
    parallel_for(pairs.size(), c.threads, [&](std::size_t k) {
      PairOptions& po = opt[k];
      const pavise::LandingPrediction l = pair_landing(out.spec, pairs[k]);
      LatticeState cand[pavise::kMaxCandidates];
      const std::size_t n = pavise::goal_candidates(geometry, l, cand, pavise::kMaxCandidates);
      if (n == 0 || !pavise::cap_goal_contains(region, cand[0])) return;  // outside the window or the shell
      for (std::size_t i = 0; i < n; ++i) {
        if (in_window_valid(cand[i])) return;
        const std::array<std::int16_t, 2> o{cand[i].i[pavise::kAxisYaw], cand[i].i[pavise::kAxisPitch]};
        if (std::find(po.orientations.begin(), po.orientations.end(), o) == po.orientations.end()) {
          po.orientations.push_back(o);
        }
      }
      po.needs = true;
      for (int d = 1; d < fa_axis.count && po.options.size() < kOptionsPerPair; ++d) {
        for (const auto& o : po.orientations) {
          for (int f : {c.free_min - d, c.free_max + d}) {
            if (f < 0 || f >= fa_axis.count) continue;
            for (int r = 0; r < 36 && po.options.size() < kOptionsPerPair; ++r) {
              if (((out.goal.roll_mask >> r) & 1u) == 0) continue;
              LatticeState s = cand[0];
              s.i[pavise::kAxisYaw] = o[0];
              s.i[pavise::kAxisPitch] = o[1];
              s.i[pavise::kAxisRoll] = static_cast<std::int16_t>(r);
              s.i[pavise::kAxisFree] = static_cast<std::int16_t>(f);
              if (oracle.valid(s)) po.options.push_back(s);
            }
          }
        }
      }
    });
    std::map<std::uint64_t, std::uint32_t> per_pose;  // extra_order_key >> 14 -> extra states there
    std::set<std::uint64_t> chosen;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const PairOptions& po = opt[k];
      if (!po.needs) continue;
      ++extra_pairs_needing;
      bool shared = false;
      for (const auto& o : po.orientations) {
        LatticeState s;
        s.i = {static_cast<std::int16_t>(pairs[k].ix), static_cast<std::int16_t>(pairs[k].iy),
               static_cast<std::int16_t>(pairs[k].iz), 0, o[1], o[0], 0};
        if (per_pose.count(pavise::extra_order_key(s) >> 14) != 0) shared = true;
      }
      if (shared) {
        ++extra_pairs_shared;
        continue;
      }
      bool added = false;
      for (const LatticeState& s : po.options) {
        std::uint32_t& n = per_pose[pavise::extra_order_key(s) >> 14];
        if (n >= pavise::kMaxExtraPerPose) continue;
        ++n;
        chosen.insert(s.key());
        const int fi = s.i[pavise::kAxisFree];
        extra_distance_hist[fi < c.free_min ? c.free_min - fi : fi - c.free_max]++;
        added = true;
        break;
      }
      if (!added) ++extra_pairs_unrescued;
    }
    extra_keys.assign(chosen.begin(), chosen.end());
  }
  // The extra states in the runtime's order, for the shared G_S predicate.
  std::vector<std::uint64_t> extra_order;
  for (std::uint64_t k : extra_keys) extra_order.push_back(pavise::extra_order_key(LatticeState::from_key(k)));
  std::sort(extra_order.begin(), extra_order.end());
  pavise::TableGoal table_goal;
  table_goal.cap = region;
  table_goal.extra_key = extra_order.data();
  table_goal.extra_count = static_cast<std::uint32_t>(extra_order.size());
  if (extra_order.size() > pavise::kMaxExtraStates) throw std::runtime_error("too many extra goal states");

  // G_S = window + E, in key order.
  std::vector<LatticeState> goal_states = window_states;
  for (std::uint64_t k : extra_keys) goal_states.push_back(LatticeState::from_key(k));
  std::sort(goal_states.begin(), goal_states.end());

  // The proof that no membership decision hinges on the last bits of sqrt/cos on any platform: every state of
  // G_S and every lattice neighbour of one is at least kMembershipMargin from both thresholds. (E membership is
  // an exact key comparison.)
  constexpr double kMembershipMargin = 1e-9;  // [m]
  std::size_t margin_checks = 0;
  for (const LatticeState& s : goal_states) {
    for (int p = -1; p < pavise::kNumPrimitives; ++p) {
      LatticeState t = s;
      if (p >= 0 && !pavise::apply_primitive(out.spec, s, p, &t)) continue;
      if (p >= 6) break;  // angle steps do not move the position, the only input of the two tests
      ++margin_checks;
      if (!(pavise::cap_goal_margin(region, t) > kMembershipMargin)) {
        throw std::runtime_error("a goal-region membership decision lies within 1e-9 m of its threshold");
      }
    }
  }

  CtmpParams params;
  params.r_max = c.r_max;
  params.goal_states = goal_states;
  params.prefetch_validity = true;
  params.batch_edges = true;
  // Component seeds: the window in a seeded random order (Fisher-Yates over SplitMix64), then E in key order.
  params.seeds = window_states;
  std::uint64_t rng = c.seed;
  for (std::size_t k = params.seeds.size(); k > 1; --k) {
    std::swap(params.seeds[k - 1], params.seeds[splitmix64(rng) % k]);
  }
  for (std::uint64_t k : extra_keys) params.seeds.push_back(LatticeState::from_key(k));
  ProgressBar bar("generate " + c.name, goal_states.size(), show_progress);
  ProgressContext pc{&bar, 0};
  params.progress = &on_progress;
  params.progress_context = &pc;
  const CtmpResult result = ctmp_preprocess(out.spec, h, table_goal.predicate(), oracle, params);
  bar.set_total(result.stats.covered_states);
  bar.finish();

  // ---- the index ------------------------------------------------------------------------------------------
  if (result.regions.size() > pavise::kMaxTableRegions) throw std::runtime_error("too many regions for state_region");

  // Direct home paths: for every covered state, is the straight segment home -> its configuration (continuous
  // joints the short way, exactly as the planner builds it) collision free at the 1 cm bound? Then the plan may be
  // that one segment. A pure function of the state, computed in parallel into per-state slots.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> covered_list(result.region_of.begin(), result.region_of.end());
  std::vector<std::uint8_t> direct(covered_list.size(), 0);
  {
    ProgressBar direct_bar("direct " + c.name, covered_list.size(), show_progress);
    SharedProgress progress(direct_bar, 4096);
    parallel_for(covered_list.size(), c.threads, [&](std::size_t k) {
      JointVector q;
      if (state_joints(out.spec, LatticeState::from_key(covered_list[k].first), &q) == Status::kOk &&
          world.check_segment(out.home_q, unwrap_toward(out.home_q, q), false).valid) {
        direct[k] = 1;
      }
      progress.tick();
    });
  }
  std::map<std::uint64_t, bool> is_direct;
  std::size_t direct_count = 0;
  for (std::size_t k = 0; k < covered_list.size(); ++k) {
    is_direct.emplace(covered_list[k].first, direct[k] != 0);
    direct_count += direct[k];
  }
  out.regions.resize(result.regions.size());
  for (std::size_t r = 0; r < result.regions.size(); ++r) {
    const CtmpRegion& cr = result.regions[r];
    pavise::TableRegion& tr = out.regions[r];
    tr.attractor = cr.attractor;
    tr.chain_bound = static_cast<std::uint16_t>(cr.longest_chain);
    tr.path_first = static_cast<std::uint32_t>(out.waypoints.size() / pavise::kArmJoints);
    tr.path_count = static_cast<std::uint16_t>(cr.home_path.size());
    for (const JointVector& w : cr.home_path) {
      for (int j = 0; j < pavise::kArmJoints; ++j) out.waypoints.push_back(w(j));
    }
    out.max_chain = std::max<std::uint32_t>(out.max_chain, cr.longest_chain);
    out.max_path_count = std::max<std::uint32_t>(out.max_path_count, tr.path_count);
  }
  if (out.max_chain > pavise::kMaxGreedySteps) throw std::runtime_error("a greedy chain exceeds kMaxGreedySteps");

  const pavise::Table empty_view = out.view();  // only the directory geometry is used from this view
  const std::uint32_t cells = [&]() {
    std::uint32_t n_roll = 0;
    for (int k = 0; k < 64; ++k) n_roll += static_cast<std::uint32_t>((out.goal.roll_mask >> k) & 1u);
    return static_cast<std::uint32_t>(out.goal.yaw_length) *
           static_cast<std::uint32_t>(out.goal.pitch_max - out.goal.pitch_min + 1) * n_roll *
           static_cast<std::uint32_t>(out.goal.free_max - out.goal.free_min + 1);
  }();
  std::vector<std::vector<std::pair<std::uint16_t, std::uint16_t>>> per_cell(cells);
  const pavise::LatticeAxis& ax = out.spec.axis[pavise::kAxisX];
  const pavise::LatticeAxis& ay = out.spec.axis[pavise::kAxisY];
  const pavise::LatticeAxis& az = out.spec.axis[pavise::kAxisZ];
  if (static_cast<long>(ax.count) * ay.count * az.count > 65536) throw std::runtime_error("position code overflow");
  for (const auto& [key, reg] : result.region_of) {
    const LatticeState s = LatticeState::from_key(key);
    const std::int32_t cell = pavise::table_cell(empty_view, s);
    if (cell < 0) {
      if (!std::binary_search(extra_keys.begin(), extra_keys.end(), key)) {
        throw std::runtime_error("a covered state lies outside the table window and is no extra goal state");
      }
      continue;  // indexed below
    }
    const int code = ((s.i[0] - ax.min_index) * ay.count + (s.i[1] - ay.min_index)) * az.count + (s.i[2] - az.min_index);
    const std::uint16_t flag = is_direct.at(key) ? pavise::kDirectHomePath : std::uint16_t{0};
    per_cell[static_cast<std::size_t>(cell)].emplace_back(static_cast<std::uint16_t>(code),
                                                          static_cast<std::uint16_t>(reg | flag));
  }
  out.cell_begin.push_back(0);
  for (auto& v : per_cell) {
    std::sort(v.begin(), v.end());
    for (const auto& [code, reg] : v) {
      out.position_code.push_back(code);
      out.state_region.push_back(reg);
    }
    out.max_cell_states = std::max<std::uint32_t>(out.max_cell_states, static_cast<std::uint32_t>(v.size()));
    out.cell_begin.push_back(static_cast<std::uint32_t>(out.position_code.size()));
  }
  // The extra states, all of them (membership of G_S must be the preprocessing's), in extra_order_key order.
  {
    std::vector<std::pair<std::uint64_t, std::uint16_t>> ex;
    std::map<std::uint64_t, std::uint32_t> per_pose;
    for (std::uint64_t key : extra_keys) {
      const LatticeState s = LatticeState::from_key(key);
      if (pavise::table_cell(empty_view, s) >= 0) throw std::runtime_error("an extra goal state lies in the window");
      const auto it = result.region_of.find(key);
      std::uint16_t v = pavise::kExtraNotCovered;
      if (it != result.region_of.end()) {
        v = static_cast<std::uint16_t>(it->second | (is_direct.at(key) ? pavise::kDirectHomePath : std::uint16_t{0}));
      }
      ex.emplace_back(pavise::extra_order_key(s), v);
      out.max_extra_per_pose = std::max(out.max_extra_per_pose, ++per_pose[pavise::extra_order_key(s) >> 14]);
    }
    std::sort(ex.begin(), ex.end());
    for (const auto& [k, v] : ex) {
      out.extra_key.push_back(k);
      out.extra_region.push_back(v);
    }
    if (out.extra_key != extra_order) throw std::runtime_error("extra goal state order");
  }

  // ---- end-to-end re-verification through the runtime's own code ------------------------------------------
  // For every covered state: the runtime lookup returns its region, the runtime greedy walk reaches the region's
  // attractor within the region's bound, and every state and edge on the walk is valid (asked afresh of the
  // oracle: FCL, not the preprocessing's memo). The walk is the plan the runtime will execute.
  const pavise::Table view = out.view();
  if (pavise::validate_table(view) != Status::kOk) throw std::runtime_error("the emitted table fails validate_table");
  pavise::TableGoal runtime_region;
  if (pavise::table_goal(view, &runtime_region) != Status::kOk) throw std::runtime_error("table goal region");
  const pavise::Heuristic runtime_h = pavise::table_heuristic(view);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> covered(result.region_of.begin(), result.region_of.end());
  std::atomic<std::size_t> failures{0};
  std::mutex first_failure_mutex;
  std::string first_failure;
  ProgressBar verify_bar("verify " + c.name, covered.size(), show_progress);
  SharedProgress verify_progress(verify_bar, 4096);
  auto verify = [&](std::size_t k) {
    const LatticeState s = LatticeState::from_key(covered[k].first);
    std::uint32_t reg = 0;
    std::string why;
    bool direct_flag = false;
    if (pavise::table_lookup(view, s, &reg, &direct_flag) != Status::kOk || reg != covered[k].second ||
        direct_flag != is_direct.at(covered[k].first)) {
      why = "lookup";
    }
    pavise::GreedyChain chain;
    if (why.empty()) {
      const pavise::TableRegion& tr = view.regions[reg];
      const Status st = pavise::greedy_walk(view.spec, runtime_h, runtime_region.predicate(), s,
                                            LatticeState::from_key(tr.attractor), tr.chain_bound, &chain);
      if (st != Status::kOk) why = std::string("walk ") + pavise::status_name(st);
    }
    if (why.empty()) {
      for (std::size_t i = 0; i < chain.size() && why.empty(); ++i) {
        if (!oracle.valid(chain[i])) why = "invalid state on walk";
        if (i + 1 < chain.size() && !oracle.edge_ok(chain[i], chain[i + 1])) why = "invalid edge on walk";
      }
    }
    if (!why.empty()) {
      if (failures.fetch_add(1) == 0) {
        std::lock_guard<std::mutex> lock(first_failure_mutex);
        first_failure = why + " at key " + std::to_string(covered[k].first);
      }
    }
    verify_progress.tick();
  };
  parallel_for(covered.size(), c.threads, verify);
  verify_bar.finish();
  if (failures.load() != 0) {
    throw std::runtime_error("re-verification failed for " + std::to_string(failures.load()) +
                             " covered states; first: " + first_failure);
  }

  // ---- task-space coverage, measured independently of the search -----------------------------------------
  // Every 2 cm cell of the right half of the cap that holds a point of the surface, and every incoming direction
  // of the §IV protocol on a 10 deg grid: is there a collision-free goal state at all (a lattice state: exhaustive
  // over roll and free angle, each mapped to its one configuration by the IK rule), and does the table cover one
  // of the planner's candidates for it (goal_candidates() of the runtime, extra states included)? Not reachable
  // by the rule: whether another IK branch would be collision free is counted too (it never can be covered).
  if (c.coverage) {
    const std::vector<std::array<int, 3>> cells_list = surface_cells(out.goal, out.spec);
    std::vector<CoverageCell> jobs = coverage_pairs(cells_list);
    ProgressBar cov_bar("coverage " + c.name, jobs.size(), show_progress);
    SharedProgress cov_progress(cov_bar, 256);
    const pavise::LatticeAxis& fa_axis = out.spec.axis[pavise::kAxisFree];
    auto classify = [&](CoverageCell& cc) {
      {
        LatticeState cand[pavise::kMaxCandidates];
        const std::size_t n = pavise::goal_candidates(view, pair_landing(out.spec, cc), cand, pavise::kMaxCandidates);
        for (std::size_t i = 0; i < n; ++i) {
          std::uint32_t reg;
          if (pavise::table_lookup(view, cand[i], &reg) == Status::kOk) {
            cc.cls = CoverageClass::kCovered;
            return;
          }
        }
      }
      pavise::Pose pose;
      pose.position = pavise::Vec3(pavise::axis_value(ax, cc.ix), pavise::axis_value(ay, cc.iy), pavise::axis_value(az, cc.iz));
      bool any_ik = false;
      for (int r = 0; r < 36; ++r) {
        pose.rotation = pavise::rotation_zyx(r * 10.0 * kDeg, cc.pitch_deg * kDeg, cc.yaw_deg * kDeg);
        for (int f = 0; f < fa_axis.count; ++f) {
          pavise::IkSolutions sol;
          if (pavise::solve_ik(pose, pavise::axis_value(fa_axis, f), sol) != Status::kOk) continue;
          any_ik = true;
          if (world.is_valid(sol.solutions[sol.selected])) {
            cc.cls = CoverageClass::kReachableOnly;
            return;
          }
        }
      }
      cc.cls = any_ik ? CoverageClass::kInCollision : CoverageClass::kUnreachable;
      for (int r = 0; r < 36 && any_ik && !cc.other_branch; ++r) {
        pose.rotation = pavise::rotation_zyx(r * 10.0 * kDeg, cc.pitch_deg * kDeg, cc.yaw_deg * kDeg);
        for (int f = 0; f < fa_axis.count && !cc.other_branch; ++f) {
          pavise::IkSolutions sol;
          if (pavise::solve_ik(pose, pavise::axis_value(fa_axis, f), sol) != Status::kOk) continue;
          for (const JointVector& q : sol.solutions) {
            if (world.is_valid(q)) {
              cc.other_branch = true;
              break;
            }
          }
        }
      }
    };
    parallel_for(jobs.size(), c.threads, [&](std::size_t k) {
      classify(jobs[k]);
      cov_progress.tick();
    });
    cov_bar.finish();
    out.coverage = std::move(jobs);
    std::size_t n_cls[4] = {0, 0, 0, 0}, n_other_branch = 0;
    std::set<std::array<int, 3>> cells_with_goal, cells_covered;
    for (const CoverageCell& cc : out.coverage) {
      n_cls[static_cast<int>(cc.cls)]++;
      n_other_branch += cc.other_branch ? 1 : 0;
      const std::array<int, 3> key{cc.ix, cc.iy, cc.iz};
      if (cc.cls == CoverageClass::kCovered || cc.cls == CoverageClass::kReachableOnly) cells_with_goal.insert(key);
      if (cc.cls == CoverageClass::kCovered) cells_covered.insert(key);
    }
    const double reach = static_cast<double>(n_cls[0] + n_cls[1]);
    out.stats["coverage"] = {
        {"surface_cells", cells_list.size()},
        {"collision_free_on_another_ik_branch_only", n_other_branch},
        {"directions", 33},
        {"cell_directions", out.coverage.size()},
        {"covered", n_cls[0]},
        {"reachable_not_covered", n_cls[1]},
        {"unreachable", n_cls[2]},
        {"in_collision", n_cls[3]},
        {"reachable_fraction", static_cast<double>(reach) / static_cast<double>(out.coverage.size())},
        {"covered_of_reachable", reach > 0 ? static_cast<double>(n_cls[0]) / reach : 0.0},
        {"cells_with_a_goal_state", cells_with_goal.size()},
        {"cells_covered_for_some_direction", cells_covered.size()},
    };
  }

  // ---- statistics ------------------------------------------------------------------------------------------
  const CtmpStats& st = result.stats;
  nlohmann::json& s = out.stats;
  s["goal_states"] = st.goal_states;
  s["valid_states"] = st.valid_states;
  s["covered_states"] = st.covered_states;
  s["uncovered_valid_states"] = st.uncovered_valid;
  s["regions"] = st.regions;
  s["bad_attractors"] = st.bad_attractors;
  s["rescue_regions"] = st.rescue_regions;
  s["longest_chain"] = out.max_chain;
  s["chain_histogram"] = st.chain_histogram;
  s["radius_histogram"] = st.radius_histogram;
  s["membership_margin_checks"] = margin_checks;
  s["home_paths"] = {{"straight", oracle.straight_}, {"planned", oracle.planned_}, {"calls", oracle.home_calls_}};
  s["reverified_states"] = covered.size();
  s["direct_home_path_states"] = direct_count;
  s["home_clearance_m"] = out.home_clearance;
  {
    std::size_t extra_covered = 0;
    for (std::uint16_t v : out.extra_region) extra_covered += v != pavise::kExtraNotCovered ? 1 : 0;
    s["extra"] = {{"states", out.extra_key.size()},
                  {"covered", extra_covered},
                  {"pairs_needing", extra_pairs_needing},
                  {"pairs_sharing", extra_pairs_shared},
                  {"pairs_without", extra_pairs_unrescued},
                  {"max_per_pose", out.max_extra_per_pose},
                  {"free_distance_histogram", extra_distance_hist}};
  }
  std::map<std::uint32_t, std::size_t> path_hist;
  double path_len_sum = 0.0;
  for (std::size_t r = 0; r < out.regions.size(); ++r) {
    path_hist[out.regions[r].path_count]++;
    JointVector prev = out.home_q, q;
    const pavise::TableRegion& tr = out.regions[r];
    double len = 0.0;
    for (std::uint32_t w = 0; w < tr.path_count; ++w) {
      for (int j = 0; j < 7; ++j) q(j) = out.waypoints[(tr.path_first + w) * 7 + static_cast<std::uint32_t>(j)];
      len += (q - prev).norm();
      prev = q;
    }
    if (tr.path_count == 0) {
      state_joints(out.spec, LatticeState::from_key(tr.attractor), &q);
      len = (unwrap_toward(out.home_q, q) - out.home_q).norm();
    }
    path_len_sum += len;
  }
  s["stored_waypoints_histogram"] = path_hist;
  s["mean_home_path_length_rad"] = out.regions.empty() ? 0.0 : path_len_sum / static_cast<double>(out.regions.size());
  const std::size_t bytes = out.cell_begin.size() * 4 + out.position_code.size() * 4 + out.regions.size() * 16 +
                            out.waypoints.size() * 8 + out.extra_key.size() * 10 + sizeof(pavise::Table);
  s["table_bytes"] = bytes;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace pavise_host

// ---------------------------------------------------------------------------------------------------------------
// Emission. Numbers are printed losslessly (%.17g round-trips every double); arrays in index order; no timestamps.
namespace pavise_host {
namespace {

// The shortest decimal that reads back as the same double (%.17g always does; shorter is friendlier to diffs).
std::string num(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a double literal
  return s;
}

template <typename T, typename F>
void emit_array(std::ostringstream& o, const char* type, const char* name, const std::vector<T>& v, F fmt,
                int per_line) {
  o << "constexpr " << type << " " << name << "[] = {";
  if (v.empty()) o << "0";  // a zero-length array is ill-formed; the count fields say how many entries count
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k % static_cast<std::size_t>(per_line) == 0) o << "\n    ";
    o << fmt(v[k]) << (k + 1 < v.size() ? "," : "");
  }
  o << "};\n";
}

const char* axis_kind(pavise::AxisKind k) {
  switch (k) {
    case pavise::AxisKind::kCell: return "pavise::AxisKind::kCell";
    case pavise::AxisKind::kNodal: return "pavise::AxisKind::kNodal";
    case pavise::AxisKind::kWrapping: return "pavise::AxisKind::kWrapping";
  }
  return "";
}

std::string hex64(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016llxull", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::string emit_table_source(const GeneratedTable& t, const std::string& config_path) {
  const pavise::Table v = t.view();
  std::ostringstream o;
  o << "// gen/table_" << t.config.name << ".cpp: subregions and home paths for the home shield pose ("
    << num(t.config.home_shield[0]) << ", " << num(t.config.home_shield[1]) << ", " << num(t.config.home_shield[2])
    << ").\n"
    << "// Generated by " << kGeneratorVersion << " from " << config_path << ". DO NOT EDIT.\n"
    << "// Inputs hash " << hex64(t.inputs_hash)
    << " (FNV-1a 64 over the config, the URDF, the allowed-collision list, the robot parameters, the generator).\n"
    << "// Regenerate: pavise generate --config " << config_path << " --out gen/   (all tables: the `regen` target)\n"
    << "// Report: gen/table_" << t.config.name << ".report.md. Layout: include/pavise/table.hpp, docs/tables.md.\n"
    << "#include <pavise/table.hpp>\n\n"
    << "static_assert(pavise::kTableSchemaVersion == " << pavise::kTableSchemaVersion
    << ", \"this table was generated for table schema " << pavise::kTableSchemaVersion << "\");\n\n"
    << "namespace pavise {\nnamespace tables {\nnamespace {\n\n";
  emit_array(o, "std::uint32_t", "kCellBegin", t.cell_begin, [](std::uint32_t x) { return std::to_string(x); }, 16);
  emit_array(o, "std::uint16_t", "kPositionCode", t.position_code, [](std::uint16_t x) { return std::to_string(x); }, 20);
  emit_array(o, "std::uint16_t", "kStateRegion", t.state_region, [](std::uint16_t x) { return std::to_string(x); }, 20);
  emit_array(o, "TableRegion", "kRegions", t.regions,
             [](const pavise::TableRegion& r) {
               return "{" + hex64(r.attractor) + ", " + std::to_string(r.path_first) + ", " +
                      std::to_string(r.path_count) + ", " + std::to_string(r.chain_bound) + "}";
             },
             3);
  emit_array(o, "double", "kWaypoints", t.waypoints, [](double x) { return num(x); }, 7);
  emit_array(o, "std::uint64_t", "kExtraKey", t.extra_key, [](std::uint64_t x) { return hex64(x); }, 4);
  emit_array(o, "std::uint16_t", "kExtraRegion", t.extra_region, [](std::uint16_t x) { return std::to_string(x); }, 20);
  o << "\n}  // namespace\n\n"
    << "extern const Table " << t.config.name << ";\n"
    << "const Table " << t.config.name << " = {\n"
    << "    kTableSchemaVersion,\n"
    << "    \"" << t.config.name << "\",\n"
    << "    " << hex64(t.inputs_hash) << ",\n"
    << "    " << hex64(v.urdf_hash) << ",  // pr2::kUrdfHash\n"
    << "    " << hex64(v.robot_config_hash) << ",  // pr2::kConfigHash\n    {";
  for (int k = 0; k < 6; ++k) o << num(v.home_shield[k]) << (k < 5 ? ", " : "},\n    {");
  for (int k = 0; k < 7; ++k) o << num(v.home_joints[k]) << (k < 6 ? ", " : "},\n");
  o << "    {{{\n";
  for (int a = 0; a < 7; ++a) {
    const pavise::LatticeAxis& ax = v.spec.axis[static_cast<std::size_t>(a)];
    o << "        {" << axis_kind(ax.kind) << ", " << num(ax.origin) << ", " << num(ax.res) << ", " << num(ax.last)
      << ", " << ax.min_index << ", " << ax.count << "}" << (a < 6 ? ",\n" : "\n");
  }
  o << "    }}},\n"
    << "    " << (v.metric == pavise::Metric::kJoint ? "Metric::kJoint" : "Metric::kLattice") << ",\n    {";
  for (int k = 0; k < 7; ++k) o << v.weights[k] << (k < 6 ? ", " : "},\n");
  o << "    " << num(v.tie_tolerance) << ",\n    " << num(v.r_max) << ",\n";
  const pavise::TableGoalRegion& g = v.goal;
  o << "    {{" << num(g.centre[0]) << ", " << num(g.centre[1]) << ", " << num(g.centre[2]) << "}, " << num(g.radius)
    << ", {" << num(g.axis[0]) << ", " << num(g.axis[1]) << ", " << num(g.axis[2]) << "}, " << num(g.half_angle)
    << ", " << num(g.shell) << ", " << num(g.angle_margin) << ", " << g.right_half << ", " << g.yaw_first << ", "
    << g.yaw_length << ", " << g.pitch_min << ", " << g.pitch_max << ", " << hex64(g.roll_mask) << ", " << g.free_min
    << ", " << g.free_max << "},\n"
    << "    kCellBegin, " << v.cell_count << ",\n"
    << "    kPositionCode, kStateRegion, " << v.state_count << ",\n"
    << "    kRegions, " << v.region_count << ",\n"
    << "    kWaypoints, " << v.waypoint_count << ",\n"
    << "    kExtraKey, kExtraRegion, " << v.extra_count << ",\n"
    << "    " << v.max_chain << ", " << v.max_path_count << ", " << v.max_cell_states << ", " << v.max_extra_per_pose
    << ",\n"
    << "};\n\n}  // namespace tables\n}  // namespace pavise\n";
  return o.str();
}

}  // namespace pavise_host

namespace pavise_host {

std::string emit_report(const GeneratedTable& t, const std::string& config_path) {
  std::ostringstream o;
  const nlohmann::json& s = t.stats;
  o << "# Table " << t.config.name << "\n\n"
    << "Generated by " << kGeneratorVersion << " from `" << config_path << "` (inputs hash " << hex64(t.inputs_hash)
    << "). Do not edit: rerun `pavise generate --config " << config_path << " --out gen/`.\n\n"
    << "| quantity | value |\n|---|---|\n"
    << "| home shield pose (x, y, z m; roll, pitch, yaw deg) | " << t.config.home_shield[0] << ", "
    << t.config.home_shield[1] << ", " << t.config.home_shield[2] << "; " << t.config.home_shield[3] << ", "
    << t.config.home_shield[4] << ", " << t.config.home_shield[5] << " |\n"
    << "| home shield x actually used [m] | " << num(t.home_x)
    << (t.home_x != t.config.home_shield[0] ? " (the requested pose is out of reach: see docs/tables.md)" : "") << " |\n"
    << "| home joints [rad] | ";
  for (int j = 0; j < 7; ++j) o << num(t.home_q(j)) << (j < 6 ? ", " : " |\n");
  o << "| home clearance [m] | " << s.value("home_clearance_m", 0.0) << " |\n"
    << "| G_S states | " << s.value("goal_states", 0) << " |\n"
    << "| valid states (IK + collision free) | " << s.value("valid_states", 0) << " |\n"
    << "| extra goal states (free angle outside the window) / covered | " << s["extra"].value("states", 0) << " / "
    << s["extra"].value("covered", 0) << " |\n"
    << "| (cell, direction) pairs with no valid window candidate / sharing an earlier pair's extra state / "
       "left without one | "
    << s["extra"].value("pairs_needing", 0) << " / " << s["extra"].value("pairs_sharing", 0) << " / "
    << s["extra"].value("pairs_without", 0) << " |\n"
    << "| most extra states per (cell, yaw, pitch) | " << s["extra"].value("max_per_pose", 0) << " |\n"
    << "| covered states (verified) | " << s.value("covered_states", 0) << " |\n"
    << "| valid but not covered | " << s.value("uncovered_valid_states", 0) << " |\n"
    << "| subregions | " << s.value("regions", 0) << " |\n"
    << "| attractors whose home path failed | " << s.value("bad_attractors", 0) << " |\n"
    << "| longest greedy chain [steps] | " << s.value("longest_chain", 0) << " |\n"
    << "| largest directory cell [states] | " << t.max_cell_states << " |\n"
    << "| covered states with a verified direct segment from home | " << s.value("direct_home_path_states", 0) << " |\n"
    << "| home paths straight / planned | " << s["home_paths"].value("straight", 0) << " / "
    << s["home_paths"].value("planned", 0) << " |\n"
    << "| longest stored path [waypoints after home] | " << t.max_path_count << " |\n"
    << "| mean home path length [rad, joint space] | " << s.value("mean_home_path_length_rad", 0.0) << " |\n"
    << "| table bytes (arrays + header) | " << s.value("table_bytes", 0) << " |\n"
    << "| re-verified through the runtime lookup + greedy walk | " << s.value("reverified_states", 0) << " |\n\n";
  // Histograms: std::map with integer keys serialises as [[key, count], ...], with string keys as an object.
  auto histogram = [&o](const nlohmann::json& h) {
    if (h.is_object()) {
      for (auto it = h.begin(); it != h.end(); ++it) o << it.key() << ": " << it.value() << "  ";
    } else {
      for (const auto& kv : h) o << kv.at(0) << ": " << kv.at(1) << "  ";
    }
  };
  o << "Greedy chain length [steps] → covered states: ";
  histogram(s["chain_histogram"]);
  o << "\n\nSubregion radius [h units] → subregions: ";
  histogram(s["radius_histogram"]);
  o << "\n\nStored waypoints after home → subregions: ";
  histogram(s["stored_waypoints_histogram"]);
  o << "\n\nExtra goal states: free-angle distance from the window [steps of 2.5°] → states: ";
  histogram(s["extra"]["free_distance_histogram"]);
  o << "\n\n";
  if (s.contains("coverage")) {
    const nlohmann::json& c = s["coverage"];
    o << "## Task-space coverage\n\n"
      << "Every 2 cm cell of the right half of the cap that holds a surface point (" << c.value("surface_cells", 0)
      << " cells) × the 33 incoming directions of the §IV protocol on a 10° grid (yaw 0, −10, −20°; pitch −50 … 50°), "
      << "measured independently of the search. Reachable: some lattice state of the cell with that orientation, "
      << "over all 36 rolls × all 102 free angles, is collision free (FCL), each state mapped to its one "
      << "configuration by the IK rule. Covered: the table covers one of the planner's goal candidates "
      << "(goal_candidates(), extra goal states included).\n\n"
      << "| class | (cell, direction) pairs |\n|---|---|\n"
      << "| covered | " << c.value("covered", 0) << " |\n"
      << "| reachable, not covered | " << c.value("reachable_not_covered", 0) << " |\n"
      << "| unreachable | " << c.value("unreachable", 0) << " |\n"
      << "| in collision | " << c.value("in_collision", 0) << " |\n"
      << "| reachable fraction of the cap | " << c.value("reachable_fraction", 0.0) << " |\n"
      << "| covered / reachable | " << c.value("covered_of_reachable", 0.0) << " |\n"
      << "| not reachable by the IK rule, collision free on another IK branch (never coverable) | "
      << c.value("collision_free_on_another_ik_branch_only", 0) << " |\n\n"
      << "Map: `table_" << t.config.name << ".coverage.svg` (rows pitch, columns yaw; each square a cell seen "
      << "from the front, y left to right, z up).\n\n";
  }
  o << "## Configuration\n\n```json\n" << t.config.to_json().dump(2) << "\n```\n";
  return o.str();
}

std::string emit_coverage_svg(const GeneratedTable& t) {
  // Small multiples: one panel per (pitch, yaw), cells drawn at (−y, z) as seen from in front of the robot.
  int y_min = 1 << 20, y_max = -(1 << 20), z_min = 1 << 20, z_max = -(1 << 20);
  for (const CoverageCell& c : t.coverage) {
    y_min = std::min(y_min, c.iy), y_max = std::max(y_max, c.iy);
    z_min = std::min(z_min, c.iz), z_max = std::max(z_max, c.iz);
  }
  const int px = 5, pw = (y_max - y_min + 1) * px + 10, ph = (z_max - z_min + 1) * px + 22;
  const int cols = 3, rows = 11, left = 60, top = 40;
  const int width = left + cols * pw + 20, height = top + rows * ph + 60;
  const char* colour[4] = {"#2e7d32", "#f9a825", "#bdbdbd", "#c62828"};
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"16\" font-size=\"14\">table " << t.config.name
    << ": task-space coverage (rows: pitch, columns: yaw)</text>\n";
  for (int col = 0; col < cols; ++col) {
    o << "<text x=\"" << left + col * pw + pw / 2 - 20 << "\" y=\"32\">yaw " << -10 * col << "°</text>\n";
  }
  for (int row = 0; row < rows; ++row) {
    o << "<text x=\"4\" y=\"" << top + row * ph + ph / 2 << "\">pitch " << -50 + 10 * row << "°</text>\n";
  }
  // One <path> per class: "Mx yh5v5h-5z" per cell keeps the file small.
  std::string paths[4];
  for (const CoverageCell& c : t.coverage) {
    const int col = -c.yaw_deg / 10, row = (c.pitch_deg + 50) / 10;
    // Seen from the front of the robot the viewer's left is the robot's right (y < 0); y grows to the right.
    const int x = left + col * pw + (c.iy - y_min) * px;
    const int y = top + row * ph + (z_max - c.iz) * px;
    paths[static_cast<int>(c.cls)] += "M" + std::to_string(x) + " " + std::to_string(y) + "h5v5h-5z";
  }
  for (int k = 0; k < 4; ++k) {
    if (!paths[k].empty()) o << "<path fill=\"" << colour[k] << "\" d=\"" << paths[k] << "\"/>\n";
  }
  const char* label[4] = {"covered", "reachable, not covered", "unreachable", "in collision"};
  for (int k = 0; k < 4; ++k) {
    const int x = left + k * 150, y = height - 30;
    o << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"10\" height=\"10\" fill=\"" << colour[k] << "\"/>"
      << "<text x=\"" << x + 14 << "\" y=\"" << y + 10 << "\">" << label[k] << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace pavise_host
