// Retiming from a moving state: seeded random arm states checked against an independent reference.
//
// The reference decides, for one joint and a duration T, whether the goal can be reached at rest exactly at T,
// from the reachable set instead of from profile shapes: with v(0) = v0, v(T) = 0, |v| <= vmax and |v'| <= a,
// every admissible velocity lies between the envelopes
//   lower(t) = max(-vmax, v0 - a t, -a (T - t))   and   upper(t) = min(vmax, v0 + a t, a (T - t)),
// both envelopes are admissible themselves (when |v0| <= a T), and the admissible set is convex, so the reachable
// displacements are exactly [integral of lower, integral of upper]. The envelopes are piecewise linear with kinks
// only where two of their lines cross, so the trapezoid rule on those breakpoints integrates them exactly. The
// time optimum is then found by bisection on T (feasibility is monotone in T: a profile that arrives early can
// stand still at the goal). Nothing here shares code or algebra with src/retiming.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <pavise/retiming.hpp>
#include <pavise/robot.hpp>
#include <random>

#include "alloc_trap.hpp"
#include "cases.hpp"

namespace {

using pavise::JointLimits;
using pavise::JointVector;
using pavise::RetimedTrajectory;
using pavise::Status;
using pavise::TrajectorySample;

constexpr int kJ = pavise::kArmJoints;

// ---- independent reference --------------------------------------------------------------------------------------

// Near a goal at the braking point the displacement test below cancels catastrophically while the optimum there
// moves like the square root of the input's last bits, so those joints are decided in binary128 (software float:
// __float128 on x86-64, long double on aarch64 Linux; only + - * / and comparisons are needed).
#if defined(__x86_64__)
using Wide = __float128;
#else
using Wide = long double;
static_assert(std::numeric_limits<long double>::digits >= 113, "the wide reference needs binary128");
#endif

template <typename R>
R min3(R x, R y, R z) {
  const R m = x < y ? x : y;
  return m < z ? m : z;
}

// Integral over [0, T] of min(vmax, v0 + a t, a (T - t)): the largest displacement reachable at rest at T.
template <typename R>
R upper_envelope_integral(R T, R v0, R vmax, R a) {
  auto f = [&](R t) { return min3<R>(vmax, v0 + a * t, a * (T - t)); };
  std::array<R, 5> x{R(0), T, (vmax - v0) / a, T - vmax / a, (a * T - v0) / (R(2) * a)};
  std::size_t n = 2;
  for (std::size_t k = 2; k < 5; ++k) {
    if (x[k] > R(0) && x[k] < T) x[n++] = x[k];
  }
  for (std::size_t k = 1; k < n; ++k) {  // insertion sort of <= 5 breakpoints
    for (std::size_t m = k; m > 0 && x[m] < x[m - 1]; --m) std::swap(x[m], x[m - 1]);
  }
  R sum = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) sum += R(0.5) * (f(x[k]) + f(x[k + 1])) * (x[k + 1] - x[k]);
  return sum;
}

template <typename R>
bool feasible(R T, R d, R v0, R vmax, R a) {
  const R speed = v0 < R(0) ? -v0 : v0;
  if (!(T >= R(0)) || speed > a * T) return false;            // cannot even stop in time
  const R hi = upper_envelope_integral<R>(T, v0, vmax, a);    // integral of the upper envelope
  const R lo = -upper_envelope_integral<R>(T, -v0, vmax, a);  // the lower envelope, by symmetry v -> -v
  return lo <= d && d <= hi;
}

// Smallest feasible T, to ~1e-14 relative (doubling to bracket, then bisection).
template <typename R>
double minimum_of(R d, R v0, R vmax, R a) {
  if (feasible<R>(R(0), d, v0, vmax, a)) return 0.0;
  R lo = 0, hi = R(1e-3);
  for (int k = 0; k < 200 && !feasible<R>(hi, d, v0, vmax, a); ++k) {
    lo = hi;
    hi *= R(2);
  }
  for (int k = 0; k < 200 && hi - lo > R(1e-14) * (hi > R(1) ? hi : R(1)); ++k) {
    const R mid = R(0.5) * (lo + hi);
    (feasible<R>(mid, d, v0, vmax, a) ? hi : lo) = mid;
  }
  return static_cast<double>(hi);
}

