// BlockObject (paper Algorithm 1) on a generated table (docs/planner.md).
//
// Per call: one landing prediction; up to kMaxCandidates goal candidates (snapped orientation and its lattice
// neighbours x (the table's rolls x free angles + its extra goal states of that cell and orientation)); for each,
// one table lookup and a lower bound on the execution time, tightened lazily (the pose's stored offset bound, the
// cheap screen, the goal IK's: every joint must travel from home to the goal from rest to rest within its limits).
// Candidates are examined in order of that bound: greedy walk to the attractor, IK of the chain, the joined path
// timed; the search stops once the bound of the next candidate cannot beat the best plan. The result is the
// earliest-arriving plan among all candidates, exactly up to the kMaxGoalSolves cap. With shield-centre offsets, the
// offset poses' direct plans are examined first (within one bound quantum of the fastest, up to their cap).
//
// Two arms (docs/planner.md, "Two arms"): when the table serves both, the left arm's candidates are those of the
// landing's mirror image on the same table, with the left arm's limits; both arms' candidates go into one list
// ordered by bound, so the earliest arrival is taken across the arms, and a left plan is mirrored back at the end.
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>

#include <cmath>

namespace pavise {
namespace {

//! Candidate::region of a direct goal state (Plan::region kNoRegion); table regions are < kMaxTableRegions.
constexpr std::uint16_t kDirectGoal = 0xFFFF;
static_assert(kMaxTableRegions < kDirectGoal, "region indices must fit below the direct goal marker");

// Members ordered by size: 24 bytes, kMaxArmCandidates of them on the stack (the state as its 8-byte key).
struct Candidate {
  double bound = 0.0;          // [s] lower bound on the execution time
  std::uint64_t key = 0;       // LatticeState::key() of a state of the table (for the left arm: of the mirror image)
  std::uint16_t region = 0;    // a table region (< kMaxTableRegions), or kDirectGoal for a direct goal state
  bool direct = false;         // the straight segment home -> goal is verified: the plan is that segment
  std::uint8_t tier = 0;       // what bound is: kTierPose, kTierScreen or kTierExact
  std::uint8_t index = 0;      // position in its arm's candidate order
  std::uint8_t solved = 0xFF;  // index of its goal joints in the search's solved list (0xFF: not solved)
  Arm arm = Arm::kRight;
  // Tie-break rank across arms: the right arm's candidates first, each arm's in candidate order.
  std::uint8_t rank() const noexcept {
    return static_cast<std::uint8_t>(index + (arm == Arm::kLeft ? kMaxCandidates : 0));
  }
};

//! Candidate::tier, the bound a candidate has so far, each a lower bound of the next: its pose's offset bound
//! (DirectGoals::offset_bound, a byte read), the cheap screen (screen_bound), the goal IK's (exact_bound).
constexpr std::uint8_t kTierPose = 0;
constexpr std::uint8_t kTierScreen = 1;
constexpr std::uint8_t kTierExact = 2;
//! Pops of one search: each candidate comes up once per tier.
constexpr std::size_t kMaxSearchSteps = 3 * kMaxArmCandidates;

//! Marks "no plan yet" in the best candidate rank (ranks are < kMaxArmCandidates).
constexpr std::uint8_t kNoCandidate = 0xFF;
static_assert(kMaxArmCandidates < kNoCandidate, "candidate ranks must fit below the sentinel");
static_assert(kMaxGoalSolves < 0xFF, "solved indices must fit below their sentinel");
static_assert(sizeof(Candidate) <= 24, "the candidate array is sized for 24-byte entries");

// Resets a plan in place: assigning Plan{} would put a ~6 KiB temporary on the stack.
void reset(Plan& p) noexcept {
  p.status = Status::kInvalidInput;
  p.has_plan = false;
  p.landing = LandingPrediction{};
  p.arm = Arm::kRight;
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
  p.execution_time = p.arrival_time = p.margin = p.offset = 0.0;
  p.work = PlanWork{};
}

// Rest-to-rest minimum time of one joint over distance d with limits v, a [s].
double rest_to_rest(double d, double v, double a) noexcept {
  d = std::fabs(d);
  if (d * a >= v * v) return d / v + v / a;
  return 2.0 * std::sqrt(d / a);
}

double lower_bound(const JointVector& home, const JointVector& goal, const JointLimits& l) noexcept {
  return motion_time_bound(home, goal, l);
}

bool positive_finite(const JointVector& v) noexcept {
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    if (!(v(j) > 0.0) || !std::isfinite(v(j))) return false;
  }
  return true;
}

Status joints_of(const LatticeSpec& spec, const LatticeState& s, JointVector* q, PlanWork* work) noexcept {
  ++work->ik_calls;
  return state_joints(spec, s, q);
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
    if (joints_of(t.spec, LatticeState::from_key(r.attractor), &q, work) != Status::kOk) {
      *status = Status::kTableCorrupt;  // the table's attractor has no IK: the table broke its proof
      return 0;
    }
    w[n] = robot::unwrap_toward(w[n - 1], q);
    ++n;
  } else {
    for (std::uint32_t k = 0; k < r.path_count; ++k) {  // bounded: path_count <= max_path_count
      JointVector q;
      const double* p = t.waypoints + static_cast<std::size_t>(r.path_first + k) * kArmJoints;
      for (int j = 0; j < kArmJoints; ++j) q(j) = p[j];  // bounded: kArmJoints
      w[n++] = q;
    }
  }
  // chain = goal ... attractor; walk it backwards from the attractor's predecessor to the goal.
  for (std::size_t i = chain.size() - 1; i-- > 0;) {  // bounded: chain.size() <= kMaxGreedySteps + 1
    JointVector q;
    if (joints_of(t.spec, chain[i], &q, work) != Status::kOk) {
      *status = Status::kTableCorrupt;  // a state of a verified chain has no IK
      return 0;
    }
    w[n] = robot::unwrap_toward(w[n - 1], q);
    ++n;
  }
  *status = Status::kOk;
  return n;
}

