// Planner::replan on the default table: a decoded throw (fuzz_input.hpp) is planned, then replanned from its own
// motion (a splice anywhere in it, or past its end, after a decoded reaction latency) with a second decoded object
// state, or from a decoded arm state (positions around the soft limits, velocities up to 1.5x the limits). Stops
// the fuzzer on a crash, a sanitizer report, or a replan that breaks the contract of replan.hpp: has_plan exactly
// for ok / late, a transition that starts at the splice state and ends at rest at the goal, consistent times, the
// goal's forward kinematics at the goal pose, and the work within its named bounds.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <pavise/kinematics.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/planner.hpp>
#include <pavise/replan.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

pavise::Planner g_planner;
pavise::Plan g_plan;
pavise::Replan g_replan;

void require_contract(const pavise::Replan& r, Status st, const pavise::ArmState* start) {
  require(st == r.status);
  require(r.has_plan == (st == Status::kOk || st == Status::kLate));
  const pavise::ReplanWork& w = r.work;
  const auto c = static_cast<std::uint32_t>(pavise::kMaxCandidates);
  require(w.candidates <= c && w.lookups <= c && w.covered <= c);
  require(w.ik_calls <= c + pavise::kMaxReplanChecks);
  require(w.retimes <= pavise::kMaxReplanChecks && w.motion_checks <= pavise::kMaxReplanChecks);
  require(w.motion.samples <= pavise::kMaxReplanChecks * pavise::kMaxMotionSamples);
  if (!r.has_plan) return;
  require(r.trajectory.valid && std::isfinite(r.trajectory.duration) && r.trajectory.duration >= 0.0);
  require(r.execution_time == r.splice_time + r.trajectory.duration);
  require(std::fabs(r.margin - (r.arrival_time - r.execution_time)) <= 1e-12);
  require((st == Status::kLate) == (r.margin < 0.0));
  if (start != nullptr) require(r.start.position == start->position);
  pavise::TrajectorySample s0, s1;
  require(pavise::sample(r.trajectory, 0.0, &s0) == Status::kOk);
  require(pavise::sample(r.trajectory, r.trajectory.duration, &s1) == Status::kOk);
  require((s0.position - r.start.position).cwiseAbs().maxCoeff() <= 1e-9);
  require((s1.position - r.goal_joints).cwiseAbs().maxCoeff() <= 1e-9);
  require(s1.velocity.cwiseAbs().maxCoeff() <= 1e-9);
  pavise::Pose fk;
  require(pavise::shield_pose(r.goal_joints, &fk) == Status::kOk);
  require((fk.position - r.goal_pose.position).norm() < 1e-9);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!g_planner.ready() && g_planner.setup(pavise::default_table()) != Status::kOk) __builtin_trap();
  pavise_fuzz::Reader in(data, size);
  const pavise::ObjectState first = pavise_fuzz::read_object(in);
  const std::uint8_t flags = in.byte();
  const pavise::ObjectState second = (flags & 1u) != 0 ? pavise_fuzz::read_object(in) : first;
  pavise::ReplanOptions options;
  options.reaction_latency = (flags & 2u) != 0 ? in.raw() : in.uniform(0.0, 0.06);
  const bool latency_ok = options.reaction_latency >= 0.0 && options.reaction_latency <= pavise::kMaxReactionLatency;

  if ((flags & 4u) == 0) {
    // From the plan's own motion.
    g_planner.plan(first, &g_plan);
    if (!g_plan.has_plan) return 0;
    const double elapsed = in.uniform(0.0, 1.2) * g_plan.execution_time;
    // The object state at the replan's instant: the first throw moved on (or the second decoded state).
    pavise::ObjectState now = second;
    if ((flags & 1u) == 0) {
      now.position = first.position + first.velocity * elapsed;
      now.position.z() -= 0.5 * pavise::kGravity * elapsed * elapsed;
      now.velocity = first.velocity;
      now.velocity.z() -= pavise::kGravity * elapsed;
      now.velocity += pavise::Vec3(in.uniform(-1.0, 1.0), in.uniform(-1.0, 1.0), in.uniform(-1.0, 1.0));
    }
    const Status st =
        g_planner.replan(now, pavise::CurrentMotion{&g_plan.trajectory, nullptr}, elapsed, options, &g_replan);
    if (!latency_ok) require(st == Status::kInvalidInput);
    require_contract(g_replan, st, nullptr);
    return 0;
  }
  // From a decoded arm state.
  pavise::ArmState start;
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  const pavise::JointVector vmax = pavise::robot::moveit_max_velocity();
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    const double span = hi(j) - lo(j);
    start.position(j) = (flags & 8u) != 0 ? in.raw() : in.uniform(lo(j) - 0.05 * span, hi(j) + 0.05 * span);
    start.velocity(j) = in.uniform(-1.5, 1.5) * vmax(j);
  }
  const Status st = g_planner.replan(second, start, options, &g_replan);
  if (!latency_ok || !start.position.allFinite()) require(st == Status::kInvalidInput);
  require_contract(g_replan, st, &start);
  return 0;
}
