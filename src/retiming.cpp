// Retiming from a moving state to a goal at rest (docs/trajectory.md, "Retiming from a moving state").
//
// One joint: displacement d = goal - q0, start velocity v0, limits vmax, a. Braking at once covers the signed
// displacement s = v0 |v0| / (2a); w = a (d - s) says how far the goal lies beyond that point. The final motion
// runs in the direction sigma = sign w (either sign when w = 0: both give the same profile); along it
// D = sigma d, u = sigma v0, and D >= u |u| / (2a).
// Every profile considered is: one phase at +-a from u to a cruise velocity c in [0, vmax] (when u < 0 it brakes
// and reverses in one go), a cruise at c, a deceleration at -a to rest. Its duration, with the cruise length
// fixed by the distance,
//   T(c) = (c - u)/a + vp^2 / (a c)    for c >= u,       vp^2 = a D + u^2/2 = |w| + max(u, 0)^2,
//   T(c) = u/a + |w| / (a c)           for 0 < c <= u,
// is continuous and strictly decreasing on (0, min(vp, vmax)], and grows without bound as c -> 0 (when w = 0 the
// limit c = 0 is "brake onto the goal, then stand still"). So the time optimum is c = min(vp, vmax), and every
// longer duration is met exactly by one smaller c: no joint has a blocked interval when the goal is at rest, and
// the synchronised duration is the largest of the joints' optima. For a given T >= the optimum, c solves
//   c^2 - (aT + u) c + vp^2 = 0  (smaller root)   when c >= u, i.e. unless u > 0 and a u T > vp^2;
//   c = |w| / (aT - u)                            otherwise.
// Only +, -, *, / and sqrt: every result is the same on every IEEE 754 target (no libm functions).
#include <cmath>
#include <pavise/retiming.hpp>
#include <pavise/robot.hpp>