// The cheap lower bound of a candidate's motion time (the earliest-arrival screen): the free angle is joint 2 of
// the goal exactly, and ik_arm_distance_bounds bounds joints 0, 1 and 3 from below per arm branch without any arc
// function; none of the four is continuous (no unwrapping). So the least over the branches of max(T_0, T_1, T_2,
// T_3) <= lower_bound() over all seven joints, each T_j being the same monotone rest_to_rest. Near a fold (where
// the IK polishes its angles) only T_2 is used. False if the IK has no solution (the exact bound would fail too).
//
// The candidates of one shield pose differ only in free angle and come one after the other: their wrist pose is
// computed once.
struct PoseCache {
  IkReference reference{};  // the home's joints 0..3 (set by covered_candidates)
  bool valid = false;
  LatticeState key{};  // the state with its free angle index zeroed
  Pose wrist{};        // wrist_in_torso_from_shield of its shield pose
};

// The cache of a search's screens, referenced to the home.
PoseCache home_cache(const Planner& planner) noexcept {
  PoseCache cache;
  const JointVector& h = planner.home();
  const double home[4] = {h(0), h(1), h(2), h(3)};
  cache.reference = ik_reference(home);
  return cache;
}

bool screen_bound(const Planner& planner, Arm arm, const LatticeState& s, double* bound, PlanWork* work,
                  PoseCache* cache) noexcept {
  const LatticeSpec& spec = planner.table()->spec;
  LatticeState key = s;
  key.i[kAxisFree] = 0;
  if (!cache->valid || !(cache->key == key)) {
    Pose pose;
    double unused = 0.0;
    cache->valid = state_to_pose(spec, s, &pose, &unused) == Status::kOk;
    cache->key = key;
    if (!cache->valid) return false;
    cache->wrist = wrist_in_torso_from_shield(pose);
  }
  const double fa = axis_value(spec.axis[kAxisFree], s.i[kAxisFree]);  // as state_to_pose gives it
  const JointVector& h = planner.home();
  ++work->arm_screens;
  IkArmDistanceBounds b;
  if (ik_arm_distance_bounds(cache->wrist, fa, cache->reference, &b) != Status::kOk || b.count == 0) return false;
  const JointLimits& l = planner.limits(arm);
  const double t2 = rest_to_rest(fa - h(2), l.max_velocity(2), l.max_acceleration(2));
  if (!b.exact) {
    *bound = t2;
    return true;
  }
  double best = INFINITY;
  for (std::size_t k = 0; k < b.count; ++k) {  // bounded: kMaxArmBranches
    double t = std::fmax(t2, rest_to_rest(b.d[k][0], l.max_velocity(0), l.max_acceleration(0)));
    t = std::fmax(t, rest_to_rest(b.d[k][1], l.max_velocity(1), l.max_acceleration(1)));
    t = std::fmax(t, rest_to_rest(b.d[k][2], l.max_velocity(3), l.max_acceleration(3)));
    best = std::fmin(best, t);
  }
  *bound = best;
  return true;
}

// The exact lower bound of a screened candidate (its goal IK). False if the IK fails (not for a valid table).
// Its goal joints are kept in *goal_q for the candidate's path (a direct plan needs no second IK).
bool exact_bound(const Planner& planner, Candidate* c, PlanWork* work, JointVector* goal_q_out) noexcept {
  JointVector& goal_q = *goal_q_out;
  if (joints_of(planner.table()->spec, LatticeState::from_key(c->key), &goal_q, work) != Status::kOk) return false;
  // In the table's frame both arms start at the table's home; the left arm's limits are its own. A direct plan is
  // the straight segment: its bound is that segment's time itself (the search then times no other).
  const JointVector goal = robot::unwrap_toward(planner.home(), goal_q);
  c->bound = c->direct && planner.options().direct_segments
                 ? segment_time_bound(planner.home(), goal, planner.limits(c->arm))
                 : lower_bound(planner.home(), goal, planner.limits(c->arm));
  c->tier = kTierExact;
  return true;
}

