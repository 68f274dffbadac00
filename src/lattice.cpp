// The workspace lattice, its primitives, the heuristic, the goal region and the shared greedy successor.
#include <pavise/ctmp/lattice.hpp>
#include <pavise/portable_math.hpp>

#include "detail/fixed_order.hpp"

#include <cmath>

namespace pavise {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kMaxAbsInput = 1.0e3;          // [m] or [rad]: larger inputs to snap_* are kInvalidInput
constexpr double kOrthonormalTolerance = 1e-6;  // max |R^T R - I| entry accepted by snap_pose
constexpr double kGimbalCos = 1e-12;            // |cos pitch| below this: gimbal lock
constexpr std::int32_t kKeyPositionMax = 511;   // 10-bit field with bias 512
constexpr std::int32_t kMaxAngleCount = 64;     // 6-bit fields
constexpr std::int32_t kMaxFreeCount = 256;     // 8-bit field

bool finite(double v) noexcept { return std::isfinite(v); }

bool axis_ok(const LatticeAxis& a) noexcept {
  return finite(a.origin) && finite(a.res) && finite(a.last) && a.res > 0.0 && a.count >= 1;
}

// Shortest signed index difference a - b on an axis (wrapping axes: in (-count/2, count/2]).
std::int32_t index_delta(const LatticeAxis& axis, std::int32_t a, std::int32_t b) noexcept {
  std::int32_t d = a - b;
  if (axis.kind == AxisKind::kWrapping) {
    const std::int32_t n = axis.count;
    d = ((d % n) + n) % n;
    if (2 * d > n) d -= n;
  }
  return d;
}

// Index of a value on an axis; false when the value falls outside the axis range.
bool value_index(const LatticeAxis& axis, double v, std::int32_t* out) noexcept {
  const double lo = static_cast<double>(axis.min_index);
  const double hi = static_cast<double>(axis.min_index + axis.count);  // exclusive
  switch (axis.kind) {
    case AxisKind::kCell: {
      const double t = std::floor((v - axis.origin) / axis.res);
      if (!(t >= lo && t < hi)) return false;
      *out = static_cast<std::int32_t>(t);
      return true;
    }
    case AxisKind::kNodal: {
      const double t = std::floor((v - axis.origin) / axis.res + 0.5);
      if (!(t >= lo && t < hi)) return false;
      *out = static_cast<std::int32_t>(t);
      return true;
    }
    case AxisKind::kWrapping: {
      double a = v - kTwoPi * std::floor(v / kTwoPi);  // [0, 2 pi], 2 pi only by rounding
      double t = std::floor(a / axis.res + 0.5);
      if (t >= static_cast<double>(axis.count)) t -= static_cast<double>(axis.count);
      if (!(t >= 0.0 && t < static_cast<double>(axis.count))) return false;
      *out = static_cast<std::int32_t>(t);
      return true;
    }
  }
  return false;
}

Vec3 cell_position(const LatticeSpec& spec, const LatticeState& s) noexcept {
  return Vec3(axis_value(spec.axis[kAxisX], s.i[kAxisX]), axis_value(spec.axis[kAxisY], s.i[kAxisY]),
              axis_value(spec.axis[kAxisZ], s.i[kAxisZ]));
}

bool cap_contains_thunk(const void* context, const LatticeState& s) {
  return cap_goal_contains(*static_cast<const CapGoalRegion*>(context), s);
}

}  // namespace

LatticeSpec paper_lattice_spec() noexcept {
  LatticeSpec spec;
  const double deg = kPi / 180.0;
  auto cell = [](std::int32_t min_index, std::int32_t count) {
    LatticeAxis a;
    a.kind = AxisKind::kCell;
    a.origin = 0.0;
    a.res = 0.02;
    a.min_index = min_index;
    a.count = count;
    return a;
  };
  spec.axis[kAxisX] = cell(30, 20);   // [0.60, 1.00) m
  spec.axis[kAxisY] = cell(-35, 40);  // [-0.70, 0.10) m
  spec.axis[kAxisZ] = cell(5, 80);    // [0.10, 1.70) m
  LatticeAxis turn;
  turn.kind = AxisKind::kWrapping;
  turn.origin = 0.0;
  turn.res = kTwoPi / 36.0;
  turn.count = 36;
  spec.axis[kAxisRoll] = turn;
  spec.axis[kAxisYaw] = turn;
  LatticeAxis pitch;
  pitch.kind = AxisKind::kNodal;
  pitch.origin = -0.5 * kPi;
  pitch.last = 0.5 * kPi;
  pitch.res = 10.0 * deg;
  pitch.count = 19;
  spec.axis[kAxisPitch] = pitch;
  // Right upper-arm roll soft limits (pr2.md): span 4.4 rad, round(4.4 / 2.5 deg) = 101 steps.
  LatticeAxis fa;
  fa.kind = AxisKind::kNodal;
  fa.origin = -3.75;
  fa.last = 0.65;
  const double span = fa.last - fa.origin;
  const double steps = std::floor(span / (2.5 * deg) + 0.5);
  fa.res = span / steps;
  fa.count = static_cast<std::int32_t>(steps) + 1;
  spec.axis[kAxisFree] = fa;
  return spec;
}

