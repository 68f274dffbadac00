// Replanning from a moving arm (replan.hpp, docs/planner.md "Replanning").
//
// Per call: the landing of the new object state; the same goal candidates as Planner::plan; for each covered one
// its goal IK and the duration of the time-optimal synchronised transition from the splice state (a lower bound
// and, for the time-optimal transition, the exact execution time). Candidates are then taken in ascending duration:
// retime, check the joint range the transition sweeps, run the motion check along it; the first that passes is the
// earliest arrival among all candidates that can pass. At most kMaxReplanChecks transitions are checked.
// Only (duration, index) is kept per candidate: an examined one's goal IK is solved again (<= kMaxReplanChecks
// more IK calls, deterministic, so the same joints), which keeps ~3 KiB of goal joints off the stack.
//
// Either arm: a left-arm replan is the right arm's on the mirror image (object, start state) in the table's frame,
// with the left arm's limits, mirrored back; the moving arm is the one replanned (no switch of arms mid-motion). Its
// motion check runs in that mirror frame on the mirror image of the true geometry (MotionWorld::mirrored).
#include <cmath>
#include <pavise/mirror.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>

namespace pavise {
namespace {

struct Candidate {
  double duration = 0.0;   // [s] time-optimal transition
  std::uint8_t index = 0;  // position in candidate order (into the candidate states)
};

void reset(Replan& r) noexcept {
  r.status = Status::kInvalidInput;
  r.has_plan = false;
  r.landing = LandingPrediction{};
  r.arm = Arm::kRight;
  r.goal_state = LatticeState{};
  r.goal_pose = Pose{};
  r.goal_joints.setZero();
  r.candidate = 0;
  r.start = ArmState{};
  r.splice_time = 0.0;
  r.trajectory = RetimedTrajectory{};
  r.execution_time = r.arrival_time = r.margin = 0.0;
  r.check = MotionCheckResult{};
  r.work = ReplanWork{};
}

bool finite(const JointVector& v) noexcept {
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    if (!std::isfinite(v(j))) return false;
  }
  return true;
}

// The joint range a transition sweeps stays within the soft limits (continuous joints have none).
bool sweeps_within_limits(const RetimedTrajectory& t) noexcept {
  const JointVector lo = robot::soft_lower(), hi = robot::soft_upper();
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    if (robot::is_continuous(j)) continue;
    if (!(t.lowest(j) >= lo(j) && t.highest(j) <= hi(j))) return false;
  }
  return true;
}

Status transition_positions(const void* context, double t, JointVector* q) noexcept {
  TrajectorySample s;
  const Status st = sample(*static_cast<const RetimedTrajectory*>(context), t, &s);
  if (st == Status::kOk) *q = s.position;
  return st;
}

// The goal joints of a candidate state, unwrapped toward the splice position (the one IK rule of the tables).
Status goal_joints(const Table& table, const LatticeState& state, const JointVector& from, JointVector* goal,
                   ReplanWork* work) noexcept {
  JointVector q;
  ++work->ik_calls;
  const Status st = state_joints(table.spec, state, &q);  // kOk for every covered state of a valid table
  if (st == Status::kOk) *goal = robot::unwrap_toward(from, q);
  return st;
}

// Stage 1: the candidate states, and for the covered ones their transition durations, in candidate order.
std::size_t timed_candidates(const Planner& planner, const LandingPrediction& landing, const ArmState& start,
                             const JointLimits& limits, LatticeState* states, Candidate* cands,
                             ReplanWork* work) noexcept {
  const Table& table = *planner.table();
  const std::size_t n_states = planner.goal_candidates(landing, states, kMaxCandidates);
  work->candidates = static_cast<std::uint32_t>(n_states);
  std::size_t n = 0;
  for (std::size_t k = 0; k < n_states; ++k) {  // bounded: kMaxCandidates
    ++work->lookups;
    std::uint32_t region = 0;
    if (planner.lookup(states[k], &region) != Status::kOk) continue;
    ++work->covered;
    JointVector goal;
    if (goal_joints(table, states[k], start.position, &goal, work) != Status::kOk) continue;
    Candidate c;
    c.index = static_cast<std::uint8_t>(k);
    ++work->durations;
    if (minimum_retime_duration(start.position, start.velocity, goal, limits, &c.duration) != Status::kOk) {
      continue;
    }
    cands[n++] = c;
  }
  return n;
}