// True when a d and v0 |v0| / 2 cancel to 1e-4 or worse: the displacement test needs more than double there.
bool near_braking_point(double q0, double goal, double v0, double a) {
  const double ad = a * (goal - q0), half = 0.5 * v0 * std::fabs(v0);
  return std::fabs(ad - half) <= 1e-4 * (std::fabs(ad) + std::fabs(half));
}

// The reference optimum of one joint.
double reference_minimum(double q0, double goal, double v0, double vmax, double a) {
  if (near_braking_point(q0, goal, v0, a)) {
    return minimum_of<Wide>(Wide(goal) - Wide(q0), Wide(v0), Wide(vmax), Wide(a));
  }
  return minimum_of<double>(goal - q0, v0, vmax, a);
}

// The reference feasibility of one joint at T.
bool reference_feasible(double T, double q0, double goal, double v0, double vmax, double a) {
  if (near_braking_point(q0, goal, v0, a)) {
    return feasible<Wide>(Wide(T), Wide(goal) - Wide(q0), Wide(v0), Wide(vmax), Wide(a));
  }
  return feasible<double>(T, goal - q0, v0, vmax, a);
}

// ---- random states ---------------------------------------------------------------------------------------------

JointLimits moveit_limits() {
  JointLimits l;
  l.max_velocity = pavise::robot::moveit_max_velocity();
  l.max_acceleration = pavise::robot::moveit_max_acceleration();
  return l;
}

struct State {
  JointVector q0, v0, goal;
  JointLimits limits;
};

// Per joint one of: a random move, a small move, zero distance, the goal exactly at (or a hair beyond or short
// of) the braking point, before it (overshoot and return) or behind the start (brake and reverse); the velocity at
// +-vmax, 0 or anywhere between; limits from the PR2 or random over two decades. `braking_share` is the share of
// joints whose goal is at or a hair from the braking point.
State random_state(std::mt19937_64& rng, double braking_share = 0.06) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * U(rng); };
  State s;
  s.limits = moveit_limits();
  if (U(rng) < 0.5) {
    for (int j = 0; j < kJ; ++j) {
      s.limits.max_velocity(j) = std::exp(uni(std::log(0.05), std::log(10.0)));
      s.limits.max_acceleration(j) = std::exp(uni(std::log(0.05), std::log(20.0)));
    }
  }
  const double b = braking_share;
  const double cumulative[] = {b / 2, b, b + 0.2, b + 0.27, b + 0.35, b + 0.43, 1.0};
  for (int j = 0; j < kJ; ++j) {
    const double vmax = s.limits.max_velocity(j), a = s.limits.max_acceleration(j);
    s.q0(j) = uni(-3.0, 3.0);
    const double pv = U(rng);
    s.v0(j) = pv < 0.1 ? vmax : pv < 0.2 ? -vmax : pv < 0.3 ? 0.0 : uni(-vmax, vmax);
    const double brake = s.v0(j) * std::fabs(s.v0(j)) / (2.0 * a);
    const double pd = U(rng);
    int kind = 0;
    while (pd >= cumulative[kind]) ++kind;
    auto displacement = [&]() {
      if (kind == 0) return brake;                             // brake exactly onto the goal
      if (kind == 1) return brake * (1.0 + uni(-1e-9, 1e-9));  // a hair beyond / short of it
      if (kind == 2) return uni(-0.05, 0.05);                  // a small move
      if (kind == 3) return 0.0;                               // none
      if (kind == 4) return brake * uni(0.0, 1.0);             // too close: overshoot and return
      if (kind == 5) return -brake * uni(0.0, 2.0);            // behind: brake, reverse
      return uni(-4.0, 4.0);                                   // a random move
    };
    double d = displacement();
    if (std::fabs(d) > 50.0) d = uni(-4.0, 4.0);  // slow braking at high speed: keep goals within reason
    s.goal(j) = s.q0(j) + d;
  }
  return s;
}

