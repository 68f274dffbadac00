// The generator's robot oracle (runtime IK + the FCL collision world) and the choice of the home configuration.
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/mirror.hpp>
#include <pavise/robot.hpp>

#include <cmath>
#include <stdexcept>

#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;
using pavise::Status;
// Continuous joints take the short way, exactly as the runtime planner unwraps consecutive waypoints.
using pavise::robot::unwrap_toward;

RobotOracle::RobotOracle(const pavise::LatticeSpec& spec, const CollisionWorld& world, const JointVector& home,
                         int threads, const HomePlannerHook& planner, bool left)
    : spec_(spec), world_(world), home_(home), left_(left), threads_(std::max(1, threads)), planner_(planner) {}

bool RobotOracle::valid(const LatticeState& s) {
  JointVector q;
  if (arm_state_joints(spec_, left_, s, &q) != Status::kOk) return false;
  return world_.is_valid(q);
}

bool RobotOracle::edge_ok(const LatticeState& s, const LatticeState& t) {
  JointVector a, b;
  if (arm_state_joints(spec_, left_, s, &a) != Status::kOk || arm_state_joints(spec_, left_, t, &b) != Status::kOk)
    return false;
  // Symmetric: the segment t->s is the same set of configurations shifted by whole turns on continuous joints.
  return world_.check_segment(a, unwrap_toward(a, b), false).valid;
}

