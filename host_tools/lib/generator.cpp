// The table generator: G_S, the robot oracle (runtime IK + FCL collision world), CTMP preprocessing, the exact
// lookup index, an end-to-end re-verification through the runtime's own lookup and greedy walk, and emission. This
// file holds the configuration, the inputs hash and the order of the stages; each stage lives in the
// generate_*.cpp file named after it (generate_stages.hpp).
#include "generator.hpp"

#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>

#include <algorithm>
#include <chrono>
#include <optional>
#include <set>
#include <stdexcept>

#include "emit_constants.hpp"
#include "generate_stages.hpp"
#include "hash.hpp"
#include "home_planner_hook.hpp"

namespace pavise_host {

using generate::kDeg;

std::uint64_t table_inputs_hash(const GeneratorConfig& c) {
  std::string all = c.to_json().dump();
  all += read_file_text(default_urdf_path());
  all += read_file_text(default_acm_path());
  all += read_file_text(default_robot_params_path());
  all += generate::kGeneratorVersion;
  return fnv1a64(all);
}

GeneratorConfig GeneratorConfig::from_json(const nlohmann::json& j) {
  GeneratorConfig c;
  const std::set<std::string> known = {"name",
                                       "home_shield",
                                       "home_point",
                                       "output",
                                       "home_joints",
                                       "other_arm",
                                       "arm",
                                       "limit_profile",
                                       "metric",
                                       "weights",
                                       "r_max",
                                       "tie_tolerance",
                                       "shell",
                                       "angle_margin",
                                       "yaw_deg",
                                       "pitch_deg",
                                       "roll_indices",
                                       "free_angle_indices",
                                       "direct_free_indices",
                                       "patch",
                                       "seed",
                                       "threads",
                                       "planner_seed",
                                       "planner_max_iterations",
                                       "coverage",
                                       "extra_goal_states",
                                       "comment"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (known.count(it.key()) == 0) throw std::runtime_error("unknown generator config key: " + it.key());
  }
  c.name = j.value("name", c.name);
  if (j.contains("home_shield")) c.home_shield = j.at("home_shield").get<std::array<double, 6>>();
  c.home_point = j.value("home_point", c.home_point);
  if (c.home_point != "disc" && c.home_point != "wrist")
    throw std::runtime_error("home_point must be \"disc\" or \"wrist\"");
  c.output = j.value("output", c.output);
  if (c.output != "source" && c.output != "table_file")
    throw std::runtime_error("output must be \"source\" or \"table_file\"");
  if (j.contains("home_joints")) {
    c.home_joints = j.at("home_joints").get<std::vector<double>>();
    if (c.home_joints.size() != 7) throw std::runtime_error("generator config: home_joints needs 7 values [rad]");
  }
  c.other_arm = j.value("other_arm", c.other_arm);
  if (c.other_arm != "tucked" && c.other_arm != "mirrored_home")
    throw std::runtime_error("generator config: other_arm must be \"tucked\" or \"mirrored_home\", not " + c.other_arm);
  c.arm = j.value("arm", c.arm);
  if (c.arm != "right" && c.arm != "left")
    throw std::runtime_error("generator config: arm must be \"right\" or \"left\", not " + c.arm);
  if (c.arm == "left" && c.other_arm != "mirrored_home")
    throw std::runtime_error("generator config: arm \"left\" needs other_arm \"mirrored_home\"");
  c.limit_profile = j.value("limit_profile", c.limit_profile);
  if (c.limit_profile.empty() || c.limit_profile.size() > pavise::kMaxLimitProfileName)
    throw std::runtime_error("generator config: limit_profile needs 1 to 31 characters");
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
  if (j.contains("direct_free_indices")) {
    c.direct_free_min = j.at("direct_free_indices").at(0).get<int>();
    c.direct_free_max = j.at("direct_free_indices").at(1).get<int>();
    if (c.direct_free_min < 0 || c.direct_free_min > c.free_min || c.direct_free_max < c.free_max)
      throw std::runtime_error("generator config: direct_free_indices must contain free_angle_indices");
    if (c.output != "source" || c.arm != "right")
      throw std::runtime_error("generator config: direct_free_indices needs output \"source\" and arm \"right\"");
  }
  if (j.contains("patch")) c.patch = j.at("patch").get<std::vector<double>>();
  c.seed = j.value("seed", c.seed);
  c.threads = j.value("threads", c.threads);
  c.planner_seed = j.value("planner_seed", c.planner_seed);
  c.planner_max_iterations = j.value("planner_max_iterations", c.planner_max_iterations);
  c.coverage = j.value("coverage", c.coverage);
  c.extra_goal_states = j.value("extra_goal_states", c.extra_goal_states);
  // The coverage map classifies with the right arm's IK and world; the joint metric maps states with it.
  if (c.arm == "left" && c.metric != "lattice")
    throw std::runtime_error("generator config: arm \"left\" needs the lattice metric");
  // The coverage map classifies with the right arm's IK and world.
  if (c.arm == "left" && c.coverage)
    throw std::runtime_error("generator config: arm \"left\" has no coverage map (set coverage false)");
  return c;
}

nlohmann::json GeneratorConfig::to_json() const {
  // `threads` is deliberately not part of the identity: the output does not depend on it.
  nlohmann::json j;
  j["name"] = name;
  j["home_shield"] = home_shield;
  // Written only when not the default, so the inputs hash of every table made before these keys stays the same.
  if (home_point != "disc") j["home_point"] = home_point;
  if (output != "source") j["output"] = output;
  // Written only when set, so the inputs hash of a table without them keeps its meaning.
  if (!home_joints.empty()) j["home_joints"] = home_joints;
  j["other_arm"] = other_arm;
  if (arm != "right") j["arm"] = arm;  // only when set: the right tables' inputs hashes stay as they were
  j["limit_profile"] = limit_profile;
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
  if (direct_free_min >= 0) j["direct_free_indices"] = {direct_free_min, direct_free_max};  // only when set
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
  for (int k = 0; k < 6; ++k) t.home_shield[k] = home_shield[static_cast<std::size_t>(k)];
  for (int k = 0; k < pavise::kArmJoints; ++k) t.home_joints[k] = home_q(k);
  t.other_arm = config.other_arm == "mirrored_home" ? pavise::OtherArm::kMirroredHome : pavise::OtherArm::kTucked;
  for (int k = 0; k < pavise::kArmJoints; ++k) t.other_arm_joints[k] = other_arm_q[static_cast<std::size_t>(k)];
  t.limit_profile = config.limit_profile.c_str();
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

GeneratedTable generate_table(const GeneratorConfig& c, bool show_progress) {
  using namespace generate;
  const auto t0 = std::chrono::steady_clock::now();
  GeneratedTable out;  // lives to the end: the oracle and a joint-metric heuristic point at out.spec
  out.config = c;
  out.inputs_hash = table_inputs_hash(c);

  // Goal set: the lattice and the cap window, the heuristic, the home, the window's validity.
  const pavise::CapGoalRegion region = make_goal_window(c, &out);
  const pavise::Heuristic h = make_heuristic(c, out.spec);
  // The home is chosen in the world with the left arm tucked; with other_arm "mirrored_home" the world is then
  // rebuilt with the left arm at the home's mirror image, and the home must keep its clearance there too.
  // The left patch chooses its home in the mirror image of that world (home_choice_world_options).
  CollisionWorld tucked{home_choice_world_options(c)};
  if (c.home_joints.empty()) {
    out.home_q = choose_home(c, out.spec, tucked, &out.home_clearance, &out.home_x);
    // The disc's pose: the configured one (disc reading, x moved to home_x if it had to be) or the disc ahead of
    // the configured wrist pose (wrist reading; the mount has no rotation, so the disc's angles are the wrist's).
    const pavise::Pose disc = home_shield_pose(c);
    if (!disc.rotation.isApprox(
            pavise::rotation_zyx(c.home_shield[3] * kDeg, c.home_shield[4] * kDeg, c.home_shield[5] * kDeg))) {
      throw std::runtime_error("the wrist reading of the home assumes a shield mount without rotation");
    }
    for (int k = 0; k < 6; ++k) {
      const std::size_t u = static_cast<std::size_t>(k);
      out.home_shield[u] = k < 3 ? disc.position(k) : c.home_shield[u] * kDeg;
    }
    out.home_shield[0] = out.home_x;
  } else {
    out.home_q = explicit_home(c, tucked, &out.home_clearance);
    out.home_shield = left_arm(c) ? left_shield_pose_xyzrpy(out.home_q) : shield_pose_xyzrpy(out.home_q);
    out.home_x = out.home_shield[0];
  }
  const CollisionWorldOptions wo = world_options(c, out.home_q);
  // The other arm's joints: the left arm's (right tables), or the resting right arm's (the left patch).
  const bool two_arms = wo.left_arm_at_joints || wo.left_arm_moves;
  out.other_arm_q = wo.left_arm_moves ? wo.right_arm_joints : wo.left_arm_at_joints ? wo.left_arm_joints : kLeftTucked;
  std::optional<CollisionWorld> mirrored;
  if (two_arms) mirrored.emplace(wo);
  const CollisionWorld& world = mirrored ? *mirrored : tucked;
  if (two_arms) {
    if (!world.is_valid(out.home_q)) throw std::runtime_error("the home collides with the other arm at its mirror");
    out.home_clearance = std::min(out.home_clearance, world.min_distance(out.home_q));
    if (out.home_clearance < 0.01) throw std::runtime_error("the home is within 1 cm of the other arm at its mirror");
  }
  RobotOracle oracle(out.spec, world, out.home_q, c.threads,
                     make_home_planner(c.planner_seed, c.planner_max_iterations), left_arm(c));
  const WindowStates window = window_validity(region, oracle, c.name, show_progress);
  oracle.set_validity_cache(&window.keys, &window.valid);

  // Extra goal states, then G_S = window + E and the shared predicate over it.
  const ExtraGoals extra = choose_extra_goals(c, out, region, window, oracle);
  const std::vector<std::uint64_t> extra_order = extra_order_keys(extra.keys);
  pavise::TableGoal table_goal;
  table_goal.cap = region;
  table_goal.extra_key = extra_order.data();
  table_goal.extra_count = static_cast<std::uint32_t>(extra_order.size());
  const std::vector<pavise::LatticeState> goal_states = goal_set(window, extra.keys);
  RunFacts facts;
  facts.margin_checks = prove_membership_margins(out.spec, region, goal_states);
  if (left_arm(c)) facts.left_half_checks = prove_left_half(out.spec, out.goal, goal_states);

  const CtmpResult result =
      preprocess(c, out.spec, h, table_goal, oracle, window, extra.keys, goal_states, show_progress);
  const DirectSegments direct = direct_segments(c, out, world, result, show_progress);
  build_index(result, direct, extra.keys, extra_order, &out);
  facts.reverified = reverify(c, out, result, direct, oracle, show_progress);
  measure_coverage(c, world, show_progress, &out);
  if (c.direct_free_min >= 0) facts.direct_goals = direct_goal_states(c, world, oracle, show_progress, &out);

  facts.result = &result;
  facts.extra = &extra;
  facts.direct = &direct;
  facts.oracle = &oracle;
  record_statistics(facts, &out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace pavise_host