// Stage 2: ascending duration, ties in candidate order (a stable insertion sort).
void order_by_duration(Candidate* cands, std::size_t n) noexcept {
  for (std::size_t a = 1; a < n; ++a) {  // bounded: kMaxCandidates
    for (std::size_t b = a; b > 0 && cands[b].duration < cands[b - 1].duration; --b) {
      const Candidate tmp = cands[b];
      cands[b] = cands[b - 1];
      cands[b - 1] = tmp;
    }
  }
}

// A splice state the runtime can honour: finite, within reach of the model, velocities within the limits. A sampled
// velocity within kSpliceVelocityRounding above its limit is the timing law's rounding and is taken at the limit.
Status splice_state(const ArmState& in, const JointLimits& limits, bool sampled, ArmState* out) noexcept {
  if (!finite(in.position) || !finite(in.velocity)) return Status::kInvalidInput;
  *out = in;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    if (std::fabs(in.position(j)) > robot::kMaxJointMagnitude) return Status::kInvalidInput;
    const double v = in.velocity(j), vmax = limits.max_velocity(j);
    if (std::fabs(v) <= vmax) continue;
    if (!sampled || std::fabs(v) > vmax * (1.0 + kSpliceVelocityRounding)) return Status::kInvalidInput;
    out->velocity(j) = std::copysign(vmax, v);
  }
  return Status::kOk;
}

}  // namespace

Status replan_motion_world(const Table& table, Arm arm, MotionWorld* out) noexcept {
  if (out == nullptr || (arm != Arm::kRight && arm != Arm::kLeft)) return Status::kInvalidInput;
  *out = MotionWorld{};
  // The left arm tucked (the right arm moves), or the other arm at rest at other_arm_joints with its shield. A left
  // replan runs in the mirror frame, where the resting right arm's image is the model's left arm at the home's mirror
  // (other_arm_joints again) and the check tests the images of the true primitives.
  if (table.other_arm == OtherArm::kTucked) {
    if (arm == Arm::kLeft) return Status::kLeftArmUnavailable;
    return Status::kOk;
  }
  if (table.other_arm != OtherArm::kMirroredHome) return Status::kMotionModelMismatch;
  out->other_arm_tucked = false;
  out->mirrored = arm == Arm::kLeft;
  for (int j = 0; j < kArmJoints; ++j) out->other_arm_joints(j) = table.other_arm_joints[j];  // bounded: kArmJoints
  return Status::kOk;
}

Status sample(const CurrentMotion& motion, double t, TrajectorySample* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  *out = TrajectorySample{};
  if ((motion.path == nullptr) == (motion.transition == nullptr) || !std::isfinite(t) || t < 0.0) {
    return Status::kInvalidInput;
  }
  if (motion.transition != nullptr) return sample(*motion.transition, t, out);
  const Trajectory& path = *motion.path;
  if (path.waypoints.empty()) return Status::kInvalidInput;
  if (t >= path.duration) {  // at rest at the last waypoint
    out->position = path.waypoints[path.waypoints.size() - 1];
    return Status::kOk;
  }
  return sample(path, t, out);
}

Status Planner::replan(const ObjectState& object, const CurrentMotion& current, double elapsed,
                       const ReplanOptions& options, Replan* out) const noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  reset(*out);
  if (!ready()) return out->status = Status::kNotReady;
  const double latency = options.reaction_latency;
  if (!std::isfinite(elapsed) || elapsed < 0.0 || !(latency >= 0.0) || latency > kMaxReactionLatency) {
    return out->status = Status::kInvalidInput;
  }
  TrajectorySample at_splice;
  if (sample(current, elapsed + latency, &at_splice) != Status::kOk) return out->status = Status::kInvalidInput;
  ArmState start;
  start.position = at_splice.position;
  start.velocity = at_splice.velocity;
  start.arm = current.arm;
  if (current.arm != Arm::kRight && current.arm != Arm::kLeft) return out->status = Status::kInvalidInput;
  ArmState repaired;
  if (splice_state(start, limits(current.arm), true, &repaired) != Status::kOk) {
    return out->status = Status::kInvalidInput;
  }
  // The repaired state is within the limits: the overload below accepts it as given.
  return replan(object, repaired, options, out);
}