// ---- checks ----------------------------------------------------------------------------------------------------

Status do_retime(const State& s, double min_duration, RetimedTrajectory& tr) {
  pavise_test::NoHeapScope no_heap;
  return pavise::retime(s.q0, s.v0, s.goal, s.limits, min_duration, &tr);
}

Status do_sample(const RetimedTrajectory& tr, double t, TrajectorySample& out) {
  pavise_test::NoHeapScope no_heap;
  return pavise::sample(tr, t, &out);
}

// Scale of the rounding error in positions of one joint [rad].
double position_tolerance(const State& s, int j, double T) {
  const double scale =
      std::fabs(s.q0(j)) + std::fabs(s.goal(j)) + s.limits.max_velocity(j) * T + s.limits.max_acceleration(j) * T * T;
  return 1e-13 * scale + 1e-300;
}

// Every property of one retimed trajectory; returns false after the first failure (reported with the state).
bool check_trajectory(const State& s, const RetimedTrajectory& tr, double expected_duration, int samples) {
  const double T = tr.duration;
  if (!tr.valid || !(T == expected_duration) || !std::isfinite(T)) {
    ADD_FAILURE() << "duration " << T << " expected " << expected_duration;
    return false;
  }
  for (int j = 0; j < kJ; ++j) {
    const double vmax = s.limits.max_velocity(j), amax = s.limits.max_acceleration(j);
    const double vtol = 1e-12 * vmax, ptol = position_tolerance(s, j, T);
    const auto& ph = tr.phases[static_cast<std::size_t>(j)];
    // Analytic check of each phase: begins ordered, |a| <= amax, |v| <= vmax at both ends (v is linear in a
    // phase), position and velocity continuous into the next phase, the last one ending at the goal at rest.
    if (ph[0].begin != 0.0 || ph[0].position != s.q0(j) || ph[0].velocity != s.v0(j)) {
      ADD_FAILURE() << "joint " << j << ": first phase does not start at the start state";
      return false;
    }
    for (int k = 0; k < pavise::kRetimePhases; ++k) {
      const auto& p = ph[static_cast<std::size_t>(k)];
      const double end = k + 1 < pavise::kRetimePhases ? ph[static_cast<std::size_t>(k + 1)].begin : T;
      const double len = end - p.begin;
      const double p_end = p.position + p.velocity * len + 0.5 * p.acceleration * len * len;
      const double v_end = p.velocity + p.acceleration * len;
      const double want_p = k + 1 < pavise::kRetimePhases ? ph[static_cast<std::size_t>(k + 1)].position : s.goal(j);
      const double want_v = k + 1 < pavise::kRetimePhases ? ph[static_cast<std::size_t>(k + 1)].velocity : 0.0;
      const bool ok = len >= 0.0 && std::fabs(p.acceleration) <= amax && std::fabs(p.velocity) <= vmax + vtol &&
                      std::fabs(v_end) <= vmax + vtol && std::fabs(p_end - want_p) <= ptol &&
                      std::fabs(v_end - want_v) <= vtol + amax * 1e-13 * T && p.position >= tr.lowest(j) - ptol &&
                      p.position <= tr.highest(j) + ptol && std::fabs(p.velocity) <= tr.peak_speed(j) + vtol;
      if (!ok) {
        ADD_FAILURE() << "joint " << j << " phase " << k << ": len " << len << " a " << p.acceleration << " v "
                      << p.velocity << " -> " << v_end << " (want " << want_v << ") p_end - want " << p_end - want_p
                      << " tol " << ptol;
        return false;
      }
    }
    // All joints arrive together: the final deceleration ends exactly at T (a joint still cruising at c stops
    // |c| / a after the last phase begins), so no joint has arrived early and waits.
    const double c = ph[2].velocity;
    if (std::fabs((T - ph[2].begin) - std::fabs(c) / amax) > 1e-12 * (1.0 + T)) {
      ADD_FAILURE() << "joint " << j << " does not end its deceleration at the common duration";
      return false;
    }
    if (tr.peak_speed(j) > vmax) {
      ADD_FAILURE() << "joint " << j << " peak speed beyond the limit";
      return false;
    }
  }
  // Start state exactly, goal at rest exactly, also beyond the end.
  TrajectorySample a, b;
  if (do_sample(tr, 0.0, a) != Status::kOk || (a.position.array() != s.q0.array()).any() ||
      (a.velocity.array() != s.v0.array()).any()) {
    ADD_FAILURE() << "start state not reproduced";
    return false;
  }
  for (double t : {T, T * 1.5 + 1.0}) {
    if (do_sample(tr, t, b) != Status::kOk || (b.position.array() != s.goal.array()).any() || !b.velocity.isZero(0.0) ||
        !b.acceleration.isZero(0.0)) {
      ADD_FAILURE() << "goal not held at rest at t = " << t;
      return false;
    }
  }
  // Dense sampling: reported velocity and acceleration within the limits; the mean velocity over each step (from
  // positions alone) within the velocity limit and equal to the mean of the reported velocities up to the
  // acceleration changes inside the step; the mean acceleration (from velocities) within the limit; positions
  // within the reported range.
  if (T <= 0.0) return true;
  const double h = T / samples;
  for (int i = 1; i <= samples; ++i) {
    const double t = i == samples ? T : i * h;
    if (do_sample(tr, t, b) != Status::kOk || !b.position.allFinite() || !b.velocity.allFinite()) {
      ADD_FAILURE() << "sample failed at t = " << t;
      return false;
    }
    const double dt = t - (i - 1) * h;
    for (int j = 0; j < kJ; ++j) {
      const double vmax = s.limits.max_velocity(j), amax = s.limits.max_acceleration(j);
      const double ptol = position_tolerance(s, j, T);
      const double mean_v = (b.position(j) - a.position(j)) / dt;
      const double mean_a = (b.velocity(j) - a.velocity(j)) / dt;
      const bool ok = std::fabs(b.velocity(j)) <= vmax * (1.0 + 1e-12) && std::fabs(b.acceleration(j)) <= amax &&
                      std::fabs(mean_v) <= vmax * (1.0 + 1e-9) + 2.0 * ptol / dt &&
                      std::fabs(mean_v - 0.5 * (a.velocity(j) + b.velocity(j))) <= amax * dt + 2.0 * ptol / dt &&
                      std::fabs(mean_a) <= amax * (1.0 + 1e-9) + 1e-12 * vmax / dt &&
                      b.position(j) >= tr.lowest(j) - ptol && b.position(j) <= tr.highest(j) + ptol &&
                      std::fabs(b.velocity(j)) <= tr.peak_speed(j) * (1.0 + 1e-12) + 1e-300;
      if (!ok) {
        ADD_FAILURE() << "joint " << j << " t " << t << " of " << T << ": v " << b.velocity(j) << " mean v " << mean_v
                      << " mean a " << mean_a << " p " << b.position(j) << " in [" << tr.lowest(j) << ", "
                      << tr.highest(j) << "]";
        return false;
      }
    }
    a = b;
  }
  return true;
}