namespace pavise {
namespace {

// Error-free transformations (Knuth's two-sum, Dekker's two-product): hi + lo is the exact sum or product. Exact
// under round-to-nearest without contraction, which the build guarantees (-ffp-contract=off, no fast-math).
struct Pair {
  double hi, lo;
};
Pair two_sum(double x, double y) noexcept {
  const double s = x + y;
  const double yy = s - x;
  return {s, (x - (s - yy)) + (y - yy)};
}
Pair split(double x) noexcept {
  const double c = 134217729.0 * x;  // 2^27 + 1
  const double hi = c - (c - x);
  return {hi, x - hi};
}
Pair two_product(double x, double y) noexcept {
  const double p = x * y;
  const Pair xs = split(x), ys = split(y);
  return {p, ((xs.hi * ys.hi - p) + xs.hi * ys.lo + xs.lo * ys.hi) + xs.lo * ys.lo};
}

// w = a d - v0 |v0| / 2 = a (d - s) with d = goal - q0: how far the goal lies beyond the braking point, times a.
// Near a goal at the braking point the two terms cancel, and the time to return a small overshoot grows like
// sqrt(|w|): a rounded w would cost up to ~1e-7 s there, so it is evaluated in double-double (relative error ~1e-16).
double beyond_braking_point(double q0, double goal, double v0, double a) noexcept {
  const Pair d = two_sum(goal, -q0);
  const Pair ad = two_product(a, d.hi);
  const Pair vv = two_product(v0, std::fabs(v0));
  const Pair m = two_sum(ad.hi, -0.5 * vv.hi);
  return m.hi + (m.lo + ((ad.lo + a * d.lo) - 0.5 * vv.lo));
}

// The normalised problem of one joint and its profile, before signs are restored.
struct Profile {
  double sigma;   // direction of the final motion, +-1
  double u;       // start velocity along sigma [rad/s]
  double w;       // |a d - v0 |v0| / 2| [rad^2/s^2]
  double vp2;     // a D + u^2 / 2 = w + max(u, 0)^2: squared peak velocity of the fastest triangle [rad^2/s^2]
  double cruise;  // cruise velocity c along sigma, in [0, vmax] [rad/s]
  double t1;      // duration of the first phase (u -> c) [s]
  double t2;      // duration of the cruise [s]
  double t3;      // duration of the final deceleration (c -> 0) [s]
};

Profile normalise(double q0, double goal, double v0, double a) noexcept {
  const double w = beyond_braking_point(q0, goal, v0, a);
  Profile p{};
  p.sigma = w >= 0.0 ? 1.0 : -1.0;
  p.u = p.sigma * v0;
  p.w = std::fabs(w);
  p.vp2 = p.u > 0.0 ? p.w + p.u * p.u : p.w;
  return p;
}

// The time-optimal profile of one joint.
Profile fastest(double q0, double goal, double v0, double vmax, double a) noexcept {
  Profile p = normalise(q0, goal, v0, a);
  const double u = p.u;
  if (p.vp2 <= vmax * vmax) {
    // Triangle: to the peak vp and straight back down. vp - u = w / (vp + u) when u > 0 (no cancellation).
    const double vp = std::sqrt(p.vp2);
    p.cruise = vp;
    p.t1 = u > 0.0 ? p.w / ((vp + u) * a) : (vp - u) / a;
    p.t2 = 0.0;
    p.t3 = vp / a;
  } else {
    // Trapezoid: accelerate to vmax, cruise over what the two ramps leave ((vp^2 - vmax^2) / a), decelerate.
    p.cruise = vmax;
    p.t1 = (vmax - u) / a;
    p.t2 = (p.vp2 - vmax * vmax) / (a * vmax);
    p.t3 = vmax / a;
  }
  return p;
}

double total(const Profile& p) noexcept { return p.t1 + p.t2 + p.t3; }

// The profile of one joint arriving exactly at T > its optimum `p`, with the largest acceleration and the cruise
// velocity lowered (Reflexxes Type II-style synchronisation).
Profile stretched(Profile p, double vmax, double a, double T) noexcept {
  const double u = p.u;
  double c = 0.0;
  if (u > 0.0 && a * u * T > p.vp2) {
    // Cruise slower than the start velocity: brake to c, cruise, brake to rest; c = (a D - u^2/2) / (a T - u).
    const double den = a * T - u;
    c = den > 0.0 ? p.w / den : 0.0;
    if (c > u) c = u;
  } else {
    // c^2 - (a T + u) c + vp^2 = 0, smaller root, in the form without cancellation.
    const double B = a * T + u;
    double disc = B * B - 4.0 * p.vp2;
    if (disc < 0.0) disc = 0.0;
    const double q = B + std::sqrt(disc);
    c = q > 0.0 ? 2.0 * p.vp2 / q : 0.0;
    const double lo = u > 0.0 ? u : 0.0;
    if (c < lo) c = lo;
  }
  if (c > vmax) c = vmax;
  p.cruise = c;
  p.t1 = std::fabs(c - u) / a;
  p.t3 = c / a;
  const double rest = T - p.t1 - p.t3;
  p.t2 = rest > 0.0 ? rest : 0.0;
  return p;
}

bool valid_limit(double x) noexcept { return x >= kMinRetimeLimit && x <= kMaxRetimeLimit; }  // false for NaN

bool valid_position(double q) noexcept { return std::fabs(q) <= robot::kMaxJointMagnitude; }  // false for NaN/Inf

Status check(const JointVector& q0, const JointVector& v0, const JointVector& goal,
             const JointLimits& limits) noexcept {
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    const double vmax = limits.max_velocity(j);
    if (!valid_limit(vmax) || !valid_limit(limits.max_acceleration(j))) return Status::kInvalidInput;
    if (!valid_position(q0(j)) || !valid_position(goal(j))) return Status::kInvalidInput;
    if (!(std::fabs(v0(j)) <= vmax)) return Status::kInvalidInput;
  }
  return Status::kOk;
}

// Per-joint optimal profiles, their durations and the largest; inputs already checked.
double optima(const JointVector& q0, const JointVector& v0, const JointVector& goal, const JointLimits& limits,
              std::array<Profile, kArmJoints>& best, JointVector& each) noexcept {
  double slowest = 0.0;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    Profile& p = best[static_cast<std::size_t>(j)];
    p = fastest(q0(j), goal(j), v0(j), limits.max_velocity(j), limits.max_acceleration(j));
    each(j) = total(p);
    if (each(j) > slowest) slowest = each(j);
  }
  return slowest;
}

void reset(RetimedTrajectory& out) noexcept {
  for (int j = 0; j < kArmJoints; ++j) {       // bounded: kArmJoints
    for (int k = 0; k < kRetimePhases; ++k) {  // bounded: kRetimePhases
      out.phases[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)] = RetimePhase{};
    }
  }
  out.goal.setZero();
  out.minimum_duration.setZero();
  out.lowest.setZero();
  out.highest.setZero();
  out.peak_speed.setZero();
  out.duration = 0.0;
  out.valid = false;
}