// Whether the landing's position cell (the position of all its goal candidates) is one of G_S's positions: the
// cap-window test of one state at that cell with an orientation and free angle of the window (G_S's position test
// does not depend on them).
bool landing_cell_in_goal(const Planner& planner, const LandingPrediction& landing) noexcept {
  const Table& t = *planner.table();
  if (!landing.has_landing) return false;
  LatticeState cell;
  if (snap_euler(t.spec, landing.point, 0.0, 0.0, 0.0, 0.0, &cell) != Status::kOk) return false;
  std::int32_t roll = 0;
  while (roll < kRollMaskBits && !roll_mask_has(t.goal.roll_mask, roll)) ++roll;  // bounded: kRollMaskBits
  cell.i[kAxisYaw] = static_cast<std::int16_t>(t.goal.yaw_first);
  cell.i[kAxisPitch] = static_cast<std::int16_t>(t.goal.pitch_min);
  cell.i[kAxisRoll] = static_cast<std::int16_t>(roll);
  cell.i[kAxisFree] = static_cast<std::int16_t>(t.goal.free_min);
  return cap_goal_contains(planner.goal().cap, cell);
}

// A direct candidate's pose bound (tier kTierPose), if it has one: its free angle in dg's window, its pose's byte set.
bool pose_bound(const Table& table, const DirectGoals& dg, const LatticeState& s, std::int32_t at, bool direct,
                double scale, Candidate* c) noexcept {
  if (!direct || s.i[kAxisFree] < dg.free_min || s.i[kAxisFree] > dg.free_max) return false;
  double bound = 0.0;
  if (!direct_offset_bound(dg, direct_goal_group(table, s), at, &bound)) return false;
  c->bound = bound * scale;
  c->tier = kTierPose;
  return true;
}

// Stage 1: the candidates' subregions and, for the earliest-arrival choice, their screening lower bounds.
// Returns the number of covered candidates, or sets *status to kTableCorrupt.
// The candidates are those of one arm (states in the table's frame: the landing's mirror image for the left arm);
// they are appended to cands[n0 ..). Returns the new count.
std::size_t covered_candidates(const Planner& planner, Arm arm, const LatticeState* states, std::size_t n_states,
                               Candidate* cands, std::size_t n0, PlanWork* work, Status* status) noexcept {
  const Table& table = *planner.table();
  const bool earliest = planner.options().choice == Choice::kEarliestArrival;
  std::size_t n = n0;
  *status = Status::kOk;
  PoseCache cache = home_cache(planner);
  // The offset bounds of the landing cell's poses, where they hold (Planner::pose_bounds): every candidate of an arm
  // sits at that one position.
  const DirectGoals* dg = planner.pose_bounds() && n_states > 0 ? planner.direct_goals() : nullptr;
  const std::int32_t at = dg != nullptr ? direct_position_index(*dg, position_code(table.spec, states[0])) : -1;
  for (std::size_t k = 0; k < n_states; ++k) {  // bounded: kMaxCandidates
    ++work->lookups;
    std::uint32_t r = 0;
    bool direct = false;
    if (planner.lookup(states[k], &r, &direct) != Status::kOk) continue;
    if (r >= table.region_count && r != kNoRegion) {
      *status = Status::kTableCorrupt;
      return 0;
    }
    ++work->covered;
    Candidate c;
    c.key = states[k].key();
    c.region = r == kNoRegion ? kDirectGoal : static_cast<std::uint16_t>(r);
    c.direct = direct;
    c.index = static_cast<std::uint8_t>(k);
    c.arm = arm;
    // The bound orders the earliest-arrival search; the paper's rule takes candidates in their own order and
    // needs no goal IK before it plans one. A direct candidate of the direct goal states' window starts with its
    // pose's offset bound (the least over the pose's direct plans); any other gets the cheap screen now. The search
    // tightens a bound when its candidate comes up (screen_bound, exact_bound). No IK solution: not for a valid
    // table.
    c.tier = earliest ? kTierScreen : kTierExact;
    if (earliest && !(at >= 0 && pose_bound(table, *dg, states[k], at, direct, planner.pose_bound_scale(arm), &c))) {
      if (!screen_bound(planner, arm, states[k], &c.bound, work, &cache)) continue;
    }
    cands[n++] = c;
  }
  return n;
}

// Stage 2: the examination order, a binary min-heap of candidate indices by (bound, rank) (ties: the lower rank,
// i.e. candidate order with the right arm's first). Pops and pushes cost O(log n): the search pops each candidate at
// most three times (pose bound, screened, exact) and usually stops after a handful.
class CandidateHeap {
 public:
  CandidateHeap(const Candidate* cands, std::size_t n) noexcept : c_(cands) {
    for (std::size_t i = 0; i < n; ++i) push(static_cast<std::uint16_t>(i));  // bounded: kMaxArmCandidates
  }
  bool empty() const noexcept { return n_ == 0; }
  std::uint16_t top() const noexcept { return h_[0]; }
  void push(std::uint16_t i) noexcept {
    if (n_ >= kMaxArmCandidates) return;  // cannot happen: at most n live entries
    std::size_t at = n_++;
    h_[at] = i;
    while (at > 0) {  // bounded: log2(kMaxArmCandidates) levels
      const std::size_t up = (at - 1) / 2;
      if (!less(h_[at], h_[up])) break;
      swap(at, up);
      at = up;
    }
  }
  void pop() noexcept {
    h_[0] = h_[--n_];
    std::size_t at = 0;
    for (;;) {  // bounded: log2(kMaxArmCandidates) levels
      const std::size_t l = 2 * at + 1, r = l + 1;
      std::size_t m = at;
      if (l < n_ && less(h_[l], h_[m])) m = l;
      if (r < n_ && less(h_[r], h_[m])) m = r;
      if (m == at) break;
      swap(at, m);
      at = m;
    }
  }