Status validate_spec(const LatticeSpec& spec) noexcept {
  for (int k = 0; k < kLatticeDims; ++k) {
    if (!axis_ok(spec.axis[k])) return Status::kInvalidInput;
  }
  for (int k = kAxisX; k <= kAxisZ; ++k) {
    const LatticeAxis& a = spec.axis[k];
    if (a.kind != AxisKind::kCell) return Status::kInvalidInput;
    if (a.min_index < -kKeyPositionBias || a.min_index + a.count - 1 > kKeyPositionMax) return Status::kInvalidInput;
  }
  for (int k : {static_cast<int>(kAxisRoll), static_cast<int>(kAxisYaw)}) {
    const LatticeAxis& a = spec.axis[k];
    if (a.kind != AxisKind::kWrapping || a.min_index != 0 || a.count < 2 || a.count % 2 != 0 ||
        a.count > kMaxAngleCount || a.origin != 0.0 ||
        std::fabs(a.res * static_cast<double>(a.count) - kTwoPi) > 1e-9) {
      return Status::kInvalidInput;
    }
  }
  const LatticeAxis& p = spec.axis[kAxisPitch];
  if (p.kind != AxisKind::kNodal || p.min_index != 0 || p.count > kMaxAngleCount) return Status::kInvalidInput;
  const LatticeAxis& f = spec.axis[kAxisFree];
  if (f.kind != AxisKind::kNodal || f.min_index != 0 || f.count > kMaxFreeCount) return Status::kInvalidInput;
  for (int k : {static_cast<int>(kAxisPitch), static_cast<int>(kAxisFree)}) {
    const LatticeAxis& a = spec.axis[k];
    // `last` must be the value the step implies (up to rounding), or values would jump in the middle.
    const double implied = a.origin + a.res * static_cast<double>(a.count - 1);
    if (std::fabs(implied - a.last) > 1e-9 * (1.0 + std::fabs(a.last))) return Status::kInvalidInput;
  }
  return Status::kOk;
}

std::uint64_t LatticeState::key() const noexcept {
  auto field = [](std::int32_t v, std::uint32_t bits) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & ((1u << bits) - 1u));
  };
  std::uint64_t k = 0;
  k |= field(i[kAxisYaw], 6) << 50;
  k |= field(i[kAxisPitch], 6) << 44;
  k |= field(i[kAxisRoll], 6) << 38;
  k |= field(i[kAxisFree], 8) << 30;
  k |= field(i[kAxisX] + kKeyPositionBias, 10) << 20;
  k |= field(i[kAxisY] + kKeyPositionBias, 10) << 10;
  k |= field(i[kAxisZ] + kKeyPositionBias, 10);
  return k;
}

LatticeState LatticeState::from_key(std::uint64_t key) noexcept {
  auto field = [key](int shift, std::uint32_t bits) {
    return static_cast<std::int32_t>((key >> shift) & ((std::uint64_t{1} << bits) - 1u));
  };
  LatticeState s;
  s.i[kAxisYaw] = static_cast<std::int16_t>(field(50, 6));
  s.i[kAxisPitch] = static_cast<std::int16_t>(field(44, 6));
  s.i[kAxisRoll] = static_cast<std::int16_t>(field(38, 6));
  s.i[kAxisFree] = static_cast<std::int16_t>(field(30, 8));
  s.i[kAxisX] = static_cast<std::int16_t>(field(20, 10) - kKeyPositionBias);
  s.i[kAxisY] = static_cast<std::int16_t>(field(10, 10) - kKeyPositionBias);
  s.i[kAxisZ] = static_cast<std::int16_t>(field(0, 10) - kKeyPositionBias);
  return s;
}

