// Finding the subregion of a goal state in a generated table: one directory read and a bounded binary search.
#include <pavise/ctmp/table_index.hpp>
#include <pavise/planner.hpp>

#include <pavise/gen/pr2_constants.hpp>

#include <cmath>

namespace pavise {
namespace {

// First index in [0, n) whose key is >= k (n if none). n <= kMaxExtraStates, so kTableMaxSearchSteps halvings
// always finish.
std::uint32_t lower_bound_key(const std::uint64_t* keys, std::uint32_t n, std::uint64_t k) noexcept {
  std::uint32_t lo = 0, hi = n;
  for (int step = 0; step < kTableMaxSearchSteps + 1 && lo < hi; ++step) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    if (keys[mid] < k)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

bool goal_contains_fn(const void* context, const LatticeState& s) noexcept {
  return table_goal_contains(*static_cast<const TableGoal*>(context), s);
}

}  // namespace

GoalPredicate TableGoal::predicate() const noexcept {
  GoalPredicate p;
  p.contains = &goal_contains_fn;
  p.context = this;
  return p;
}

bool table_goal_contains(const TableGoal& g, const LatticeState& s) noexcept {
  if (cap_goal_contains(g.cap, s)) return true;
  if (g.extra_count == 0 || g.extra_key == nullptr || !state_in_spec(g.cap.spec, s)) return false;
  const std::uint64_t k = extra_order_key(s);
  const std::uint32_t i = lower_bound_key(g.extra_key, g.extra_count, k);
  return i < g.extra_count && g.extra_key[i] == k;
}

Status validate_table(const Table& t) noexcept {
  if (t.schema_version != kTableSchemaVersion) return Status::kTableMismatch;
  if (t.urdf_hash != pr2::kUrdfHash || t.robot_config_hash != pr2::kConfigHash) return Status::kTableMismatch;
  if (validate_spec(t.spec) != Status::kOk) return Status::kTableMismatch;
  if (t.other_arm != OtherArm::kTucked && t.other_arm != OtherArm::kMirroredHome) return Status::kTableMismatch;
  for (double v : t.other_arm_joints) {  // bounded: kArmJoints
    if (!std::isfinite(v)) return Status::kTableMismatch;
  }
  if (t.limit_profile == nullptr) return Status::kTableMismatch;
  std::size_t name_length = 0;
  while (name_length <= kMaxLimitProfileName && t.limit_profile[name_length] != '\0')
    ++name_length;  // bounded: kMaxLimitProfileName
  if (name_length == 0 || name_length > kMaxLimitProfileName) return Status::kTableMismatch;
  const TableGoalRegion& g = t.goal;
  const std::int64_t pitch = static_cast<std::int64_t>(g.pitch_max) - g.pitch_min + 1;
  const std::int64_t free = static_cast<std::int64_t>(g.free_max) - g.free_min + 1;
  const std::int64_t cells = static_cast<std::int64_t>(g.yaw_length) * pitch * roll_mask_count(g.roll_mask) * free;
  if (g.yaw_length < 1 || pitch < 1 || free < 1 || cells != static_cast<std::int64_t>(t.cell_count) ||
      t.cell_count > kMaxTableCells) {
    return Status::kTableMismatch;
  }
  // The sizes that bound every pass over the arrays (check_table_integrity's among them).
  if (t.state_count > kMaxTableStates || t.waypoint_count > kMaxTableWaypoints) return Status::kTableMismatch;
  if ((t.state_count > 0 && (t.position_code == nullptr || t.state_region == nullptr)) ||
      (t.region_count > 0 && t.regions == nullptr) || (t.waypoint_count > 0 && t.waypoints == nullptr)) {
    return Status::kTableMismatch;
  }
  if (t.cell_begin == nullptr || t.cell_begin[0] != 0 || t.cell_begin[t.cell_count] != t.state_count) {
    return Status::kTableMismatch;
  }
  if (t.max_chain > kMaxGreedySteps || t.region_count > kMaxTableRegions) return Status::kTableMismatch;
  if (t.extra_count > kMaxExtraStates || t.max_extra_per_pose > kMaxExtraPerPose ||
      (t.extra_count > 0 && (t.extra_key == nullptr || t.extra_region == nullptr))) {
    return Status::kTableMismatch;
  }
  // The planner's fixed capacities must hold whatever this table can produce.
  if (static_cast<std::int64_t>(kOrientationCandidates) * (roll_mask_count(g.roll_mask) * free + t.max_extra_per_pose) >
      static_cast<std::int64_t>(kMaxCandidates)) {
    return Status::kTableMismatch;
  }
  // In 64 bits: a corrupt table's bounds near 2^32 must not wrap around to a small sum.
  const std::uint64_t stored = t.max_path_count > 0 ? t.max_path_count : 1u;
  if (1u + stored + static_cast<std::uint64_t>(t.max_chain) > kMaxTrajectoryWaypoints) {
    return Status::kTableMismatch;
  }
  if (position_code_count(t.spec) > kMaxPositionCodes) return Status::kTableMismatch;
  return Status::kOk;
}

Status table_goal_region(const Table& t, CapGoalRegion* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  CapGoalParams p;
  p.surface.centre = Vec3(t.goal.centre[0], t.goal.centre[1], t.goal.centre[2]);
  p.surface.radius = t.goal.radius;
  p.surface.axis = Vec3(t.goal.axis[0], t.goal.axis[1], t.goal.axis[2]);
  p.surface.half_angle = t.goal.half_angle;
  p.shell = t.goal.shell;
  p.angle_margin = t.goal.angle_margin;
  p.right_half = t.goal.right_half != 0;
  p.yaw_first = t.goal.yaw_first;
  p.yaw_length = t.goal.yaw_length;
  p.pitch_min = t.goal.pitch_min;
  p.pitch_max = t.goal.pitch_max;
  p.roll_mask = t.goal.roll_mask;
  p.free_min = t.goal.free_min;
  p.free_max = t.goal.free_max;
  return make_cap_goal_region(t.spec, p, out);
}

Status table_goal(const Table& t, TableGoal* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  const Status st = table_goal_region(t, &out->cap);
  if (st != Status::kOk) return st;
  out->extra_key = t.extra_key;
  out->extra_count = t.extra_key == nullptr ? 0u : t.extra_count;
  return Status::kOk;
}

namespace {
// The joint map of the kJoint metric: a lattice state's configuration by the runtime IK rule.
Status ik_joint_map(const void* context, const LatticeState& s, JointVector* q) noexcept {
  return state_joints(*static_cast<const LatticeSpec*>(context), s, q);
}
}  // namespace

JointVector table_home(const Table& t) noexcept {
  JointVector q;
  for (int j = 0; j < kArmJoints; ++j) q(j) = t.home_joints[j];  // bounded: kArmJoints
  return q;
}

JointMap ik_joint_map_of(const LatticeSpec& spec) noexcept {
  JointMap m;
  m.fn = &ik_joint_map;
  m.context = &spec;
  return m;
}

Heuristic table_heuristic(const Table& t) noexcept {
  Heuristic h;
  h.metric = t.metric;
  for (int k = 0; k < kLatticeDims; ++k) h.weights[static_cast<std::size_t>(k)] = t.weights[k];
  h.tie_tolerance = t.tie_tolerance;
  if (t.metric == Metric::kJoint) h.joints = ik_joint_map_of(t.spec);
  return h;
}

std::int32_t table_cell(const Table& t, const LatticeState& s) noexcept {
  const TableGoalRegion& g = t.goal;
  const std::int32_t yaw_count = t.spec.axis[kAxisYaw].count;
  if (yaw_count < 1) return -1;
  std::int32_t yaw_off = (static_cast<std::int32_t>(s.i[kAxisYaw]) - g.yaw_first) % yaw_count;
  if (yaw_off < 0) yaw_off += yaw_count;
  if (yaw_off >= g.yaw_length) return -1;
  const std::int32_t pitch = s.i[kAxisPitch], fa = s.i[kAxisFree];
  if (pitch < g.pitch_min || pitch > g.pitch_max || fa < g.free_min || fa > g.free_max) return -1;
  const std::int32_t rank = roll_mask_rank(g.roll_mask, s.i[kAxisRoll]);
  if (rank < 0) return -1;
  const std::int32_t n_pitch = g.pitch_max - g.pitch_min + 1;
  const std::int32_t n_roll = roll_mask_count(g.roll_mask);
  const std::int32_t n_free = g.free_max - g.free_min + 1;
  return ((yaw_off * n_pitch + (pitch - g.pitch_min)) * n_roll + rank) * n_free + (fa - g.free_min);
}

Status table_lookup(const Table& t, const LatticeState& s, std::uint32_t* region, bool* direct) noexcept {
  if (region == nullptr || !state_in_spec(t.spec, s)) return Status::kInvalidInput;
  const std::int32_t cell = table_cell(t, s);
  if (cell < 0) {
    // Outside the window: one of the extra goal states, or not covered.
    if (t.extra_count == 0 || t.extra_key == nullptr) return Status::kNotCovered;
    const std::uint64_t k = extra_order_key(s);
    const std::uint32_t i = lower_bound_key(t.extra_key, t.extra_count, k);
    if (i >= t.extra_count || t.extra_key[i] != k || t.extra_region[i] == kExtraNotCovered) return Status::kNotCovered;
    const std::uint16_t v = t.extra_region[i];
    *region = region_of_word(v);
    if (direct != nullptr) *direct = direct_of_word(v);
    return Status::kOk;
  }
  if (static_cast<std::uint32_t>(cell) >= t.cell_count) return Status::kNotCovered;
  const std::uint32_t code = position_code(t.spec, s);
  std::uint32_t lo = t.cell_begin[cell], hi = t.cell_begin[cell + 1];  // search [lo, hi)
  for (int step = 0; step < kTableMaxSearchSteps && lo < hi; ++step) {
    const std::uint32_t mid = lo + (hi - lo) / 2;
    const std::uint32_t c = t.position_code[mid];
    if (c == code) {
      const std::uint16_t v = t.state_region[mid];
      *region = region_of_word(v);
      if (direct != nullptr) *direct = direct_of_word(v);
      return Status::kOk;
    }
    if (c < code)
      lo = mid + 1;
    else
      hi = mid;
  }
  return Status::kNotCovered;
}

std::uint32_t table_extra_states(const Table& t, const LatticeState& s, std::uint32_t* first) noexcept {
  if (first == nullptr) return 0;
  *first = 0;
  if (t.extra_count == 0 || t.extra_key == nullptr || !state_in_spec(t.spec, s)) return 0;
  LatticeState lo = s;
  lo.i[kAxisRoll] = 0;
  lo.i[kAxisFree] = 0;
  const std::uint64_t prefix = extra_pose_prefix(extra_order_key(lo));
  const std::uint32_t i = lower_bound_key(t.extra_key, t.extra_count, extra_order_key(lo));
  std::uint32_t n = 0;
  for (; n < t.max_extra_per_pose && n < kMaxExtraPerPose && i + n < t.extra_count; ++n) {  // bounded: kMaxExtraPerPose
    if (extra_pose_prefix(t.extra_key[i + n]) != prefix) break;
  }
  *first = i;
  return n;
}

}  // namespace pavise
