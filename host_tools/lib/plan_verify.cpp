#include "plan_verify.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <pavise/kinematics.hpp>
#include <pavise/mirror.hpp>
#include <pavise/robot.hpp>
#include <pavise/trajectory.hpp>

#include "throws.hpp"

namespace pavise_host {

pavise::JointLimits verify_limits(const VerifyOptions& o, pavise::Arm arm) {
  pavise::JointLimits l = o.custom_limits;
  if (o.limit_profile != pavise::LimitProfile::kCustom) pavise::limit_profile_limits(o.limit_profile, arm, &l);
  return l;
}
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

void fail(VerifyResult& r, bool& flag, const std::string& why) {
  if (flag && r.failure.empty()) r.failure = why;
  flag = false;
}

using Sampler = std::function<pavise::Status(double, pavise::TrajectorySample*)>;

// One piece of a motion, t in [0, duration], sampled at k * step (not accumulated, so the last sample is exactly the
// duration): FCL, limits, and no joint moving further between two samples than its velocity limit allows. Failures
// are reported at offset + t. `last` gets the final sample. False if the piece cannot be sampled.
// The arm's limits are its own (the left arm's MoveIt limits differ); a left configuration is checked with FCL as
// its mirror image in `world` (see plan_verify.hpp).
bool check_piece(const CollisionWorld& world, pavise::Arm arm, const Sampler& sample, double duration, double offset,
                 const VerifyOptions& o, VerifyResult& r, pavise::TrajectorySample* last) {
  const pavise::JointLimits lim = verify_limits(o, arm);
  const pavise::JointVector vmax = lim.max_velocity, amax = lim.max_acceleration;
  const pavise::JointVector lo = pavise::soft_lower(arm), hi = pavise::soft_upper(arm);
  pavise::TrajectorySample prev, cur;
  const std::size_t steps = static_cast<std::size_t>(std::ceil(duration / o.sample_step));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = std::fmin(static_cast<double>(k) * o.sample_step, duration);
    if (sample(t, &cur) != pavise::Status::kOk) {
      fail(r, r.continuous, at_time("trajectory cannot be sampled", offset + t));
      return false;
    }
    ++r.samples;
    pavise::JointVector in_world = cur.position;
    if (arm == pavise::Arm::kLeft && pavise::mirror_joints(cur.position, &in_world) != pavise::Status::kOk) {
      fail(r, r.collision_free, at_time("invalid configuration", offset + t));
    }
    if (r.collision_free && !world.is_valid(in_world)) fail(r, r.collision_free, at_time("collision", offset + t));
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      const bool pos_ok =
          pavise::robot::is_continuous(j) || (cur.position(j) >= lo(j) - 1e-9 && cur.position(j) <= hi(j) + 1e-9);
      const bool vel_ok = std::fabs(cur.velocity(j)) <= vmax(j) * (1 + o.limit_slack);
      const bool acc_ok = std::fabs(cur.acceleration(j)) <= amax(j) * (1 + o.limit_slack);
      if (!(pos_ok && vel_ok && acc_ok)) fail(r, r.within_limits, joint_at_time("beyond a limit", j, offset + t));
      const double dt = k == 0 ? 0.0 : t - std::fmin(static_cast<double>(k - 1) * o.sample_step, duration);
      if (k > 0 && !(std::fabs(cur.position(j) - prev.position(j)) <= vmax(j) * dt * (1 + o.limit_slack) + 1e-12)) {
        fail(r, r.continuous, joint_at_time("jumps", j, offset + t));
      }
    }
    prev = cur;
  }
  *last = prev;
  return true;
}

// The block: the shield in configuration q against the object's parabola. The sign change of the distance to the
// disc plane within 0.3 s of the predicted landing time, found by bisection.
void check_block(const pavise::ObjectState& object, pavise::Arm arm, const pavise::JointVector& q, double landing_time,
                 const VerifyOptions& o, VerifyResult& r) {
  pavise::Pose shield;
  if (pavise::shield_pose(arm, q, &shield) != pavise::Status::kOk) {
    if (r.failure.empty()) r.failure = "forward kinematics of the final configuration failed";
    return;
  }
  const pavise::Vec3 n = shield.rotation.col(0);
  auto side = [&](double t) { return n.dot(object_position(object, t) - shield.position); };
  double a = std::fmax(0.0, landing_time - 0.3), b = landing_time + 0.3;
  if (!(side(a) * side(b) < 0.0)) {
    if (r.failure.empty()) r.failure = "the object does not cross the shield plane within 0.3 s of the landing time";
    return;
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
}

}  // namespace

CollisionWorldOptions verification_world_options(const VerifyOptions& o) {
  CollisionWorldOptions w;
  w.padding = o.padding;
  return w;
}

CollisionWorldOptions table_world_options(const pavise::Table& table) {
  CollisionWorldOptions w;
  if (table.other_arm == pavise::OtherArm::kMirroredHome) {
    w.left_arm_at_joints = true;
    for (int k = 0; k < kArmJoints; ++k) w.left_arm_joints[static_cast<std::size_t>(k)] = table.other_arm_joints[k];
  }
  return w;
}

CollisionWorldOptions verification_world_options(const pavise::Table& table, const VerifyOptions& o) {
  CollisionWorldOptions w = table_world_options(table);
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
  r.collision_free = r.within_limits = r.continuous = true;
  pavise::TrajectorySample last;
  const Sampler s = [&](double t, pavise::TrajectorySample* out) { return pavise::sample(tr, t, out); };
  if (!check_piece(world, plan.arm, s, tr.duration, 0.0, o, r, &last)) {
    r.collision_free = r.within_limits = false;
    return r;
  }
  check_block(object, plan.arm, last.position, plan.landing.time, o, r);
  r.ok = r.collision_free && r.within_limits && r.continuous && r.blocks;
  return r;
}