 private:
  bool less(std::uint16_t a, std::uint16_t b) const noexcept {
    return c_[a].bound < c_[b].bound || (c_[a].bound == c_[b].bound && c_[a].rank() < c_[b].rank());
  }
  void swap(std::size_t a, std::size_t b) noexcept {
    const std::uint16_t t = h_[a];
    h_[a] = h_[b];
    h_[b] = t;
  }
  const Candidate* c_;
  std::uint16_t h_[kMaxArmCandidates] = {};
  std::size_t n_ = 0;
};

// The goal IK solves of one search. The first kMaxGoalSolves goal joints are kept for the candidates' paths (a
// direct plan then needs no second IK). Direct goal states past kMaxGoalSolves of them are left out: the worst
// case stays bounded when the screen cannot separate them (docs/planner.md, "Earliest arrival"). The table's own
// candidates are always solved, so a plan is never later than the one without direct goal states.
class GoalSolves {
 public:
  // Gives *c its exact bound: true if it goes back into the search, false if it is left out (or has no IK).
  bool solve(const Planner& planner, Candidate* c, PlanWork* work) noexcept {
    const bool extension = c->region == kDirectGoal;
    if (extension && direct_++ >= kMaxGoalSolves) {
      ++work->left_out;
      return false;
    }
    JointVector* keep = exact_ < kMaxGoalSolves ? &q_[exact_] : &spare_;
    const bool ok = exact_bound(planner, c, work, keep);
    if (ok && keep != &spare_) c->solved = static_cast<std::uint8_t>(exact_);
    ++exact_;
    return ok;
  }
  // The goal joints kept for c, or nullptr.
  const JointVector* joints(const Candidate& c) const noexcept {
    return c.solved < kMaxGoalSolves ? &q_[c.solved] : nullptr;
  }

 private:
  std::size_t exact_ = 0, direct_ = 0;
  JointVector q_[kMaxGoalSolves];
  JointVector spare_;  // the joints of solves past the kept ones (their paths solve them again)
};

// A candidate that came up before its bound is exact: its next tier (the screen after the pose bound, the goal IK
// after the screen). True if it goes back into the search, false if it drops out (no IK: not for a valid table; or
// left out at kMaxGoalSolves).
bool tighten(const Planner& planner, Candidate* c, PoseCache* cache, GoalSolves* solves, PlanWork* work) noexcept {
  if (c->tier == kTierPose) {
    double screen = 0.0;
    if (!screen_bound(planner, c->arm, LatticeState::from_key(c->key), &screen, work, cache)) return false;
    c->bound = std::fmax(c->bound, screen);
    c->tier = kTierScreen;
    return true;
  }
  return solves->solve(planner, c, work);
}

// The chosen plan's goal pose, the left arm's frame for a left plan, and its status (kOk, kLate, or kTableCorrupt
// if a mirror image fails: never for the values a table's proofs produced).
Status finish_plan(const Table& table, Plan* out) noexcept {
  Plan& plan = *out;
  double fa = 0.0;
  state_to_pose(table.spec, plan.goal_state, &plan.goal_pose, &fa);
  if (plan.arm == Arm::kLeft) {
    // Back to the left arm: exact negations of values the table's proofs produced (never fails for them).
    const Pose table_pose = plan.goal_pose;
    const JointVector table_goal = plan.goal_joints;
    if (mirror_pose(table_pose, &plan.goal_pose) != Status::kOk ||
        mirror_joints(table_goal, &plan.goal_joints) != Status::kOk ||
        mirror_trajectory(plan.trajectory, &plan.trajectory) != Status::kOk) {
      return Status::kTableCorrupt;
    }
  }
  plan.has_plan = true;
  plan.execution_time = plan.trajectory.duration;
  plan.margin = plan.arrival_time - plan.execution_time;
  return plan.margin >= 0.0 ? Status::kOk : Status::kLate;
}

