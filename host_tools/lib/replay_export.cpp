#include "replay_export.hpp"

#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/mirror.hpp>
#include <pavise/robot.hpp>
#include <pavise/status.hpp>

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "collision_world.hpp"

namespace pavise_host {
namespace {

using nlohmann::json;

// Rounded to kReplayQuantum: k / 1e5 with k integral is the double nearest k * 1e-5, which nlohmann prints in its
// short form. "+ 0.0" turns -0 into 0.
double rounded(double x) {
  const double scale = std::round(1.0 / kReplayQuantum);
  return std::round(x * scale) / scale + 0.0;
}

template <typename Derived>
void append(json& a, const Eigen::MatrixBase<Derived>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(rounded(v(i)));
}

template <typename Derived>
json array_of(const Eigen::MatrixBase<Derived>& v) {
  json a = json::array();
  append(a, v);
  return a;
}

json quaternion_of(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return json::array({rounded(q.x()), rounded(q.y()), rounded(q.z()), rounded(q.w())});
}

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

//! The 9 ArmFrame origins as 27 numbers.
json frame_origins(const pavise::ArmPoses& poses) {
  json a = json::array();
  for (const pavise::Pose& f : poses.frames) append(a, f.position);
  return a;
}

//! Same, from a configuration; an empty array if FK refuses q.
json frame_origins(const pavise::JointVector& q) {
  pavise::ArmPoses poses;
  return pavise::arm_poses(q, &poses) == pavise::Status::kOk ? frame_origins(poses) : json::array();
}

//! The 9 frame origins of either arm at q (the left arm's l_* frames through its FK); empty if FK refuses q.
json frame_origins(pavise::Arm arm, const pavise::JointVector& q) {
  pavise::ArmPoses poses;
  return pavise::arm_poses(arm, q, &poses) == pavise::Status::kOk ? frame_origins(poses) : json::array();
}

//! An arm at rest: {side, joints, origins, shield {p, normal} | null (a tucked arm carries none)}.
json resting_arm_json(pavise::Arm arm, const pavise::JointVector& q, bool with_shield) {
  json j;
  j["side"] = pavise::arm_name(arm);
  j["joints"] = array_of(q);
  j["origins"] = frame_origins(arm, q);
  pavise::Pose shield;
  j["shield"] = nullptr;
  if (with_shield && pavise::shield_pose(arm, q, &shield) == pavise::Status::kOk)
    j["shield"] = {{"p", array_of(shield.position)}, {"normal", array_of(pavise::shield_normal(shield))}};
  return j;
}

//! The other arm while `moving` moves on table t: the left arm as the table's world holds it (tucked, or at the
//! home's mirror with its shield), or, while the left arm moves, the right arm resting at the table's home.
json resting_arm_json(const pavise::Table& t, pavise::Arm moving) {
  if (moving == pavise::Arm::kLeft) return resting_arm_json(pavise::Arm::kRight, pavise::table_home(t), true);
  pavise::JointVector q;
  for (int k = 0; k < pavise::kArmJoints; ++k) q(k) = t.other_arm_joints[k];
  json j = resting_arm_json(pavise::Arm::kLeft, q, t.other_arm == pavise::OtherArm::kMirroredHome);
  j["kind"] = t.other_arm == pavise::OtherArm::kMirroredHome ? "mirrored_home" : "tucked";
  return j;
}

json table_json(const pavise::Table& t) {
  json j;
  const pavise::TableGoalRegion& g = t.goal;
  j["surface"] = {{"centre", array_of(Eigen::Vector3d(g.centre[0], g.centre[1], g.centre[2]))},
                  {"radius", rounded(g.radius)},
                  {"axis", array_of(Eigen::Vector3d(g.axis[0], g.axis[1], g.axis[2]))},
                  {"half_angle", rounded(g.half_angle)}};
  j["right_half"] = g.right_half != 0;
  const pavise::JointVector home = pavise::table_home(t);
  pavise::Pose shield;
  json h;
  h["joints"] = array_of(home);
  h["xyzrpy"] = json::array();
  for (double v : t.home_shield) h["xyzrpy"].push_back(rounded(v));
  if (pavise::shield_pose(home, &shield) == pavise::Status::kOk)
    h["shield"] = {{"p", array_of(shield.position)}, {"normal", array_of(pavise::shield_normal(shield))}};
  h["origins"] = frame_origins(home);
  j["home"] = h;
  j["serves_both_arms"] = pavise::table_serves_both_arms(t);
  j["other_arm"] = resting_arm_json(t, pavise::Arm::kRight);
  return j;
}

json throw_json(const ReplayThrow& r, double dt) {
  const pavise::Plan& p = r.plan;
  const Throw& th = r.th;
  json j;
  j["table"] = r.table->name;
  j["status"] = pavise::status_name(p.status);
  j["message"] = pavise::to_string(p.status);
  j["index"] = th.index;
  j["throw"] = {{"p0", array_of(th.start.position)},
                {"v0", array_of(th.start.velocity)},
                {"azimuth", rounded(th.azimuth)},
                {"speed", rounded(th.speed)},
                {"height", rounded(th.height)},
                {"pitch", rounded(th.pitch)},
                {"aimed_point", array_of(th.aimed_point)},
                {"aimed_time", rounded(th.aimed_time)}};
  if (p.landing.has_landing) {
    j["landing"] = {{"t", rounded(p.landing.time)},
                    {"p", array_of(p.landing.point)},
                    {"v", array_of(p.landing.velocity)},
                    {"on_cap", p.landing.on_cap},
                    {"angle", rounded(p.landing.angle)}};
  } else {
    j["landing"] = nullptr;
  }
  j["has_plan"] = p.has_plan;
  j["in_time"] = p.status == pavise::Status::kOk;
  j["arrival_time"] = rounded(p.arrival_time);  // the crossing of the goal's disc plane for an offset goal
  j["offset"] = rounded(p.offset);              // [m] where the path crosses the disc, from its centre
  j["execution_time"] = p.has_plan ? json(rounded(p.execution_time)) : json(nullptr);
  j["margin"] = p.has_plan ? json(rounded(p.margin)) : json(nullptr);
  j["plan_us"] = rounded(r.plan_us);
  j["dt"] = dt;
  if (p.has_plan) {
    j["goal"] = {{"p", array_of(p.goal_pose.position)},
                 {"normal", array_of(pavise::shield_normal(p.goal_pose))},
                 {"joints", array_of(p.goal_joints)}};
  } else {
    j["goal"] = nullptr;
  }

  // The object's flight: p(t) = p0 + v0 t - g/2 t^2 e_z (the planner's own model, landing.hpp).
  const double execution = p.has_plan ? p.execution_time : 0.0;
  const double t_end = std::max(p.landing.has_landing ? p.arrival_time : 0.0, execution) + kReplayTail;
  json object = json::array();
  const long n_object = static_cast<long>(std::ceil(t_end / dt));
  for (long k = 0; k <= n_object; ++k) {
    const double t = static_cast<double>(k) * dt;
    object.push_back(array_of(object_position(th.start, t)));
  }
  j["object"] = object;

  // The arm that moves (a left plan's trajectory is in the left arm's joints) and the other one at rest.
  const pavise::Arm moving = p.has_plan ? p.arm : pavise::Arm::kRight;
  j["arm_side"] = pavise::arm_name(moving);
  j["resting_arm"] = resting_arm_json(*r.table, moving);

  // The arm: every dt over [0, execution_time], the last sample exactly at execution_time (the shield at the goal).
  json arm = json::array(), shield = json::array();
  if (p.has_plan && p.trajectory.waypoints.size() > 0) {
    const double duration = p.trajectory.duration;
    const long n_arm = static_cast<long>(std::ceil(duration / dt - 1e-9));
    for (long k = 0; k <= n_arm; ++k) {
      const double t = std::min(static_cast<double>(k) * dt, duration);
      pavise::TrajectorySample s;
      if (pavise::sample(p.trajectory, t, &s) != pavise::Status::kOk) break;
      pavise::ArmPoses poses;
      if (pavise::arm_poses(moving, s.position, &poses) != pavise::Status::kOk) break;
      arm.push_back(frame_origins(poses));
      const pavise::Pose& d = poses[pavise::ArmFrame::kShield];
      json c = json::array();
      append(c, d.position);
      append(c, pavise::shield_normal(d));
      shield.push_back(c);
    }
  }
  j["arm"] = arm;
  j["shield"] = shield;
  return j;
}

}  // namespace

json replay_body_json(const std::string& urdf_path) {
  const std::string path = urdf_path.empty() ? default_urdf_path() : urdf_path;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model || !model->getRoot()) throw std::runtime_error("replay: cannot parse URDF " + path);
  json body = json::array();
  // Walk from the root; the torso at the runtime's height, every other movable joint ends the walk (the right arm,
  // drawn from FK per sample; this URDF fixes head and left arm).
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> walk =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& pose) {
        for (const urdf::CollisionSharedPtr& c : link->collision_array) {
          if (!c || !c->geometry) continue;
          const Eigen::Isometry3d w = pose * to_iso(c->origin);
          json e;
          e["link"] = link->name;
          e["p"] = array_of(Eigen::Vector3d(w.translation()));
          e["q"] = quaternion_of(w.linear());
          switch (c->geometry->type) {
            case urdf::Geometry::BOX: {
              const auto& b = static_cast<const urdf::Box&>(*c->geometry);
              e["type"] = "box";
              e["size"] = array_of(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z));
              break;
            }
            case urdf::Geometry::CYLINDER: {
              const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
              e["type"] = "cylinder";
              e["radius"] = rounded(y.radius);
              e["length"] = rounded(y.length);
              break;
            }
            case urdf::Geometry::SPHERE: {
              e["type"] = "sphere";
              e["radius"] = rounded(static_cast<const urdf::Sphere&>(*c->geometry).radius);
              break;
            }
            default:
              continue;  // meshes: this URDF has none
          }
          body.push_back(e);
        }
        for (const urdf::JointSharedPtr& jt : link->child_joints) {
          Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
          if (jt->name == "torso_lift_joint") {
            motion.translation() = pavise::robot::kTorsoLift * Eigen::Vector3d(jt->axis.x, jt->axis.y, jt->axis.z);
          } else if (jt->type != urdf::Joint::FIXED) {
            continue;
          }
          const urdf::LinkConstSharedPtr child = model->getLink(jt->child_link_name);
          if (child) walk(child, pose * to_iso(jt->parent_to_joint_origin_transform) * motion);
        }
      };
  walk(model->getRoot(), Eigen::Isometry3d::Identity());
  return body;
}