std::string describe(const State& s) {
  std::string out;
  char buf[160];
  for (int j = 0; j < kJ; ++j) {
    std::snprintf(buf, sizeof buf, "\n  j%d q0 %.17g v0 %.17g goal %.17g vmax %.17g a %.17g", j, s.q0(j), s.v0(j),
                  s.goal(j), s.limits.max_velocity(j), s.limits.max_acceleration(j));
    out += buf;
  }
  return out;
}

// ---- tests -----------------------------------------------------------------------------------------------------

// >= 100,000 random states: every property of the time-optimal synchronised trajectory, and each joint's optimum
// within 1e-9 s of the reference's. Feasibility is monotone in T, so "the reference finds T + 1e-9 feasible and
// T - 1e-9 infeasible" is exactly "the reference optimum lies within 1e-9 s of T"; the first states also run the
// reference's bisection, to report the largest difference.
TEST(Retiming, RandomStatesMeetLimitsStartGoalAndReference) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x5245544Du);
  const std::size_t n = pavise_test::cases(100000);
  const std::size_t bisected = std::min<std::size_t>(n, 1000);
  static RetimedTrajectory tr;
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const State s = random_state(rng);
    ASSERT_EQ(do_retime(s, 0.0, tr), Status::kOk) << describe(s);
    double slowest = 0.0;
    for (int j = 0; j < kJ; ++j) slowest = std::max(slowest, tr.minimum_duration(j));
    ASSERT_TRUE(check_trajectory(s, tr, slowest, 16)) << "case " << i << describe(s);
    for (int j = 0; j < kJ; ++j) {
      const double q0 = s.q0(j), goal = s.goal(j), v0 = s.v0(j), vmax = s.limits.max_velocity(j);
      const double a = s.limits.max_acceleration(j), T = tr.minimum_duration(j);
      ASSERT_TRUE(reference_feasible(T + 1e-9, q0, goal, v0, vmax, a))
          << "case " << i << " joint " << j << ": the optimum " << T << " is more than 1e-9 s short" << describe(s);
      ASSERT_FALSE(reference_feasible(T - 1e-9, q0, goal, v0, vmax, a))
          << "case " << i << " joint " << j << ": the optimum " << T << " is more than 1e-9 s long" << describe(s);
      if (i < bisected) worst = std::max(worst, std::fabs(T - reference_minimum(q0, goal, v0, vmax, a)));
    }
    double only = -1.0;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::minimum_retime_duration(s.q0, s.v0, s.goal, s.limits, &only), Status::kOk);
    }
    ASSERT_EQ(only, tr.duration);
  }
  ASSERT_LE(worst, 1e-9);
  std::printf("  %zu states; on the first %zu, largest |optimum - bisected reference| %.3g s\n", n, bisected, worst);
}