// Stage 3 for one candidate: its waypoints home ... goal and its chain. Returns the waypoint count (0 with
// *status set on failure).
// solved: the goal joints of the candidate if exact_bound computed them, else nullptr.
std::size_t candidate_path(const Planner& planner, const Candidate& c, const JointVector* solved,
                           JointVector* waypoints, GreedyChain* chain, PlanWork* work, Status* status) noexcept {
  const Table& table = *planner.table();
  if (c.direct && planner.options().direct_segments) {
    // The generator verified home -> goal as one straight segment: no stored path, no greedy chain.
    chain->clear();
    const LatticeState state = LatticeState::from_key(c.key);
    chain->push_back(state);
    waypoints[0] = planner.home();
    JointVector q;
    if (solved != nullptr) {
      q = *solved;
    } else if (joints_of(table.spec, state, &q, work) != Status::kOk) {
      *status = Status::kTableCorrupt;
      return 0;
    }
    waypoints[1] = robot::unwrap_toward(planner.home(), q);
    *status = Status::kOk;
    return 2;
  }
  const TableRegion& r = table.regions[c.region];
  const GoalPredicate goal = planner.goal().predicate();
  LatticeWork lw{};
  const Status walked = greedy_walk(table.spec, planner.heuristic(), goal, LatticeState::from_key(c.key),
                                    LatticeState::from_key(r.attractor), r.chain_bound, chain, &lw);
  work->lattice.heuristic_evals += lw.heuristic_evals;
  work->lattice.goal_tests += lw.goal_tests;
  work->lattice.joint_calls += lw.joint_calls;
  if (walked != Status::kOk) {
    // A covered state whose walk fails or misses its attractor within the region's bound: the table broke its proof.
    *status = walked == Status::kNotCovered || walked == Status::kBudgetExhausted ? Status::kTableCorrupt : walked;
    return 0;
  }
  work->greedy_steps += static_cast<std::uint32_t>(chain->size() - 1);
  return build_path(table, planner.home(), r, *chain, waypoints, work, status);
}

// Stage 2b, shield-centre offsets (docs/planner.md, "Shield-centre offsets"), before the centred search: the offset
// poses of each arm whose stored bound is more than one quantum below the best plan so far, least bound first; each
// one's direct states get the screen, the goal IK and the straight segment's timing, and a strictly earlier one
// becomes the plan (the centred search after it keeps a centred plan that ties). At most kMaxOffsetExpansions poses
// per arm; poses left unexamined that might have won are counted in left_out.
class OffsetStage {
 public:
  OffsetStage(const Planner& planner, Plan* plan, double* best) noexcept
      : p_(planner), plan_(*plan), best_(*best), quantum_(planner.direct_goals()->offset_bound_quantum) {}

  void run(Trajectory* scratch) noexcept {
    const int arms = p_.two_arms() ? 2 : 1;
    for (int a = 0; a < arms; ++a) {  // bounded: 2 arms
      const Arm arm = a == 0 ? Arm::kRight : Arm::kLeft;
      LandingPrediction landing = plan_.landing;
      if (arm == Arm::kLeft && mirror_landing(plan_.landing, &landing) != Status::kOk) break;
      if (!landing_cell_in_goal(p_, landing)) continue;
      scale_ = p_.pose_bound_scale(arm);  // > 0: setup checked
      const std::size_t m = offset_goal_poses(*p_.table(), *p_.direct_goals(), landing, p_.options().shield_offset,
                                              (best_ - quantum_) / scale_, poses_, kMaxOffsetExpansions);
      plan_.work.offset_poses += static_cast<std::uint32_t>(m);
      examine(arm, m < kMaxOffsetExpansions ? m : kMaxOffsetExpansions, m, scratch);
    }
  }

  bool found() const noexcept { return found_; }

 private:
  // The kept poses, least bound first, while a bound is more than one quantum below the best plan: its direct plans
  // could then be a quantum or more faster (the bounds are rounded down to the quantum, so poses within it of the
  // best would mostly tie). The answer is the fastest over centred and offset goals within one quantum.
  void examine(Arm arm, std::size_t kept, std::size_t total, Trajectory* scratch) noexcept {
    PoseCache cache = home_cache(p_);
    for (std::size_t k = 0; k < kept; ++k) {  // bounded: kMaxOffsetExpansions
      if (!(poses_[k].bound * scale_ < best_ - quantum_)) return;
      ++plan_.work.offset_expansions;
      expand(arm, poses_[k], &cache, scratch);
    }
    // Every kept pose examined: the poses not kept (bounds >= the last kept one's) might still have beaten the plan.
    if (total > kept && kept > 0 && poses_[kept - 1].bound * scale_ < best_ - quantum_) {
      plan_.work.left_out += static_cast<std::uint32_t>(total - kept);
    }
  }