VerifyResult verify_replan(const CollisionWorld& world, const pavise::ObjectState& object,
                           const pavise::CurrentMotion& current, double elapsed, const pavise::Replan& replan,
                           const VerifyOptions& o) {
  VerifyResult r;
  const pavise::RetimedTrajectory& tr = replan.trajectory;
  if (!replan.has_plan || !tr.valid || !(tr.duration >= 0.0) || !(o.sample_step > 0.0) || !(elapsed >= 0.0) ||
      !(replan.splice_time >= 0.0)) {
    r.failure = "no transition";
    return r;
  }
  r.collision_free = r.within_limits = r.continuous = true;
  const double splice = elapsed + replan.splice_time;  // on the current motion's clock
  // Piece 1: the current motion from its start to the splice.
  pavise::TrajectorySample before, after, last;
  const Sampler s1 = [&](double t, pavise::TrajectorySample* out) { return pavise::sample(current, t, out); };
  if (current.arm != replan.arm) {
    r.failure = "the replan moves another arm than the current motion";
    return r;
  }
  if (!check_piece(world, current.arm, s1, splice, 0.0, o, r, &before)) {
    r.collision_free = r.within_limits = false;
    return r;
  }
  // The splice: the transition starts where and as fast as the current motion is there.
  if (pavise::sample(tr, 0.0, &after) != pavise::Status::kOk) {
    fail(r, r.continuous, "the transition cannot be sampled at its start");
    return r;
  }
  const pavise::JointVector vmax = verify_limits(o, replan.arm).max_velocity;
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    const double dq = std::fabs(after.position(j) - before.position(j));
    const double dv = std::fabs(after.velocity(j) - before.velocity(j));
    r.splice_position_jump = std::fmax(r.splice_position_jump, dq);
    r.splice_velocity_jump = std::fmax(r.splice_velocity_jump, dv);
    if (!(dq <= o.splice_position_tolerance))
      fail(r, r.continuous, joint_at_time("position jumps at the splice", j, splice));
    if (!(dv <= o.limit_slack * vmax(j)))
      fail(r, r.continuous, joint_at_time("velocity jumps at the splice", j, splice));
  }
  // Piece 2: the transition, to its goal at rest.
  const Sampler s2 = [&](double t, pavise::TrajectorySample* out) { return pavise::sample(tr, t, out); };
  if (!check_piece(world, replan.arm, s2, tr.duration, splice, o, r, &last)) {
    r.collision_free = r.within_limits = false;
    return r;
  }
  check_block(object, replan.arm, last.position, replan.landing.time, o, r);
  r.ok = r.collision_free && r.within_limits && r.continuous && r.blocks;
  return r;
}

VerifyResult verify_chain(const CollisionWorld& world, const std::vector<ChainPiece>& pieces, const VerifyOptions& o) {
  VerifyResult r;
  if (pieces.empty() || !(o.sample_step > 0.0)) {
    r.failure = "empty chain";
    return r;
  }
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const bool set = (pieces[k].motion.path != nullptr) != (pieces[k].motion.transition != nullptr);
    if (!set || !std::isfinite(pieces[k].start) || (k > 0 && !(pieces[k].start >= pieces[k - 1].start)) ||
        pieces[k].motion.arm != pieces.front().motion.arm) {
      r.failure = at_time("malformed chain piece", static_cast<double>(k));
      return r;
    }
  }
  r.collision_free = r.within_limits = r.continuous = true;
  const pavise::Arm arm = pieces.front().motion.arm;
  const pavise::JointVector vmax = verify_limits(o, arm).max_velocity;
  const double t0 = pieces.front().start;
  pavise::TrajectorySample before, after;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const pavise::CurrentMotion m = pieces[k].motion;
    const double own = m.path != nullptr ? m.path->duration : m.transition->duration;
    // Followed until the next splice (possibly past its own end: it rests there), the last one to its end.
    const double span = k + 1 < pieces.size() ? pieces[k + 1].start - pieces[k].start : own;
    const double offset = pieces[k].start - t0;
    if (k > 0) {
      // The splice: this piece starts where and as fast as the previous one is there.
      if (pavise::sample(m, 0.0, &after) != pavise::Status::kOk) {
        fail(r, r.continuous, at_time("a piece cannot be sampled at its start", offset));
        return r;
      }
      for (int j = 0; j < pavise::kArmJoints; ++j) {
        const double dq = std::fabs(after.position(j) - before.position(j));
        const double dv = std::fabs(after.velocity(j) - before.velocity(j));
        r.splice_position_jump = std::fmax(r.splice_position_jump, dq);
        r.splice_velocity_jump = std::fmax(r.splice_velocity_jump, dv);
        if (!(dq <= o.splice_position_tolerance))
          fail(r, r.continuous, joint_at_time("position jumps at a splice", j, offset));
        if (!(dv <= o.limit_slack * vmax(j)))
          fail(r, r.continuous, joint_at_time("velocity jumps at a splice", j, offset));
      }
    }
    const Sampler s = [&](double t, pavise::TrajectorySample* out) { return pavise::sample(m, t, out); };
    if (!check_piece(world, arm, s, span, offset, o, r, &before)) {
      r.collision_free = r.within_limits = false;
      return r;
    }
  }
  r.ok = r.collision_free && r.within_limits && r.continuous;
  return r;
}

}  // namespace pavise_host