// Every joint's goal at its braking point or within 1e-9 of it (relative), where the optimum depends on the last
// bits of the input: the time to return a tiny overshoot e is 2 sqrt(e / a). Same checks as above.
TEST(Retiming, GoalsAtTheBrakingPointMatchTheReference) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x4252414Bu);
  const std::size_t n = pavise_test::cases(3000);
  static RetimedTrajectory tr;
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const State s = random_state(rng, 1.0);
    ASSERT_EQ(do_retime(s, 0.0, tr), Status::kOk) << describe(s);
    ASSERT_TRUE(check_trajectory(s, tr, tr.duration, 16)) << "case " << i << describe(s);
    for (int j = 0; j < kJ; ++j) {
      const double q0 = s.q0(j), goal = s.goal(j), v0 = s.v0(j), vmax = s.limits.max_velocity(j);
      const double a = s.limits.max_acceleration(j), T = tr.minimum_duration(j);
      ASSERT_TRUE(reference_feasible(T + 1e-9, q0, goal, v0, vmax, a)) << "case " << i << " joint " << j << describe(s);
      ASSERT_FALSE(reference_feasible(T - 1e-9, q0, goal, v0, vmax, a))
          << "case " << i << " joint " << j << describe(s);
      if (i < 300) worst = std::max(worst, std::fabs(T - reference_minimum(q0, goal, v0, vmax, a)));
    }
  }
  ASSERT_LE(worst, 1e-9);
  std::printf("  %zu states; on the first 300, largest |optimum - bisected reference| %.3g s\n", n, worst);
}