  // The pose's direct states: each one's cheap screen first, then goal IK and timing in screen order while a screen
  // can still beat the best plan (the first is usually the pose's fastest).
  void expand(Arm arm, const OffsetPose& pose, PoseCache* cache, Trajectory* scratch) noexcept {
    const Table& table = *p_.table();
    const DirectGoals& dg = *p_.direct_goals();
    struct Screened {
      double bound;
      std::int16_t fa;
      std::uint16_t region;  // a table region, or kDirectGoal
    };
    Screened sc[kMaxCandidates];  // validate_direct_goals keeps the window within kMaxCandidates
    std::size_t ns = 0;
    for (std::int32_t fa = dg.free_min; fa <= dg.free_max && ns < kMaxCandidates; ++fa) {  // bounded: kMaxCandidates
      LatticeState s = pose.state;
      s.i[kAxisFree] = static_cast<std::int16_t>(fa);
      ++plan_.work.lookups;
      std::uint32_t region = kNoRegion;
      if (!direct_goal_bit(table, dg, pose.group, fa, pose.position)) {
        bool direct = false;
        if (table_lookup(table, s, &region, &direct) != Status::kOk || !direct) continue;
      }
      double screen = 0.0;
      if (!screen_bound(p_, arm, s, &screen, &plan_.work, cache) || !(screen < best_)) continue;
      std::size_t at = ns++;
      for (; at > 0 && sc[at - 1].bound > screen; --at) sc[at] = sc[at - 1];  // bounded: kMaxCandidates
      sc[at] = Screened{screen, static_cast<std::int16_t>(fa),
                        region == kNoRegion ? kDirectGoal : static_cast<std::uint16_t>(region)};
    }
    for (std::size_t k = 0; k < ns && sc[k].bound < best_; ++k) {  // bounded: kMaxCandidates
      LatticeState s = pose.state;
      s.i[kAxisFree] = sc[k].fa;
      JointVector q;
      if (joints_of(table.spec, s, &q, &plan_.work) != Status::kOk) continue;  // not for a valid table
      const JointVector w[2] = {p_.home(), robot::unwrap_toward(p_.home(), q)};
      if (!(segment_time_bound(w[0], w[1], p_.limits(arm)) < best_)) continue;
      ++plan_.work.timings;
      if (time_path(w, 2, p_.limits(arm), p_.options().timing, scratch) != Status::kOk) continue;
      if (!(scratch->duration < best_)) continue;
      best_ = scratch->duration;
      plan_.trajectory = *scratch;
      plan_.chain.clear();
      plan_.chain.push_back(s);
      plan_.arm = arm;
      plan_.goal_state = s;
      plan_.region = sc[k].region == kDirectGoal ? kNoRegion : sc[k].region;
      plan_.candidate = kOffsetGoalCandidate;
      plan_.goal_joints = w[1];
      plan_.direct = true;
      plan_.arrival_time = pose.crossing_time;
      plan_.offset = pose.offset;
      found_ = true;
    }
  }

  const Planner& p_;
  Plan& plan_;
  double& best_;
  double quantum_;      // [s] of the offset bounds
  double scale_ = 1.0;  // of the offset bounds for the arm at hand (Planner::pose_bound_scale)
  bool found_ = false;
  OffsetPose poses_[kMaxOffsetExpansions];
};

// The offset stage in its own frame (its poses, screens and scratch): a planner without offsets never enters it, so its
// stack stays as it was (the Cortex-M7 image's reserve is measured without offsets).
[[gnu::noinline]] bool run_offset_stage(const Planner& planner, Plan* plan, double* best,
                                        Trajectory* scratch) noexcept {
  OffsetStage stage(planner, plan, best);
  stage.run(scratch);
  return stage.found();
}

}  // namespace

double motion_time_bound(const JointVector& from, const JointVector& to, const JointLimits& l) noexcept {
  double t = 0.0;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    t = std::fmax(t, rest_to_rest(to(j) - from(j), l.max_velocity(j), l.max_acceleration(j)));
  }
  return t;
}

double segment_time_bound(const JointVector& from, const JointVector& to, const JointLimits& l) noexcept {
  double v = INFINITY, a = INFINITY;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    const double d = std::fabs(to(j) - from(j));
    if (!(d > 0.0)) continue;
    v = std::fmin(v, l.max_velocity(j) / d);
    a = std::fmin(a, l.max_acceleration(j) / d);
  }
  // Less 1e-12 of itself: time_path's own rounding of the same segment must never come out below it.
  return std::isfinite(v) ? rest_to_rest(1.0, v, a) * (1.0 - 1e-12) : 0.0;
}

const char* to_string(LimitProfile profile) noexcept {
  switch (profile) {
    case LimitProfile::kMoveIt:
      return "moveit";
    case LimitProfile::kUrdf:
      return "urdf";
    case LimitProfile::kCustom:
      return "custom";
  }
  return "unknown";
}

Status limit_profile_from_name(const char* name, LimitProfile* out) noexcept {
  if (name == nullptr || out == nullptr) return Status::kInvalidInput;
  constexpr LimitProfile kAll[] = {LimitProfile::kMoveIt, LimitProfile::kUrdf, LimitProfile::kCustom};
  for (const LimitProfile p : kAll) {  // bounded: the three enumerators
    const char* s = to_string(p);
    bool same = false;
    for (std::size_t i = 0; i <= kMaxLimitProfileName; ++i) {  // bounded: kMaxLimitProfileName
      if (name[i] != s[i]) break;
      if (name[i] == '\0') {
        same = true;
        break;
      }
    }
    if (same) {
      *out = p;
      return Status::kOk;
    }
  }
  return Status::kInvalidInput;
}

Status limit_profile_limits(LimitProfile profile, JointLimits* out) noexcept {
  return limit_profile_limits(profile, Arm::kRight, out);
}

Status limit_profile_limits(LimitProfile profile, Arm arm, JointLimits* out) noexcept {
  if (out == nullptr || (arm != Arm::kRight && arm != Arm::kLeft)) return Status::kInvalidInput;
  switch (profile) {
    case LimitProfile::kMoveIt:
      out->max_velocity = moveit_max_velocity(arm);
      out->max_acceleration = moveit_max_acceleration(arm);
      return Status::kOk;
    case LimitProfile::kUrdf:
      // The URDF's <limit velocity> values (the same for both arms); it has no acceleration limits, so the arm's
      // MoveIt ones stay.
      out->max_velocity = robot::velocity_limit();
      out->max_acceleration = moveit_max_acceleration(arm);
      return Status::kOk;
    case LimitProfile::kCustom:
      break;
  }
  return Status::kInvalidInput;
}