bool state_in_spec(const LatticeSpec& spec, const LatticeState& s) noexcept {
  for (int k = 0; k < kLatticeDims; ++k) {
    const std::int32_t v = s.i[k];
    if (v < spec.axis[k].min_index || v >= spec.axis[k].min_index + spec.axis[k].count) return false;
  }
  return true;
}

double axis_value(const LatticeAxis& axis, std::int32_t i) noexcept {
  switch (axis.kind) {
    case AxisKind::kCell:
      return axis.origin + (static_cast<double>(i) + 0.5) * axis.res;
    case AxisKind::kNodal:
      // Count from the nearer end so that both ends are returned exactly.
      if (2 * i <= axis.count - 1) return axis.origin + static_cast<double>(i) * axis.res;
      return axis.last - static_cast<double>(axis.count - 1 - i) * axis.res;
    case AxisKind::kWrapping: {
      std::int32_t j = ((i % axis.count) + axis.count) % axis.count;
      if (2 * j > axis.count) j -= axis.count;
      return static_cast<double>(j) * axis.res;
    }
  }
  return 0.0;
}

Mat3 rotation_zyx(double roll, double pitch, double yaw) noexcept {
  double cr = 1.0, sr = 0.0, cp = 1.0, sp = 0.0, cy = 1.0, sy = 0.0;
  pm::sincos(roll, &sr, &cr);
  pm::sincos(pitch, &sp, &cp);
  pm::sincos(yaw, &sy, &cy);
  Mat3 r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

Status state_to_pose(const LatticeSpec& spec, const LatticeState& s, Pose* shield, double* free_angle) noexcept {
  if (shield == nullptr || free_angle == nullptr || !state_in_spec(spec, s)) return Status::kInvalidInput;
  shield->position = cell_position(spec, s);
  shield->rotation =
      rotation_zyx(axis_value(spec.axis[kAxisRoll], s.i[kAxisRoll]), axis_value(spec.axis[kAxisPitch], s.i[kAxisPitch]),
                   axis_value(spec.axis[kAxisYaw], s.i[kAxisYaw]));
  *free_angle = axis_value(spec.axis[kAxisFree], s.i[kAxisFree]);
  return Status::kOk;
}

Status snap_euler(const LatticeSpec& spec, const Vec3& position, double roll, double pitch, double yaw,
                  double free_angle, LatticeState* out) noexcept {
  if (out == nullptr || validate_spec(spec) != Status::kOk) return Status::kInvalidInput;
  const double values[kLatticeDims] = {position.x(), position.y(), position.z(), roll, pitch, yaw, free_angle};
  for (int k = 0; k < kLatticeDims; ++k) {
    if (!finite(values[k]) || std::fabs(values[k]) > kMaxAbsInput) return Status::kInvalidInput;
  }
  LatticeState s;
  for (int k = 0; k < kLatticeDims; ++k) {
    std::int32_t idx = 0;
    if (!value_index(spec.axis[k], values[k], &idx)) {
      return k == kAxisFree ? Status::kOutsideJointLimits : Status::kNotCovered;
    }
    s.i[k] = static_cast<std::int16_t>(idx);
  }
  *out = s;
  return Status::kOk;
}

Status snap_pose(const LatticeSpec& spec, const Pose& shield, double free_angle, LatticeState* out) noexcept {
  const Mat3& r = shield.rotation;
  if (!r.allFinite()) return Status::kInvalidInput;
  const Mat3 err = detail::transposed_mul(r, r) - Mat3::Identity();
  if (err.cwiseAbs().maxCoeff() > kOrthonormalTolerance || r.determinant() <= 0.0) return Status::kInvalidInput;
  const double cp = std::sqrt(r(0, 0) * r(0, 0) + r(1, 0) * r(1, 0));
  const double pitch = pm::atan2(-r(2, 0), cp);
  double roll = 0.0, yaw = 0.0;
  if (cp < kGimbalCos) {
    roll = pm::atan2(-r(1, 2), r(1, 1));
  } else {
    yaw = pm::atan2(r(1, 0), r(0, 0));
    roll = pm::atan2(r(2, 1), r(2, 2));
  }
  return snap_euler(spec, shield.position, roll, pitch, yaw, free_angle, out);
}

bool apply_primitive(const LatticeSpec& spec, const LatticeState& s, int primitive, LatticeState* out) noexcept {
  if (primitive < 0 || primitive >= kNumPrimitives || out == nullptr) return false;
  const int k = primitive / 2;
  const std::int32_t step = (primitive % 2 == 0) ? 1 : -1;
  const LatticeAxis& a = spec.axis[k];
  std::int32_t v = static_cast<std::int32_t>(s.i[k]) + step;
  if (a.kind == AxisKind::kWrapping) {
    v = ((v % a.count) + a.count) % a.count;
  } else if (v < a.min_index || v >= a.min_index + a.count) {
    return false;
  }
  *out = s;
  out->i[k] = static_cast<std::int16_t>(v);
  return true;
}

// ---- heuristic ------------------------------------------------------------------------------------------------

Heuristic joint_heuristic(const JointMap& joints) noexcept {
  Heuristic h;
  h.metric = Metric::kJoint;
  h.joints = joints;
  h.tie_tolerance = 1e-9;
  return h;
}

Status prepare_target(const LatticeSpec& spec, const Heuristic& h, const LatticeState& target, HeuristicTarget* out,
                      LatticeWork* work) noexcept {
  if (out == nullptr || validate_spec(spec) != Status::kOk || !state_in_spec(spec, target)) {
    return Status::kInvalidInput;
  }
  if (!finite(h.tie_tolerance) || h.tie_tolerance < 0.0) return Status::kInvalidInput;
  HeuristicTarget t;
  t.state = target;
  if (h.metric == Metric::kLattice) {
    for (int k = 0; k < kLatticeDims; ++k) {
      if (h.weights[k] < 1 || h.weights[k] > kMaxLatticeWeight) return Status::kInvalidInput;
    }
  } else if (h.metric == Metric::kJoint) {
    if (h.joints.fn == nullptr) return Status::kInvalidInput;
    if (work != nullptr) ++work->joint_calls;
    const Status st = h.joints.fn(h.joints.context, target, &t.q);
    if (st != Status::kOk) return st;
    if (!t.q.allFinite()) return Status::kInvalidInput;
  } else {
    return Status::kInvalidInput;
  }
  *out = t;
  return Status::kOk;
}

bool heuristic_to(const LatticeSpec& spec, const Heuristic& h, const HeuristicTarget& target, const LatticeState& s,
                  HValue* out, LatticeWork* work) noexcept {
  if (work != nullptr) ++work->heuristic_evals;
  if (h.metric == Metric::kLattice) {
    std::uint64_t sum = 0;
    for (int k = 0; k < kLatticeDims; ++k) {
      const std::int64_t d = index_delta(spec.axis[k], s.i[k], target.state.i[k]);
      const std::uint64_t wd = static_cast<std::uint64_t>(d < 0 ? -d : d) * h.weights[k];
      sum += wd * wd;
    }
    out->h2 = sum;
    out->h = std::sqrt(static_cast<double>(sum));
    return true;
  }
  if (h.joints.fn == nullptr) return false;
  JointVector q;
  if (work != nullptr) ++work->joint_calls;
  if (h.joints.fn(h.joints.context, s, &q) != Status::kOk || !q.allFinite()) return false;
  // Explicit left-to-right sum: no reassociation by vectorised reductions.
  double sum = 0.0;
  for (int j = 0; j < kArmJoints; ++j) {
    const double d = q[j] - target.q[j];
    sum += d * d;
  }
  out->h2 = 0;
  out->h = std::sqrt(sum);
  return true;
}

bool h_less(const Heuristic& h, const HValue& a, const HValue& b) noexcept {
  return h.metric == Metric::kLattice ? a.h2 < b.h2 : a.h < b.h;
}

Status greedy_next(const LatticeSpec& spec, const Heuristic& h, const GoalPredicate& goal,
                   const HeuristicTarget& target, const LatticeState& s, GreedyStep* out, LatticeWork* work) noexcept {
  if (out == nullptr || goal.contains == nullptr || !state_in_spec(spec, s)) return Status::kInvalidInput;
  std::array<HValue, kNumPrimitives> hv{};
  GreedyStep step;
  for (int p = 0; p < kNumPrimitives; ++p) {
    LatticeState t;
    if (!apply_primitive(spec, s, p, &t)) continue;
    if (work != nullptr) ++work->goal_tests;
    if (!goal.contains(goal.context, t)) continue;
    if (!heuristic_to(spec, h, target, t, &hv[p], work)) continue;
    step.candidates = static_cast<std::uint16_t>(step.candidates | (1u << p));
    if (step.primitive < 0 || h_less(h, hv[p], step.h)) {  // strict: the first minimum in primitive order wins
      step.primitive = static_cast<std::int8_t>(p);
      step.h = hv[p];
      step.next = t;
    }
  }
  if (step.primitive >= 0) {
    for (int p = 0; p < kNumPrimitives; ++p) {
      if (p == step.primitive || (step.candidates & (1u << p)) == 0) continue;
      if (hv[p].h - step.h.h < h.tie_tolerance) step.ties = static_cast<std::uint16_t>(step.ties | (1u << p));
    }
  }
  *out = step;
  return Status::kOk;
}

// ---- goal region ----------------------------------------------------------------------------------------------

GoalPredicate CapGoalRegion::predicate() const noexcept {
  GoalPredicate g;
  g.contains = &cap_contains_thunk;
  g.context = this;
  return g;
}

Status make_cap_goal_region(const LatticeSpec& spec, const CapGoalParams& params, CapGoalRegion* out) noexcept {
  if (out == nullptr || validate_spec(spec) != Status::kOk) return Status::kInvalidInput;
  const Status surface = validate_surface(params.surface);
  if (surface != Status::kOk) return surface;
  if (!finite(params.shell) || params.shell <= 0.0 || !finite(params.angle_margin) || params.angle_margin < 0.0 ||
      params.surface.half_angle + params.angle_margin >= kPi) {
    return Status::kInvalidInput;
  }
  const LatticeAxis& yaw = spec.axis[kAxisYaw];
  if (params.yaw_first < 0 || params.yaw_first >= yaw.count || params.yaw_length < 1 || params.yaw_length > yaw.count) {
    return Status::kInvalidInput;
  }
  const LatticeAxis& pitch = spec.axis[kAxisPitch];
  if (params.pitch_min < 0 || params.pitch_min > params.pitch_max || params.pitch_max >= pitch.count) {
    return Status::kInvalidInput;
  }
  const std::int32_t roll_count = spec.axis[kAxisRoll].count;
  const std::uint64_t roll_bits = roll_count >= 64 ? ~std::uint64_t{0} : ((std::uint64_t{1} << roll_count) - 1u);
  if (params.roll_mask == 0 || (params.roll_mask & ~roll_bits) != 0) return Status::kInvalidInput;
  const LatticeAxis& fa = spec.axis[kAxisFree];
  if (params.free_min < 0 || params.free_min > params.free_max || params.free_max >= fa.count) {
    return Status::kInvalidInput;
  }
  out->spec = spec;
  out->params = params;
  out->cos_limit = pm::cos(params.surface.half_angle + params.angle_margin);
  return Status::kOk;
}

bool cap_goal_contains(const CapGoalRegion& region, const LatticeState& s) noexcept {
  const LatticeSpec& spec = region.spec;
  const CapGoalParams& p = region.params;
  if (!state_in_spec(spec, s)) return false;
  const std::int32_t yaw_count = spec.axis[kAxisYaw].count;
  const std::int32_t yaw_off = ((s.i[kAxisYaw] - p.yaw_first) % yaw_count + yaw_count) % yaw_count;
  if (yaw_off >= p.yaw_length) return false;
  if (s.i[kAxisPitch] < p.pitch_min || s.i[kAxisPitch] > p.pitch_max) return false;
  if ((p.roll_mask & (std::uint64_t{1} << s.i[kAxisRoll])) == 0) return false;
  if (s.i[kAxisFree] < p.free_min || s.i[kAxisFree] > p.free_max) return false;
  const Vec3 c = cell_position(spec, s);
  if (p.right_half && !(c.y() < 0.0)) return false;
  const Vec3 d = c - p.surface.centre;
  const double n = detail::norm3(d);
  if (!(std::fabs(n - p.surface.radius) < p.shell)) return false;
  return detail::dot3(d, p.surface.axis) > n * region.cos_limit;
}

double cap_goal_margin(const CapGoalRegion& region, const LatticeState& s) noexcept {
  const Vec3 d = cell_position(region.spec, s) - region.params.surface.centre;
  const double n = detail::norm3(d);
  const double shell = std::fabs(region.params.shell - std::fabs(n - region.params.surface.radius));
  const double cone = std::fabs(detail::dot3(d, region.params.surface.axis) - n * region.cos_limit);
  return shell < cone ? shell : cone;
}

}  // namespace pavise