// The chosen common duration is feasible for every joint (reference) and no smaller one is: the slowest joint
// cannot arrive 1e-9 s earlier. Every longer duration is feasible for every joint too (no blocked intervals for a
// goal at rest), and retime() meets requested later durations exactly.
TEST(Retiming, SynchronisedDurationIsTheSmallestFeasibleAndLaterOnesAreMet) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x53594E43u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::size_t n = pavise_test::cases(10000);
  static RetimedTrajectory tr;
  for (std::size_t i = 0; i < n; ++i) {
    const State s = random_state(rng);
    ASSERT_EQ(do_retime(s, 0.0, tr), Status::kOk);
    const double T = tr.duration;
    int slowest = 0;
    for (int j = 0; j < kJ; ++j) {
      const double q0 = s.q0(j), goal = s.goal(j), v0 = s.v0(j), vmax = s.limits.max_velocity(j);
      const double a = s.limits.max_acceleration(j);
      ASSERT_TRUE(reference_feasible(T + 1e-9, q0, goal, v0, vmax, a)) << "case " << i << " joint " << j << describe(s);
      if (tr.minimum_duration(j) > tr.minimum_duration(slowest)) slowest = j;
      // No blocked interval: feasible at random later durations as well (up to 4x, and far out).
      for (double later : {T + U(rng) * 3.0 * (T + 0.1), T + 100.0}) {
        ASSERT_TRUE(reference_feasible(later, q0, goal, v0, vmax, a)) << "blocked at " << later << describe(s);
      }
    }
    const int js = slowest;
    if (T > 2e-9) {
      ASSERT_FALSE(reference_feasible(T - 1e-9, s.q0(js), s.goal(js), s.v0(js), s.limits.max_velocity(js),
                                      s.limits.max_acceleration(js)))
          << "case " << i << ": a smaller common duration is feasible" << describe(s);
    }
    // A requested later arrival is met exactly; an earlier request gives the optimum.
    const double later = T + U(rng) * 3.0 * (T + 0.1);
    ASSERT_EQ(do_retime(s, later, tr), Status::kOk);
    ASSERT_TRUE(check_trajectory(s, tr, later, 24)) << "case " << i << " stretched to " << later << describe(s);
    ASSERT_EQ(do_retime(s, T * U(rng), tr), Status::kOk);
    ASSERT_TRUE(check_trajectory(s, tr, T, 8)) << "case " << i << describe(s);
  }
}

// Hand-made one-joint situations where the naive "accelerate toward the goal" profile is wrong, stretched over
// a range of durations: moving away, arriving too fast (overshoot and return), braking exactly onto the goal.
TEST(Retiming, OvershootReverseAndExactBrakingCases) {
  struct Case {
    double q0, v0, goal;
  };
  // vmax 1, a 1 on every joint: braking from 1 rad/s takes 0.5 rad.
  const Case cases[] = {
      {0.0, 1.0, 0.5},   // exactly the braking distance: T = 1 s, one phase
      {0.0, 1.0, 0.2},   // too close: brake past it to 0.5, return 0.3 rad (T = 1 + 2 sqrt(0.3))
      {0.0, 1.0, -1.0},  // goal behind: brake to 0.5, return 1.5 rad
      {0.0, -0.5, 2.0},  // moving away: reverse in one phase
      {0.0, 1.0, 10.0},  // cruise at the limit
      {0.0, 0.0, 0.0},   // nothing to do
  };
  // Worked by hand: brake 1 s; brake 1 s, return 0.3 rad as a triangle; brake 1 s, then 1.5 rad as a trapezoid
  // (1 + 1 + 0.5 s); reverse 1.5 s, cruise 1.125 s, stop 1 s; cruise 9.5 s at the limit, stop 1 s; nothing.
  const double expected[] = {1.0, 1.0 + 2.0 * std::sqrt(0.3), 3.5, 3.625, 10.5, 0.0};
  JointLimits l;
  l.max_velocity.setOnes();
  l.max_acceleration.setOnes();
  static RetimedTrajectory tr;
  for (std::size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    State s;
    s.limits = l;
    s.q0.setConstant(cases[c].q0);
    s.v0.setConstant(cases[c].v0);
    s.goal.setConstant(cases[c].goal);
    const double ref = reference_minimum(cases[c].q0, cases[c].goal, cases[c].v0, 1.0, 1.0);
    for (double extra : {0.0, 0.01, 0.5, 3.0, 50.0}) {
      ASSERT_EQ(do_retime(s, extra == 0.0 ? 0.0 : ref + extra, tr), Status::kOk);
      const double want = extra == 0.0 ? tr.minimum_duration(0) : ref + extra;
      ASSERT_TRUE(check_trajectory(s, tr, want, 400)) << "case " << c << " extra " << extra;
    }
    ASSERT_NEAR(tr.minimum_duration(0), ref, 1e-9) << "case " << c;
    EXPECT_NEAR(tr.minimum_duration(0), expected[c], 1e-12) << "case " << c;
  }
  // Moving away at 0.5 from 0 to 2: turns at -0.125 and cruises at the limit (sqrt(a D + u^2 / 2) > vmax).
  State s;
  s.limits = l;
  s.q0.setZero();
  s.v0.setConstant(-0.5);
  s.goal.setConstant(2.0);
  ASSERT_EQ(do_retime(s, 0.0, tr), Status::kOk);
  EXPECT_NEAR(tr.duration, 3.625, 1e-12);
  EXPECT_NEAR(tr.lowest(0), -0.125, 1e-12);  // the turning point
  EXPECT_EQ(tr.highest(0), 2.0);
}