Status Planner::setup(const Table& table, const PlanOptions& options) noexcept {
  table_ = nullptr;
  if (validate_table(table) != Status::kOk) return Status::kTableMismatch;
  TableGoal goal;
  if (table_goal(table, &goal) != Status::kOk) return Status::kTableMismatch;
  JointLimits limits = options.limits;
  JointLimits limits_left = options.limits;  // user limits: the same numbers for both arms
  if (options.limit_profile != LimitProfile::kCustom &&
      (limit_profile_limits(options.limit_profile, Arm::kRight, &limits) != Status::kOk ||
       limit_profile_limits(options.limit_profile, Arm::kLeft, &limits_left) != Status::kOk)) {
    return Status::kInvalidInput;  // a value outside the enum
  }
  if (!positive_finite(limits.max_velocity) || !positive_finite(limits.max_acceleration) ||
      !positive_finite(limits_left.max_velocity) || !positive_finite(limits_left.max_acceleration)) {
    return Status::kInvalidInput;
  }
  if (!(options.timing.max_deviation > 0.0) || !std::isfinite(options.timing.max_deviation)) {
    return Status::kInvalidInput;
  }
  options_ = options;
  limits_ = limits;
  limits_left_ = limits_left;
  two_arms_ = options.both_arms && table_serves_both_arms(table) && surface_is_symmetric(goal.cap.params.surface);
  home_ = table_home(table);
  goal_ = goal;
  heuristic_ = table_heuristic(table);
  direct_goals_ = nullptr;
  if (options.direct_goals != nullptr) {
    if (validate_direct_goals(table, *options.direct_goals) != Status::kOk) return Status::kTableMismatch;
    // Direct goal states are direct plans by construction: without direct segments (the paper's path) they have
    // no path to plan.
    if (options.direct_segments) direct_goals_ = options.direct_goals;
  }
  bound_scale_ = direct_goals_ != nullptr ? offset_bound_scale(*direct_goals_, limits) : 0.0;
  bound_scale_left_ = direct_goals_ != nullptr ? offset_bound_scale(*direct_goals_, limits_left) : 0.0;
  pose_bounds_ = direct_goals_ != nullptr && options.choice == Choice::kEarliestArrival && bound_scale_ > 0.0 &&
                 bound_scale_left_ > 0.0;
  if (options.shield_offset != 0.0) {
    // Offsets need the stored bounds (and limits they hold for), the earliest-arrival search they extend, and a box
    // of kOffsetReach cells that reaches past the radius on every axis.
    double cell = INFINITY;
    for (const int a : {kAxisX, kAxisY, kAxisZ}) cell = std::fmin(cell, table.spec.axis[a].res);  // bounded: 3 axes
    if (!(options.shield_offset > 0.0) || !(options.shield_offset <= kMaxShieldOffset) ||
        !(options.shield_offset <= (kOffsetReach - 1) * cell) || !pose_bounds_) {
      direct_goals_ = nullptr;
      pose_bounds_ = false;
      bound_scale_ = bound_scale_left_ = 0.0;
      return Status::kInvalidInput;
    }
  }
  table_ = &table;
  return Status::kOk;
}

Status Planner::lookup(const LatticeState& s, std::uint32_t* region, bool* direct) const noexcept {
  if (!ready() || region == nullptr) return Status::kInvalidInput;
  // A state of the direct goal states' own free angles: their one-bit lookup first (most candidates of a widened
  // window are there), then the table (for such a state: one of its extra goal states). A state that is both has a
  // verified direct segment either way (the generator checked both the same way): the same plan.
  if (direct_goals_ != nullptr && direct_goal_covered(*table_, *direct_goals_, s)) {  // checks spec and slot itself
    *region = kNoRegion;
    if (direct != nullptr) *direct = true;
    return Status::kOk;
  }
  return table_lookup(*table_, s, region, direct);
}