namespace {

// The document without throws: surface, robot, the tables in `used` (or `empty_table` when none).
json document_json(const std::vector<const pavise::Table*>& used, double dt, const pavise::Table* empty_table) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::runtime_error("replay: dt must be positive");
  json j;
  j["schema"] = "pavise-replay";
  j["version"] = 1;
  j["dt"] = dt;
  j["gravity"] = pavise::kGravity;

  json robot;
  robot["shield_radius"] = pavise::robot::kShieldRadius;
  const pavise::Pose torso = pavise::torso_pose();
  robot["torso_pose"] = {{"p", array_of(torso.position)}, {"q", quaternion_of(torso.rotation)}};
  robot["torso_lift"] = pavise::robot::kTorsoLift;
  robot["frames"] = json::array();
  for (int f = 0; f < pavise::kArmFrames; ++f) robot["frames"].push_back(pavise::arm_frame_link(f));
  robot["body"] = replay_body_json();
  j["robot"] = robot;

  json tables = json::object();
  for (const pavise::Table* t : used)
    if (t != nullptr && !tables.contains(t->name)) tables[t->name] = table_json(*t);
  if (used.empty()) {
    // Still a drawable document: the surface and home of the table the caller names.
    if (empty_table != nullptr) tables[empty_table->name] = table_json(*empty_table);
  }
  j["tables"] = tables;
  const std::string first =
      used.empty() ? (tables.empty() ? std::string() : tables.begin().key()) : std::string(used.front()->name);
  j["surface"] = first.empty() ? json(nullptr) : tables[first]["surface"];
  j["default_table"] = first;
  j["throws"] = json::array();
  return j;
}