// Writes joint j's phases (signs restored) and its position range.
void emit(const Profile& p, int j, double q0, double v0, double goal, double a, double T,
          RetimedTrajectory& out) noexcept {
  std::array<RetimePhase, kRetimePhases>& ph = out.phases[static_cast<std::size_t>(j)];
  const double s = p.sigma, c = s * p.cruise;
  const double a1 = p.t1 > 0.0 ? (p.cruise >= p.u ? s * a : -s * a) : 0.0;
  const double a3 = p.t3 > 0.0 ? -s * a : 0.0;
  // Phase begins within [0, T] and ordered even where t1 + t2 rounds past T.
  const double b1 = p.t1 < T ? p.t1 : T;
  const double sum = p.t1 + p.t2;
  const double b2 = sum < b1 ? b1 : (sum < T ? sum : T);
  ph[0] = RetimePhase{0.0, q0, v0, a1};
  const double p1 = q0 + v0 * p.t1 + 0.5 * a1 * p.t1 * p.t1;
  ph[1] = RetimePhase{b1, p1, c, 0.0};
  const double p2 = p1 + c * (b2 - b1);
  ph[2] = RetimePhase{b2, p2, c, a3};
  // Position extremes: the ends of the phases, and the turning point where phase 0 reverses the motion.
  double lo = q0 < goal ? q0 : goal, hi = q0 < goal ? goal : q0;
  const double marks[2] = {p1, p2};
  for (double m : marks) {  // bounded: 2 marks
    if (m < lo) lo = m;
    if (m > hi) hi = m;
  }
  if (a1 != 0.0 && v0 * c < 0.0) {
    const double turn = q0 - v0 * v0 / (2.0 * a1);
    if (turn < lo) lo = turn;
    if (turn > hi) hi = turn;
  }
  out.lowest(j) = lo;
  out.highest(j) = hi;
  const double speed0 = std::fabs(v0);
  out.peak_speed(j) = speed0 > p.cruise ? speed0 : p.cruise;
}

}  // namespace

Status minimum_retime_duration(const JointVector& q0, const JointVector& v0, const JointVector& goal,
                               const JointLimits& limits, double* duration_ptr) noexcept {
  if (duration_ptr == nullptr) return Status::kInvalidInput;
  double& duration = *duration_ptr;
  duration = 0.0;
  const Status st = check(q0, v0, goal, limits);
  if (st != Status::kOk) return st;
  std::array<Profile, kArmJoints> best;
  JointVector each;
  duration = optima(q0, v0, goal, limits, best, each);
  return Status::kOk;
}

Status retime(const JointVector& q0, const JointVector& v0, const JointVector& goal, const JointLimits& limits,
              double minimum_duration, RetimedTrajectory* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  RetimedTrajectory& out = *out_ptr;
  if (check(q0, v0, goal, limits) != Status::kOk ||
      !(minimum_duration >= 0.0 && minimum_duration <= kMaxRetimeDuration)) {
    reset(out);
    return Status::kInvalidInput;
  }
  // Every field of `out` is written below.
  std::array<Profile, kArmJoints> best;
  const double slowest = optima(q0, v0, goal, limits, best, out.minimum_duration);
  const double T = minimum_duration > slowest ? minimum_duration : slowest;
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    const double a = limits.max_acceleration(j);
    // A joint whose optimum is the common duration keeps its optimal profile exactly (solving for c there would
    // meet the double root of the quadratic, where rounding is amplified).
    const Profile& opt = best[static_cast<std::size_t>(j)];
    const Profile p = out.minimum_duration(j) == T ? opt : stretched(opt, limits.max_velocity(j), a, T);
    emit(p, j, q0(j), v0(j), goal(j), a, T, out);
  }
  out.goal = goal;
  out.duration = T;
  out.valid = true;
  return Status::kOk;
}

Status retime(const JointVector& q0, const JointVector& v0, const JointVector& goal, const JointLimits& limits,
              RetimedTrajectory* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  RetimedTrajectory& out = *out_ptr;
  return retime(q0, v0, goal, limits, 0.0, &out);
}

Status sample(const RetimedTrajectory& tr, double t, TrajectorySample* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  TrajectorySample& out = *out_ptr;
  out.position.setZero();
  out.velocity.setZero();
  out.acceleration.setZero();
  if (!tr.valid || !std::isfinite(t) || t < 0.0) return Status::kInvalidInput;
  if (t >= tr.duration) {
    out.position = tr.goal;  // held at rest: exact, whatever rounding the phases accumulated
    return Status::kOk;
  }
  for (int j = 0; j < kArmJoints; ++j) {  // bounded: kArmJoints
    const std::array<RetimePhase, kRetimePhases>& ph = tr.phases[static_cast<std::size_t>(j)];
    int k = kRetimePhases - 1;
    while (k > 0 && t < ph[static_cast<std::size_t>(k)].begin) --k;  // bounded: kRetimePhases
    const RetimePhase& p = ph[static_cast<std::size_t>(k)];
    const double tau = t - p.begin;
    out.position(j) = p.position + p.velocity * tau + 0.5 * p.acceleration * tau * tau;
    out.velocity(j) = p.velocity + p.acceleration * tau;
    out.acceleration(j) = p.acceleration;
  }
  return Status::kOk;
}

}  // namespace pavise