Status Planner::plan(const ObjectState& object, Plan* out) const noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  reset(*out);
  Plan& plan = *out;
  if (!ready()) return plan.status = Status::kNotReady;
  const Table& table = *table_;
  plan.landing = predict_landing(object, goal_.cap.params.surface);
  if (plan.landing.status != Status::kOk) return plan.status = plan.landing.status;
  plan.arrival_time = plan.landing.time;

  // 1. Candidates of each arm, their subregions and the goal IK -> lower bounds. The left arm's are those of the
  // landing's mirror image on the same table (the table's frame is the right arm's).
  LatticeState states[kMaxCandidates];
  Candidate cands[kMaxArmCandidates];
  std::size_t n = 0;
  const int arms = two_arms_ ? 2 : 1;
  for (int a = 0; a < arms; ++a) {  // bounded: 2 arms
    const Arm arm = a == 0 ? Arm::kRight : Arm::kLeft;
    LandingPrediction landing = plan.landing;
    if (arm == Arm::kLeft && mirror_landing(plan.landing, &landing) != Status::kOk) break;  // not for a landing
    // Every candidate of an arm sits at the landing's one position cell, and every covered state (window, extra or
    // direct goal state) lies in G_S: a cell outside G_S's positions (e.g. the other half of the cap) has none.
    if (!landing_cell_in_goal(*this, landing)) continue;
    const std::size_t n_states = goal_candidates(landing, states, kMaxCandidates);
    plan.work.candidates += static_cast<std::uint32_t>(n_states);
    Status covered_status = Status::kOk;
    n = covered_candidates(*this, arm, states, n_states, cands, n, &plan.work, &covered_status);
    if (covered_status != Status::kOk) return plan.status = covered_status;
  }
  // A one-arm planner cannot serve the left half: say so rather than call the goal uncovered.
  const bool left_half = plan.landing.point(1) > goal_.cap.params.surface.centre(1);
  const Status uncovered = (!two_arms_ && left_half) ? Status::kLeftArmUnavailable : Status::kNotCovered;
  if (n == 0 && !(options_.shield_offset > 0.0)) return plan.status = uncovered;

  // 2. Examination order: the paper's candidate order (the right arm's first), or ascending lower bound (ties:
  // that order), kept by the heap below as bounds become exact.

  // 3. Plan candidates until none can beat the best.
  JointVector waypoints[kMaxTrajectoryWaypoints];
  Trajectory scratch;
  GreedyChain chain;
  Status failure = uncovered;
  double best = INFINITY;
  std::uint8_t best_rank = kNoCandidate;
  // Best first with lazy bounds: the candidate with the least bound comes up; a screened one gets its exact bound
  // (the goal IK) and goes back, an exact one is planned. Since screen <= exact, the candidates are planned in the
  // order of their exact bounds, as if all had been solved first, and the search stops when the least remaining
  // bound cannot beat the best plan: every candidate comes up at most three times (pose bound, screen, exact).
  GoalSolves solves;
  PoseCache cache = home_cache(*this);  // of the screens of candidates that come up with their pose bound
  // Offsets first (step 8): they win most throws, and the best plan they give prunes the centred search below. A
  // centred plan that ties keeps its place (it records on equal time with any rank: an offset plan has none).
  const bool offset_plan = options_.shield_offset > 0.0 && run_offset_stage(*this, &plan, &best, &scratch);
  CandidateHeap heap(cands, n);  // the paper's choice: all bounds 0, so candidate order
  for (std::size_t step = 0; step < kMaxSearchSteps && !heap.empty(); ++step) {  // bounded: kMaxSearchSteps
    const std::uint16_t top = heap.top();
    Candidate& c = cands[top];
    if (c.bound > best || (c.bound == best && c.rank() > best_rank)) break;  // least first: no later one can win
    heap.pop();
    if (c.tier != kTierExact) {
      if (tighten(*this, &c, &cache, &solves, &plan.work)) heap.push(top);
      continue;
    }
    Status built = Status::kOk;
    const std::size_t count = candidate_path(*this, c, solves.joints(c), waypoints, &chain, &plan.work, &built);
    if (built != Status::kOk) {
      failure = built;
      continue;
    }
    ++plan.work.timings;
    // The left arm's path is the mirror image of this one; |dq| per joint is the same, so timing it here with the
    // left arm's limits gives the left trajectory's times (mirror_trajectory).
    if (time_path(waypoints, count, limits(c.arm), options_.timing, &scratch) != Status::kOk) {
      failure = Status::kTableCorrupt;  // setup checked the limits: only a path the table should not hold fails
      continue;
    }
    const bool better = scratch.duration < best || (scratch.duration == best && c.rank() < best_rank);
    if (better) {
      best = scratch.duration;
      best_rank = c.rank();
      plan.trajectory = scratch;
      plan.chain = chain;
      plan.arm = c.arm;
      plan.goal_state = LatticeState::from_key(c.key);
      plan.region = c.region == kDirectGoal ? kNoRegion : c.region;
      plan.candidate = c.index;
      plan.goal_joints = waypoints[count - 1];
      plan.direct = c.direct && options_.direct_segments;
      plan.arrival_time = plan.landing.time;  // a centred goal (it may replace an offset plan)
      plan.offset = 0.0;
    }
    if (options_.choice == Choice::kFirstCandidate) break;
  }
  if (best_rank == kNoCandidate && !offset_plan) return plan.status = failure;
  return plan.status = finish_plan(table, &plan);
}

JointVector Planner::home(Arm arm) const noexcept {
  JointVector h = home_;
  if (arm == Arm::kLeft) mirror_joints(home_, &h);  // a table's home is within the limits: never refused
  return h;
}

bool table_serves_both_arms(const Table& table) noexcept { return table.other_arm == OtherArm::kMirroredHome; }

Status plan_block(const Table& table, const ObjectState& object, const PlanOptions& options, Plan* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  Planner planner;
  const Status st = planner.setup(table, options);
  if (st != Status::kOk) {
    reset(*out);
    return out->status = st;
  }
  return planner.plan(object, out);
}

}  // namespace pavise