bool RobotOracle::plan_home(const LatticeState& attractor, std::vector<JointVector>* path) {
  JointVector q;
  if (arm_state_joints(spec_, left_, attractor, &q) != Status::kOk) return false;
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

void RobotOracle::valid_batch(const std::vector<LatticeState>& states, std::vector<std::uint8_t>* out) {
  out->assign(states.size(), 0);
  parallel_for(states.size(), threads_, [&](std::size_t k) {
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

void RobotOracle::set_validity_cache(const std::vector<std::uint64_t>* keys, const std::vector<std::uint8_t>* valid) {
  cache_keys_ = keys;
  cache_valid_ = valid;
}

void RobotOracle::edge_batch(const std::vector<std::pair<LatticeState, LatticeState>>& edges,
                             std::vector<std::uint8_t>* out) {
  out->assign(edges.size(), 0);
  parallel_for(edges.size(), threads_,
               [&](std::size_t k) { (*out)[k] = edge_ok(edges[k].first, edges[k].second) ? 1 : 0; });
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

pavise::Pose home_shield_pose(const GeneratorConfig& c) {
  pavise::Pose pose;
  const pavise::Mat3 r =
      pavise::rotation_zyx(c.home_shield[3] * kDeg, c.home_shield[4] * kDeg, c.home_shield[5] * kDeg);
  const pavise::Vec3 p(c.home_shield[0], c.home_shield[1], c.home_shield[2]);
  if (c.home_point == "disc") {
    pose.rotation = r;
    pose.position = p;
    return pose;
  }
  // The wrist reading: r is the wrist frame (r_wrist_roll_link = r_gripper_palm_link, whose origin is the wrist
  // centre); the disc is the fixed chain wrist -> tool frame -> shield_link ahead of it.
  const auto& mr = pavise::pr2::kShieldMountRotation;
  pavise::Mat3 mount;
  mount << mr[0], mr[1], mr[2], mr[3], mr[4], mr[5], mr[6], mr[7], mr[8];
  const pavise::Vec3 tool(pavise::pr2::kWristToTool[0], pavise::pr2::kWristToTool[1], pavise::pr2::kWristToTool[2]);
  const pavise::Vec3 m(pavise::pr2::kShieldMountPosition[0], pavise::pr2::kShieldMountPosition[1],
                       pavise::pr2::kShieldMountPosition[2]);
  pose.rotation = r * mount;
  pose.position = p + r * (tool + m);
  return pose;
}

JointVector choose_home(const GeneratorConfig& c, const pavise::LatticeSpec& spec, const CollisionWorld& world,
                        double* clearance, double* used_x) {
  pavise::Pose pose = home_shield_pose(c);
  const pavise::Vec3 requested = pose.position;
  const pavise::LatticeAxis& fa = spec.axis[pavise::kAxisFree];
  const double target = 0.5 * (pavise::axis_value(fa, c.free_min) + pavise::axis_value(fa, c.free_max));
  // The wrist reading takes the pose as given: no move forward.
  const int max_mm = c.home_point == "wrist" ? 0 : 300;
  for (int mm = 0; mm <= max_mm; ++mm) {
    const double x = requested.x() + 0.001 * mm;
    pose.position = pavise::Vec3(x, requested.y(), requested.z());
    bool found = false, found_clear = false;
    double best_clear = -1e300, best_gap = 1e300, best_any = -1e300;
    JointVector q_clear = JointVector::Zero(), q_any = JointVector::Zero();
    for (int i = 0; i < fa.count; ++i) {
      JointVector q;
      const double f = pavise::axis_value(fa, i);
      // The left patch: the left arm's IK at the left free angle -f (its window is the right one's negated).
      const Status st =
          left_arm(c) ? pavise::ik_selected(pavise::Arm::kLeft, pose, -f, &q) : pavise::ik_selected(pose, f, &q);
      if (st != Status::kOk || !world.is_valid(q)) continue;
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
  throw std::runtime_error(c.home_point == "wrist"
                               ? "no collision-free IK solution for the home wrist pose"
                               : "no collision-free IK solution for the home shield pose within 0.3 m ahead of it");
}

JointVector explicit_home(const GeneratorConfig& c, const CollisionWorld& world, double* clearance) {
  JointVector q;
  for (int k = 0; k < pavise::kArmJoints; ++k) q(k) = c.home_joints.at(static_cast<std::size_t>(k));
  const bool within =
      left_arm(c) ? pavise::within_soft_limits(pavise::Arm::kLeft, q) : pavise::robot::within_soft_limits(q);
  if (!q.allFinite() || !within) throw std::runtime_error("home_joints: not finite or outside the soft joint limits");
  if (!world.is_valid(q)) throw std::runtime_error("home_joints: the home configuration is in collision");
  *clearance = world.min_distance(q);
  if (*clearance < kHomeMinClearance)
    throw std::runtime_error("home_joints: clearance " + std::to_string(*clearance) + " m is below the required " +
                             std::to_string(kHomeMinClearance) + " m");
  return q;
}

std::array<double, 6> pose_xyzrpy(const pavise::Pose& p) {
  const pavise::Mat3& r = p.rotation;
  return {p.position(0),
          p.position(1),
          p.position(2),
          std::atan2(r(2, 1), r(2, 2)),
          std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0))),
          std::atan2(r(1, 0), r(0, 0))};
}

std::array<double, 6> shield_pose_xyzrpy(const JointVector& q) {
  pavise::Pose p;
  if (pavise::shield_pose(q, &p) != Status::kOk) throw std::runtime_error("shield pose of the home failed");
  return pose_xyzrpy(p);
}

std::array<double, 7> mirror_arm_joints(const JointVector& q) { return {-q(0), q(1), -q(2), q(3), -q(4), q(5), -q(6)}; }

CollisionWorldOptions world_options(const GeneratorConfig& c, const JointVector& home) {
  CollisionWorldOptions o;
  if (left_arm(c)) {
    o.left_arm_moves = true;
    o.right_arm_joints = mirror_arm_joints(home);
    return o;
  }
  if (c.other_arm == "mirrored_home") {
    o.left_arm_at_joints = true;
    o.left_arm_joints = mirror_arm_joints(home);
  }
  return o;
}

CollisionWorldOptions home_choice_world_options(const GeneratorConfig& c) {
  CollisionWorldOptions o;
  if (left_arm(c)) {
    JointVector tucked;
    for (int k = 0; k < pavise::kArmJoints; ++k) tucked(k) = kLeftTucked[static_cast<std::size_t>(k)];
    o.left_arm_moves = true;
    o.right_arm_joints = mirror_arm_joints(tucked);
    o.right_arm_shield = false;  // a tucked arm carries no shield
  }
  return o;
}

}  // namespace generate
}  // namespace pavise_host