json pose_json(const pavise::Pose& d) {
  return {{"p", array_of(d.position)}, {"normal", array_of(pavise::shield_normal(d))}};
}

json closed_loop_throw_json(const pavise::Table& table, const ClosedLoopThrow& r, double dt) {
  const PolicyOutcome& b = r.policy[static_cast<int>(Policy::kBlocker)];
  const ExecutedChain& chain = r.blocker_chain;
  const Throw& th = r.th;
  json j;
  j["table"] = table.name;
  j["perception"] = "stereo";
  j["policy"] = policy_name(Policy::kBlocker);
  j["status"] = pavise::status_name(b.status);
  j["message"] = pavise::to_string(b.status);
  j["index"] = th.index;
  j["throw"] = {{"p0", array_of(th.start.position)},
                {"v0", array_of(th.start.velocity)},
                {"azimuth", rounded(th.azimuth)},
                {"speed", rounded(th.speed)},
                {"height", rounded(th.height)},
                {"pitch", rounded(th.pitch)},
                {"aimed_point", array_of(th.aimed_point)},
                {"aimed_time", rounded(th.aimed_time)}};
  const pavise::LandingPrediction truth = pavise::predict_landing(th.start, pavise::default_surface());
  if (truth.has_landing) {
    j["landing"] = {{"t", rounded(truth.time)},
                    {"p", array_of(truth.point)},
                    {"v", array_of(truth.velocity)},
                    {"on_cap", truth.on_cap},
                    {"angle", rounded(truth.angle)}};
  } else {
    j["landing"] = nullptr;
  }
  const bool moved = chain.moved();
  const double execution = moved ? chain.end_time() : 0.0;
  j["has_plan"] = moved;
  j["in_time"] = b.in_time;
  j["blocked"] = b.blocked;
  j["crossing_distance"] = std::isfinite(b.crossing_distance) ? json(rounded(b.crossing_distance)) : json(nullptr);
  j["detection_time"] = rounded(r.detection_time);
  j["arrival_time"] = rounded(r.arrival);
  j["execution_time"] = moved ? json(rounded(execution)) : json(nullptr);
  j["margin"] = moved ? json(rounded(r.arrival - execution)) : json(nullptr);
  j["plan_us"] = nullptr;
  j["dt"] = dt;
  // The blocker's executed chain is one arm's (a replan never switches arms).
  j["arm_side"] = pavise::arm_name(chain.arm);
  j["resting_arm"] = resting_arm_json(table, chain.arm);

  auto shield_at = [&](double t, pavise::JointVector* q, pavise::ArmPoses* poses) {
    pavise::TrajectorySample s;
    if (chain.sample(t, &s) != pavise::Status::kOk ||
        pavise::arm_poses(chain.arm, s.position, poses) != pavise::Status::kOk)
      throw std::runtime_error("replay: the executed chain cannot be sampled");
    if (q != nullptr) *q = s.position;
  };
  j["goal"] = nullptr;
  if (moved) {
    pavise::JointVector q;
    pavise::ArmPoses poses;
    shield_at(execution, &q, &poses);
    json g = pose_json(poses[pavise::ArmFrame::kShield]);
    g["joints"] = array_of(q);
    j["goal"] = g;
  }
  json motions = json::array();
  for (const ExecutedMotion& m : chain.motions) {
    // The motion's own end (not the chain's state then: a later motion may be in force by that time).
    pavise::TrajectorySample end;
    pavise::ArmPoses poses;
    if (pavise::sample(m.motion(), m.duration(), &end) != pavise::Status::kOk ||
        pavise::arm_poses(m.arm, end.position, &poses) != pavise::Status::kOk)
      throw std::runtime_error("replay: an executed motion cannot be sampled");
    motions.push_back({{"start", rounded(m.start)},
                       {"kind", m.is_plan ? "plan" : "transition"},
                       {"goal", pose_json(poses[pavise::ArmFrame::kShield])}});
  }
  j["motions"] = motions;
  json replans = json::array();
  for (std::size_t k = 0; k < r.replan_times.size(); ++k)
    replans.push_back({{"k", k + 1}, {"t", rounded(r.replan_times[k])}});
  j["replans"] = replans;
  json estimates = json::array();
  for (const EstimateSample& e : r.estimates) {
    json axes = json::array();
    append(axes, e.axes[0]);
    append(axes, e.axes[1]);
    estimates.push_back({{"t", rounded(e.now)},
                         {"p", array_of(e.point)},
                         {"std", rounded(e.axes[0].norm())},
                         {"sigma", rounded(e.sigma)},
                         {"axes", axes},
                         {"time", rounded(r.arrival + e.time_error)},
                         {"time_std", rounded(e.time_std)}});
  }
  j["estimates"] = estimates;

  // The true object's path (the same sampling as a planned throw's).
  const double t_end = std::max(truth.has_landing ? r.arrival : 0.0, execution) + kReplayTail;
  json object = json::array();
  const long n_object = static_cast<long>(std::ceil(t_end / dt));
  for (long k = 0; k <= n_object; ++k)
    object.push_back(array_of(object_position(th.start, static_cast<double>(k) * dt)));
  j["object"] = object;

  // The executed chain every dt over [0, execution_time] (home at rest before the first motion), the last sample
  // exactly at execution_time: the planned throws' convention, so the page plays both alike.
  json arm = json::array(), shield = json::array(), joints = json::array();
  if (moved) {
    const long n_arm = static_cast<long>(std::ceil(execution / dt - 1e-9));
    for (long k = 0; k <= n_arm; ++k) {
      const double t = std::min(static_cast<double>(k) * dt, execution);
      pavise::JointVector q;
      pavise::ArmPoses poses;
      shield_at(t, &q, &poses);
      arm.push_back(frame_origins(poses));
      const pavise::Pose& d = poses[pavise::ArmFrame::kShield];
      json c = json::array();
      append(c, d.position);
      append(c, pavise::shield_normal(d));
      shield.push_back(c);
      joints.push_back(array_of(q));
    }
  }
  j["arm"] = arm;
  j["shield"] = shield;
  j["joints"] = joints;
  return j;
}

}  // namespace

nlohmann::json replay_json(const std::vector<ReplayThrow>& throws, double dt, const pavise::Table* empty_table) {
  std::vector<const pavise::Table*> used;
  for (const ReplayThrow& r : throws)
    if (r.table != nullptr) used.push_back(r.table);
  json j = document_json(used, dt, empty_table);
  for (const ReplayThrow& r : throws) {
    if (r.table == nullptr) continue;
    j["throws"].push_back(throw_json(r, dt));
  }
  return j;
}

nlohmann::json replay_closed_loop_json(const std::vector<ReplayClosedLoopThrow>& throws, double dt,
                                       const pavise::Table* empty_table) {
  std::vector<const pavise::Table*> used;
  for (const ReplayClosedLoopThrow& r : throws)
    if (r.table != nullptr && r.run != nullptr) used.push_back(r.table);
  json j = document_json(used, dt, empty_table);
  for (const ReplayClosedLoopThrow& r : throws) {
    if (r.table == nullptr || r.run == nullptr) continue;
    j["throws"].push_back(closed_loop_throw_json(*r.table, *r.run, dt));
  }
  return j;
}

}  // namespace pavise_host
