// BlockObject (paper Algorithm 1) on a generated table (docs/planner.md).
//
// Per call: one landing prediction; up to kMaxCandidates goal candidates (snapped orientation and its lattice
// neighbours x (the table's rolls x free angles + its extra goal states of that cell and orientation)); for each,
// one table lookup and, when covered, one IK call for the goal's joints, from which a lower bound on the execution
// time follows (every joint must travel from home to the goal from rest to rest within its limits). Candidates are
// then examined in order of that bound: greedy walk to the attractor, IK of the chain, the joined path timed; the
// search stops once the bound of the next candidate cannot beat the best plan.
// The result is the earliest-arriving plan among all candidates, exactly.
#include <pavise/ik.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>

#include <cmath>

namespace pavise {
namespace {


struct Candidate {
  LatticeState state{};
  std::uint32_t region = 0;
  bool direct = false;     // the straight segment home -> goal is verified: the plan is that segment
  double bound = 0.0;      // [s] lower bound on the execution time
  std::uint8_t index = 0;  // position in candidate order
};

// Resets a plan in place: assigning Plan{} would put a ~6 KiB temporary on the stack.
void reset(Plan& p) noexcept {
  p.status = Status::kInvalidInput;
  p.has_plan = false;
  p.landing = LandingPrediction{};
  p.goal_state = LatticeState{};
  p.goal_pose = Pose{};
  p.goal_joints.setZero();
  p.region = 0;
  p.candidate = 0;
  p.direct = false;
  p.chain.clear();
  p.trajectory.waypoints.clear();
  p.trajectory.velocity.clear();
  p.trajectory.segment_time.clear();
  p.trajectory.blend_in.clear();
  p.trajectory.blend_out.clear();
  p.trajectory.arrival.clear();
  p.trajectory.departure.clear();
  p.trajectory.corner.clear();
  p.trajectory.duration = 0.0;
  p.execution_time = p.arrival_time = p.margin = 0.0;
  p.work = PlanWork{};
}

std::int32_t wrap_index(std::int32_t i, std::int32_t count) noexcept {
  const std::int32_t m = i % count;
  return m < 0 ? m + count : m;
}

// Rest-to-rest minimum time of one joint over distance d with limits v, a [s].
double rest_to_rest(double d, double v, double a) noexcept {
  d = std::fabs(d);
  if (d * a >= v * v) return d / v + v / a;
  return 2.0 * std::sqrt(d / a);
}

double lower_bound(const JointVector& home, const JointVector& goal, const JointLimits& l) noexcept {
  double t = 0.0;
  for (int j = 0; j < kArmJoints; ++j) {
    t = std::fmax(t, rest_to_rest(goal(j) - home(j), l.max_velocity(j), l.max_acceleration(j)));
  }
  return t;
}

Status joints_of(const LatticeSpec& spec, const LatticeState& s, JointVector* q, PlanWork* work) noexcept {
  Pose pose;
  double fa = 0.0;
  const Status st = state_to_pose(spec, s, &pose, &fa);
  if (st != Status::kOk) return st;
  ++work->ik_calls;
  return ik_selected(pose, fa, *q);
}

// Builds home -> stored path -> attractor -> ... -> goal (continuous joints unwrapped along the path, the rule the
// generator verified). Returns the waypoint count, or 0 with *status set.
std::size_t build_path(const Table& t, const JointVector& home, const TableRegion& r, const GreedyChain& chain,
                       JointVector* w, PlanWork* work, Status* status) noexcept {
  std::size_t n = 0;
  const std::size_t needed = 1 + (r.path_count == 0 ? 1 : r.path_count) + (chain.size() - 1);
  if (needed > kMaxTrajectoryWaypoints) {
    *status = Status::kCapacityExceeded;
    return 0;
  }
  w[n++] = home;
  if (r.path_count == 0) {
    JointVector q;
    const Status st = joints_of(t.spec, LatticeState::from_key(r.attractor), &q, work);
    if (st != Status::kOk) {
      *status = Status::kBudgetExhausted;  // the table's attractor has no IK: the table broke its proof
      return 0;
    }
    w[n] = robot::unwrap_toward(w[n - 1], q);
    ++n;
  } else {
    for (std::uint32_t k = 0; k < r.path_count; ++k) {  // bounded: path_count <= max_path_count
      JointVector q;
      const double* p = t.waypoints + static_cast<std::size_t>(r.path_first + k) * kArmJoints;
      for (int j = 0; j < kArmJoints; ++j) q(j) = p[j];
      w[n++] = q;
    }
  }
  // chain = goal ... attractor; walk it backwards from the attractor's predecessor to the goal.
  for (std::size_t i = chain.size() - 1; i-- > 0;) {  // bounded: chain.size() <= kMaxGreedySteps + 1
    JointVector q;
    if (joints_of(t.spec, chain[i], &q, work) != Status::kOk) {
      *status = Status::kBudgetExhausted;
      return 0;
    }
    w[n] = robot::unwrap_toward(w[n - 1], q);
    ++n;
  }
  *status = Status::kOk;
  return n;
}

}  // namespace

std::size_t goal_candidates(const Table& t, const LandingPrediction& landing, LatticeState* out,
                            std::size_t capacity) noexcept {
  if (out == nullptr || !landing.has_landing) return 0;
  const double speed = landing.velocity.norm();
  if (!(speed > 0.0) || !std::isfinite(speed)) return 0;
  // The best shield pose: centre at the landing point, normal against the incoming velocity (roll free).
  const Vec3 n = -landing.velocity / speed;
  const double yaw = std::atan2(n.y(), n.x());
  // |n.z| <= 1 up to rounding of the normalisation; fmin/fmax only absorb that rounding.
  const double pitch = -std::asin(std::fmax(-1.0, std::fmin(1.0, n.z())));
  LatticeState base;
  const Status snapped = snap_euler(t.spec, landing.point, 0.0, pitch, yaw, axis_value(t.spec.axis[kAxisFree], t.goal.free_min), &base);
  if (snapped != Status::kOk) return 0;

  // The 9 orientations, ordered by the angle between their normal and n (insertion sort; ties keep offset order).
  struct Orientation {
    std::int32_t yaw, pitch;
    double cos_angle;
  };
  Orientation o[kOrientationCandidates];
  std::size_t no = 0;
  const std::int32_t yaw_count = t.spec.axis[kAxisYaw].count;
  for (std::int32_t dy = -1; dy <= 1; ++dy) {
    for (std::int32_t dp = -1; dp <= 1; ++dp) {
      const std::int32_t yi = wrap_index(base.i[kAxisYaw] + dy, yaw_count);
      const std::int32_t pi = base.i[kAxisPitch] + dp;
      if (pi < 0 || pi >= t.spec.axis[kAxisPitch].count) continue;
      const Mat3 r = rotation_zyx(0.0, axis_value(t.spec.axis[kAxisPitch], pi), axis_value(t.spec.axis[kAxisYaw], yi));
      o[no++] = Orientation{yi, pi, r.col(0).dot(n)};
    }
  }
  for (std::size_t a = 1; a < no; ++a) {  // bounded: 9
    for (std::size_t b = a; b > 0 && o[b].cos_angle > o[b - 1].cos_angle; --b) {
      const Orientation tmp = o[b];
      o[b] = o[b - 1];
      o[b - 1] = tmp;
    }
  }
  std::size_t count = 0;
  for (std::size_t k = 0; k < no; ++k) {  // bounded: 9 x (64 rolls x free range + kMaxExtraPerPose), and by capacity
    LatticeState pose_state = base;
    pose_state.i[kAxisYaw] = static_cast<std::int16_t>(o[k].yaw);
    pose_state.i[kAxisPitch] = static_cast<std::int16_t>(o[k].pitch);
    for (std::int32_t roll = 0; roll < 64; ++roll) {
      if (((t.goal.roll_mask >> roll) & 1u) == 0) continue;
      for (std::int32_t fa = t.goal.free_min; fa <= t.goal.free_max; ++fa) {
        LatticeState s = base;
        s.i[kAxisYaw] = static_cast<std::int16_t>(o[k].yaw);
        s.i[kAxisPitch] = static_cast<std::int16_t>(o[k].pitch);
        s.i[kAxisRoll] = static_cast<std::int16_t>(roll);
        s.i[kAxisFree] = static_cast<std::int16_t>(fa);
        if (table_cell(t, s) < 0) continue;  // outside the table's window: never covered
        if (count >= capacity) return count;
        out[count++] = s;
      }
    }
    // Then this orientation's extra goal states (free angles outside the window), in key order.
    std::uint32_t first = 0;
    const std::uint32_t n_extra = table_extra_states(t, pose_state, &first);
    for (std::uint32_t e = 0; e < n_extra; ++e) {  // bounded: kMaxExtraPerPose
      if (count >= capacity) return count;
      const std::uint64_t k7 = t.extra_key[first + e];
      LatticeState s = pose_state;
      s.i[kAxisRoll] = static_cast<std::int16_t>((k7 >> 8) & 0x3Fu);
      s.i[kAxisFree] = static_cast<std::int16_t>(k7 & 0xFFu);
      out[count++] = s;
    }
  }
  return count;
}

Status plan_block(const Table& table, const ObjectState& object, const PlanOptions& options, Plan* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  reset(*out);
  Plan& plan = *out;
  if (validate_table(table) != Status::kOk) return plan.status = Status::kTableMismatch;

  TableGoal region;
  if (table_goal(table, &region) != Status::kOk) return plan.status = Status::kTableMismatch;
  plan.landing = predict_landing(object, region.cap.params.surface);
  if (plan.landing.status != Status::kOk) return plan.status = plan.landing.status;
  plan.arrival_time = plan.landing.time;

  JointLimits limits = options.limits;
  if (options.use_moveit_limits) {
    limits.max_velocity = robot::moveit_max_velocity();
    limits.max_acceleration = robot::moveit_max_acceleration();
  }
  const Heuristic h = table_heuristic(table);
  const GoalPredicate goal = region.predicate();
  const JointVector home = table_home(table);

  // 1. Candidates, their subregions and the goal IK -> lower bounds.
  LatticeState states[kMaxCandidates];
  const std::size_t n_states = goal_candidates(table, plan.landing, states, kMaxCandidates);
  plan.work.candidates = static_cast<std::uint32_t>(n_states);
  Candidate cands[kMaxCandidates];
  std::size_t n = 0;
  for (std::size_t k = 0; k < n_states; ++k) {  // bounded: kMaxCandidates
    ++plan.work.lookups;
    std::uint32_t r = 0;
    bool direct = false;
    if (table_lookup(table, states[k], &r, &direct) != Status::kOk) continue;
    if (r >= table.region_count) return plan.status = Status::kTableMismatch;
    ++plan.work.covered;
    Candidate c;
    c.state = states[k];
    c.region = r;
    c.direct = direct;
    c.index = static_cast<std::uint8_t>(k);
    // The bound orders the earliest-arrival search; the paper's rule takes candidates in their own order and
    // needs no goal IK before it plans one.
    if (options.choice == Choice::kEarliestArrival) {
      JointVector goal_q;
      if (joints_of(table.spec, c.state, &goal_q, &plan.work) != Status::kOk) continue;  // not for a valid table
      c.bound = lower_bound(home, robot::unwrap_toward(home, goal_q), limits);
    } else {
      c.bound = 0.0;
    }
    cands[n++] = c;
  }
  if (n == 0) return plan.status = Status::kNotCovered;

  // 2. Examination order: the paper's candidate order, or ascending lower bound (ties: candidate order).
  if (options.choice == Choice::kEarliestArrival) {
    for (std::size_t a = 1; a < n; ++a) {  // bounded: kMaxCandidates
      for (std::size_t b = a; b > 0 && cands[b].bound < cands[b - 1].bound; --b) {
        const Candidate tmp = cands[b];
        cands[b] = cands[b - 1];
        cands[b - 1] = tmp;
      }
    }
  }

  // 3. Plan candidates until none can beat the best.
  JointVector waypoints[kMaxTrajectoryWaypoints];
  Trajectory scratch;
  GreedyChain chain;
  Status failure = Status::kNotCovered;
  double best = INFINITY;
  std::uint8_t best_index = 0xFF;
  for (std::size_t k = 0; k < n; ++k) {  // bounded: kMaxCandidates
    const Candidate& c = cands[k];
    if (c.bound > best || (c.bound == best && c.index > best_index)) break;  // sorted: no later one can win
    const TableRegion& r = table.regions[c.region];
    Status built;
    std::size_t count = 0;
    if (c.direct && options.direct_segments) {
      // The generator verified home -> goal as one straight segment: no stored path, no greedy chain.
      chain.clear();
      chain.push_back(c.state);
      waypoints[0] = home;
      JointVector q;
      built = joints_of(table.spec, c.state, &q, &plan.work) == Status::kOk ? Status::kOk : Status::kBudgetExhausted;
      waypoints[1] = robot::unwrap_toward(home, q);
      count = 2;
    } else {
      LatticeWork lw{};
      const Status walked = greedy_walk(table.spec, h, goal, c.state, LatticeState::from_key(r.attractor),
                                        r.chain_bound, &chain, &lw);
      plan.work.lattice.heuristic_evals += lw.heuristic_evals;
      plan.work.lattice.goal_tests += lw.goal_tests;
      plan.work.lattice.joint_calls += lw.joint_calls;
      if (walked != Status::kOk) {
        failure = walked == Status::kNotCovered ? Status::kBudgetExhausted : walked;
        continue;
      }
      plan.work.greedy_steps += static_cast<std::uint32_t>(chain.size() - 1);
      count = build_path(table, home, r, chain, waypoints, &plan.work, &built);
    }
    if (built != Status::kOk) {
      failure = built;
      continue;
    }
    ++plan.work.timings;
    if (time_path(waypoints, count, limits, options.timing, scratch) != Status::kOk) {
      failure = Status::kBudgetExhausted;
      continue;
    }
    const bool better = scratch.duration < best || (scratch.duration == best && c.index < best_index);
    if (better) {
      best = scratch.duration;
      best_index = c.index;
      plan.trajectory = scratch;
      plan.chain = chain;
      plan.goal_state = c.state;
      plan.region = c.region;
      plan.candidate = c.index;
      plan.goal_joints = waypoints[count - 1];
      plan.direct = c.direct && options.direct_segments;
    }
    if (options.choice == Choice::kFirstCandidate) break;
  }
  if (best_index == 0xFF) return plan.status = failure;

  double fa = 0.0;
  state_to_pose(table.spec, plan.goal_state, &plan.goal_pose, &fa);
  plan.has_plan = true;
  plan.execution_time = plan.trajectory.duration;
  plan.margin = plan.arrival_time - plan.execution_time;
  plan.status = plan.margin >= 0.0 ? Status::kOk : Status::kLate;
  return plan.status;
}

}  // namespace pavise