// Continuous joints are not wrapped: the goal is taken literally.
TEST(Retiming, ContinuousJointGoalIsTakenLiterally) {
  State s;
  s.limits = moveit_limits();
  s.q0.setZero();
  s.v0.setZero();
  s.goal.setZero();
  ASSERT_TRUE(pavise::robot::is_continuous(4));
  s.q0(4) = 3.0;
  s.goal(4) = -3.0;  // 0.28 rad the short way, 6 rad as given
  static RetimedTrajectory tr;
  ASSERT_EQ(do_retime(s, 0.0, tr), Status::kOk);
  EXPECT_EQ(tr.lowest(4), -3.0);
  EXPECT_EQ(tr.highest(4), 3.0);
  EXPECT_NEAR(tr.minimum_duration(4), reference_minimum(3.0, -3.0, 0.0, 1.5, 5.0), 1e-9);
}

// Any finite input inside the contract gives finite output, at the edges of every range.
TEST(Retiming, ExtremeFiniteInputsNeverGiveNaN) {
  const double limits[] = {pavise::kMinRetimeLimit, 0.05, 1.0, 30.0, pavise::kMaxRetimeLimit};
  const double positions[] = {
      0.0, 1e-300, -1e-300, 1.0, -999.999, pavise::robot::kMaxJointMagnitude, -pavise::robot::kMaxJointMagnitude};
  const double speeds[] = {0.0, 1.0, -1.0, 1.0 - 1e-16, 1e-300, 0.5};  // times vmax
  const double durations[] = {0.0, 1e-300, 1.0, pavise::kMaxRetimeDuration};
  static RetimedTrajectory tr;
  std::size_t count = 0;
  for (double vmax : limits) {
    for (double a : limits) {
      for (double q0 : positions) {
        for (double goal : positions) {
          for (double sp : speeds) {
            State s;
            s.limits.max_velocity.setConstant(vmax);
            s.limits.max_acceleration.setConstant(a);
            s.q0.setConstant(q0);
            s.goal.setConstant(goal);
            s.v0.setConstant(sp * vmax);
            s.v0(1) = -sp * vmax;
            s.goal(2) = q0;  // zero distance on one joint
            for (double md : durations) {
              ASSERT_EQ(do_retime(s, md, tr), Status::kOk);
              ASSERT_TRUE(std::isfinite(tr.duration));
              ASSERT_TRUE(tr.lowest.allFinite() && tr.highest.allFinite() && tr.peak_speed.allFinite());
              for (const auto& joint : tr.phases) {
                for (const auto& p : joint) {
                  ASSERT_TRUE(std::isfinite(p.begin) && std::isfinite(p.position) && std::isfinite(p.velocity) &&
                              std::isfinite(p.acceleration));
                }
              }
              TrajectorySample out;
              for (double f : {0.0, 0.25, 0.5, 0.999, 1.0, 2.0}) {
                ASSERT_EQ(do_sample(tr, f * tr.duration, out), Status::kOk);
                ASSERT_TRUE(out.position.allFinite() && out.velocity.allFinite() && out.acceleration.allFinite());
                ASSERT_TRUE((out.velocity.cwiseAbs().array() <= s.limits.max_velocity.array() * (1.0 + 1e-12)).all());
              }
              ++count;
            }
          }
        }
      }
    }
  }
  // Realistic magnitudes at the edges also pass every property check.
  std::mt19937_64 rng(pavise_test::seed() ^ 0x45444745u);
  for (int i = 0; i < 2000; ++i) {
    State s = random_state(rng);
    for (int j = 0; j < kJ; ++j) {
      if (rng() % 3 == 0) s.v0(j) = (rng() % 2 ? 1.0 : -1.0) * s.limits.max_velocity(j);
      if (rng() % 5 == 0) s.goal(j) = s.q0(j) + (rng() % 2 ? 1e-12 : -1e-15);
    }
    ASSERT_EQ(do_retime(s, 0.0, tr), Status::kOk);
    ASSERT_TRUE(check_trajectory(s, tr, tr.duration, 32)) << describe(s);
  }
  EXPECT_GT(count, 0u);
}

