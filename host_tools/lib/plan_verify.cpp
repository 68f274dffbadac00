#include "plan_verify.hpp"

#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>
#include <pavise/trajectory.hpp>

#include <cmath>
#include <cstdio>

#include "throws.hpp"

namespace pavise_host {
namespace {

std::string at_time(const char* what, double t) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s at t = %.4f s", what, t);
  return buf;
}

std::string joint_at_time(const char* what, int joint, double t) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "joint %d %s at t = %.4f s", joint, what, t);
  return buf;
}

}  // namespace

CollisionWorldOptions verification_world_options(const VerifyOptions& o) {
  CollisionWorldOptions w;
  w.padding = o.padding;
  return w;
}

VerifyResult verify_plan(const CollisionWorld& world, const pavise::ObjectState& object, const pavise::Plan& plan,
                         const VerifyOptions& o) {
  VerifyResult r;
  const pavise::Trajectory& tr = plan.trajectory;
  if (!plan.has_plan || tr.waypoints.size() < 1 || !(tr.duration >= 0.0) || !(o.sample_step > 0.0)) {
    r.failure = "no trajectory";
    return r;
  }
  const pavise::JointVector vmax = pavise::robot::moveit_max_velocity(), amax = pavise::robot::moveit_max_acceleration();
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  r.collision_free = r.within_limits = r.continuous = true;
  pavise::TrajectorySample prev, cur;
  if (pavise::sample(tr, 0.0, &prev) != pavise::Status::kOk) {
    r.failure = "trajectory cannot be sampled at t = 0";
    r.collision_free = r.within_limits = r.continuous = false;
    return r;
  }
  // Sample k at t = k * step (not accumulated, so the last sample is exactly the duration).
  const std::size_t steps = static_cast<std::size_t>(std::ceil(tr.duration / o.sample_step));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = std::fmin(static_cast<double>(k) * o.sample_step, tr.duration);
    if (pavise::sample(tr, t, &cur) != pavise::Status::kOk) {
      r.continuous = false;
      if (r.failure.empty()) r.failure = at_time("trajectory cannot be sampled", t);
      break;
    }
    ++r.samples;
    if (r.collision_free && !world.is_valid(cur.position)) {
      r.collision_free = false;
      if (r.failure.empty()) r.failure = at_time("collision", t);
    }
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      const bool pos_ok = pavise::robot::is_continuous(j) || (cur.position(j) >= lo(j) - 1e-9 && cur.position(j) <= hi(j) + 1e-9);
      const bool vel_ok = std::fabs(cur.velocity(j)) <= vmax(j) * (1 + o.limit_slack);
      const bool acc_ok = std::fabs(cur.acceleration(j)) <= amax(j) * (1 + o.limit_slack);
      if (!(pos_ok && vel_ok && acc_ok)) {
        if (r.within_limits && r.failure.empty()) r.failure = joint_at_time("beyond a limit", j, t);
        r.within_limits = false;
      }
      // Continuity: no joint moves further between two samples than its velocity limit allows.
      const double dt = k == 0 ? 0.0 : t - std::fmin(static_cast<double>(k - 1) * o.sample_step, tr.duration);
      if (!(std::fabs(cur.position(j) - prev.position(j)) <= vmax(j) * dt * (1 + o.limit_slack) + 1e-12)) {
        if (r.continuous && r.failure.empty()) r.failure = joint_at_time("jumps", j, t);
        r.continuous = false;
      }
    }
    prev = cur;
  }
  // The block: the shield where the trajectory ends (FK of its last sample) against the object's parabola. Find the
  // sign change of the distance to the disc plane near the predicted landing time, by bisection.
  pavise::Pose shield;
  if (pavise::shield_pose(prev.position, &shield) != pavise::Status::kOk) {
    if (r.failure.empty()) r.failure = "forward kinematics of the final configuration failed";
    return r;
  }
  const pavise::Vec3 n = shield.rotation.col(0);
  auto side = [&](double t) { return n.dot(object_position(object, t) - shield.position); };
  double a = std::fmax(0.0, plan.landing.time - 0.3), b = plan.landing.time + 0.3;
  if (!(side(a) * side(b) < 0.0)) {
    if (r.failure.empty()) r.failure = "the object does not cross the shield plane within 0.3 s of the landing time";
    r.ok = false;
    return r;
  }
  for (int k = 0; k < 200; ++k) {  // 0.6 s / 2^200: far below double resolution; the loop ends by count
    const double m = 0.5 * (a + b);
    (side(a) * side(m) <= 0.0 ? b : a) = m;
  }
  r.crossing_time = 0.5 * (a + b);
  r.crossing = (object_position(object, r.crossing_time) - shield.position).norm();
  r.blocks = r.crossing < o.block_radius;
  if (!r.blocks && r.failure.empty()) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "the object passes %.4f m from the shield centre", r.crossing);
    r.failure = buf;
  }
  r.ok = r.collision_free && r.within_limits && r.continuous && r.blocks;
  return r;
}

}  // namespace pavise_host