Status Planner::replan(const ObjectState& object, const ArmState& start_in, const ReplanOptions& options,
                       Replan* out) const noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  reset(*out);
  Replan& r = *out;
  if (!ready()) return r.status = Status::kNotReady;
  const double latency = options.reaction_latency;
  if (!(latency >= 0.0) || latency > kMaxReactionLatency) return r.status = Status::kInvalidInput;
  const Arm arm = start_in.arm;
  if (arm != Arm::kRight && arm != Arm::kLeft) return r.status = Status::kInvalidInput;
  const JointLimits& lim = limits(arm);
  ArmState start;
  if (splice_state(start_in, lim, false, &start) != Status::kOk) return r.status = Status::kInvalidInput;
  r.landing = predict_landing(object, goal_.cap.params.surface);
  if (r.landing.status != Status::kOk) return r.status = r.landing.status;
  if (arm == Arm::kLeft && !two_arms_) return r.status = Status::kLeftArmUnavailable;
  // The motion check's world is the table's (any other world cannot be proven free).
  MotionWorld world;
  const Status ws = replan_motion_world(*table_, arm, &world);
  if (ws != Status::kOk) return r.status = ws;
  r.arm = arm;
  r.arrival_time = r.landing.time;
  r.start = start;
  r.splice_time = latency;

  // The problem in the table's frame: the left arm's is the mirror image (exact; valid input stays valid).
  ArmState s = start;
  LandingPrediction landing = r.landing;
  if (arm == Arm::kLeft) {
    if (mirror_joints(start.position, &s.position) != Status::kOk ||
        mirror_joint_rates(start.velocity, &s.velocity) != Status::kOk ||
        mirror_landing(r.landing, &landing) != Status::kOk) {
      return r.status = Status::kInvalidInput;
    }
  }

  LatticeState states[kMaxCandidates];
  Candidate cands[kMaxCandidates];
  const std::size_t n = timed_candidates(*this, landing, s, lim, states, cands, &r.work);
  if (r.work.covered == 0) return r.status = Status::kNotCovered;
  order_by_duration(cands, n);

  const MotionSampler sampler = &transition_positions;
  for (std::size_t k = 0; k < n && r.work.retimes < kMaxReplanChecks; ++k) {  // bounded: kMaxReplanChecks
    const Candidate& c = cands[k];
    const LatticeState& state = states[c.index];
    JointVector goal;
    if (goal_joints(*table_, state, s.position, &goal, &r.work) != Status::kOk) continue;  // never: solved above
    ++r.work.retimes;
    if (retime(s.position, s.velocity, goal, lim, &r.trajectory) != Status::kOk) continue;
    if (!sweeps_within_limits(r.trajectory)) {
      ++r.work.limit_rejections;
      continue;
    }
    ++r.work.motion_checks;
    const Status checked = check_motion(world, sampler, &r.trajectory, r.trajectory.duration, r.trajectory.peak_speed,
                                        options.motion, &r.check);
    r.work.motion.samples += r.check.work.samples;
    r.work.motion.pair_tests += r.check.work.pair_tests;
    r.work.motion.capsule_tests += r.check.work.capsule_tests;
    r.work.motion.exact_tests += r.check.work.exact_tests;
    r.work.motion.gjk_iterations += r.check.work.gjk_iterations;
    if (checked != Status::kOk) {  // kInCollision, or kBudgetExhausted: never an unchecked motion
      ++(checked == Status::kBudgetExhausted ? r.work.budget_rejections : r.work.collision_rejections);
      continue;
    }
    double fa = 0.0;
    state_to_pose(table_->spec, state, &r.goal_pose, &fa);
    r.goal_state = state;
    r.goal_joints = goal;
    if (arm == Arm::kLeft) {  // back to the left arm: negations of values the checks accepted
      const Pose p = r.goal_pose;
      if (mirror_pose(p, &r.goal_pose) != Status::kOk || mirror_joints(goal, &r.goal_joints) != Status::kOk ||
          mirror_retimed(r.trajectory, &r.trajectory) != Status::kOk) {
        return r.status = Status::kTableCorrupt;
      }
    }
    r.candidate = c.index;
    r.has_plan = true;
    r.execution_time = latency + r.trajectory.duration;
    r.margin = r.arrival_time - r.execution_time;
    return r.status = r.margin >= 0.0 ? Status::kOk : Status::kLate;
  }
  r.trajectory = RetimedTrajectory{};
  r.check = MotionCheckResult{};
  return r.status = Status::kNoSafeMotion;
}

}  // namespace pavise