TEST(Retiming, BadInputGetsAStatus) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  State ok;
  ok.limits = moveit_limits();
  ok.q0.setConstant(0.1);
  ok.v0.setConstant(0.2);
  ok.goal.setConstant(0.7);
  static RetimedTrajectory tr;
  ASSERT_EQ(do_retime(ok, 0.0, tr), Status::kOk);
  for (int j = 0; j < kJ; ++j) {
    for (double bad : {nan, inf, -inf, 1000.0000000001, -1e300}) {
      for (int field = 0; field < 2; ++field) {
        State s = ok;
        (field == 0 ? s.q0 : s.goal)(j) = bad;
        EXPECT_EQ(do_retime(s, 0.0, tr), Status::kInvalidInput) << "field " << field << " joint " << j;
        EXPECT_FALSE(tr.valid);
        double d = -1.0;
        EXPECT_EQ(pavise::minimum_retime_duration(s.q0, s.v0, s.goal, s.limits, &d), Status::kInvalidInput);
        EXPECT_EQ(d, 0.0);
      }
    }
    for (double bad : {nan, inf, -inf, std::nextafter(ok.limits.max_velocity(j), inf),
                       -std::nextafter(ok.limits.max_velocity(j), inf)}) {
      State s = ok;
      s.v0(j) = bad;
      EXPECT_EQ(do_retime(s, 0.0, tr), Status::kInvalidInput) << "velocity joint " << j;
    }
    for (double bad : {nan, inf, 0.0, -1.0, std::nextafter(pavise::kMinRetimeLimit, 0.0),
                       std::nextafter(pavise::kMaxRetimeLimit, inf)}) {
      State s = ok;
      s.limits.max_velocity(j) = bad;
      EXPECT_EQ(do_retime(s, 0.0, tr), Status::kInvalidInput) << "vmax joint " << j;
      s = ok;
      s.limits.max_acceleration(j) = bad;
      EXPECT_EQ(do_retime(s, 0.0, tr), Status::kInvalidInput) << "amax joint " << j;
    }
  }
  for (double bad : {nan, inf, -1e-300, -1.0, std::nextafter(pavise::kMaxRetimeDuration, inf)}) {
    EXPECT_EQ(do_retime(ok, bad, tr), Status::kInvalidInput);
  }
  // At the velocity limit exactly is allowed.
  State edge = ok;
  edge.v0 = -ok.limits.max_velocity;
  EXPECT_EQ(do_retime(edge, 0.0, tr), Status::kOk);
  // Sampling: bad times and an invalid trajectory.
  TrajectorySample out;
  for (double t : {nan, -inf, inf, -1e-300}) EXPECT_EQ(do_sample(tr, t, out), Status::kInvalidInput) << t;
  EXPECT_TRUE(out.position.isZero(0.0));
  static RetimedTrajectory empty;
  EXPECT_EQ(do_sample(empty, 0.0, out), Status::kInvalidInput);
  EXPECT_EQ(do_retime(ok, nan, tr), Status::kInvalidInput);
  EXPECT_EQ(do_sample(tr, 0.0, out), Status::kInvalidInput);  // a failed retime leaves an invalid trajectory
}

}  // namespace
