// Robust real-root solver for degree <= 4. Stages (docs/landing.md explains the why of each):
//   1. validate, drop zero leading coefficients, deflate exact zero roots;
//   2. split the polynomial where its roots' magnitudes jump by 2^64 or more (Newton polygon, decouple), then scale
//      each part's variable and coefficients by powers of two (exact) so that its largest root is O(1) and the
//      leading coefficient lies in [1, 2);
//   3. quartic, fast path (quartic_fast, the common case): the largest root of Ferrari's resolvent cubic -> one
//      factorisation into two real quadratics, checked by its residual; the real roots of both factors sorted by a
//      sorting network and polished by one Newton step each. Declined (-> full path) when the residual stays
//      above 1e-12, a factor is nearly a double root, or two real roots lie within 2 %;
//      quartic, full path: the best of a few algebraically equivalent factorisations over the resolvent roots,
//      refined by Newton on the four coefficient equations; if even that stays inaccurate (clusters), the real
//      roots come from the critical points instead (monotone stretches of p, bracketed);
//      cubic: analytic roots; quadratic: directly;
//   4. cancellation-free quadratic formula; a near-real complex pair is tested for being a double real root at
//      the nearby stationary point of p;
//   5. Newton polish of each simple root on the scaled polynomial (= the original up to exact powers of two);
//   6. unscale, sort.
#include <pavise/quartic.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace pavise {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

//! Newton steps on the largest root of the resolvent cubic (the analytic value is already close).
constexpr int kMaxResolventNewton = 3;
//! Relative residual of the four factorisation equations at which no further resolvent root is tried.
constexpr double kGoodFactorError = 1.0e-8;
//! Backward error [relative] two roots split off a near-double factor must reach after polishing to be kept.
constexpr double kSplitRootBackwardTolerance = 64.0 * kEps;
//! Newton steps on the factorisation (alpha1, beta1, alpha2, beta2); quadratic convergence needs 1-3.
constexpr int kMaxFactorRefinements = 6;
//! Newton steps of the final polish on the scaled polynomial.
constexpr int kMaxPolishIterations = 4;
//! Factorisation residual (factor_error) above which the factors are not used at all (roots_from_critical_points).
constexpr double kAccurateFactorError = 1.0e-14;
//! Newton / bisection steps of the bracketed search on a monotone stretch of p (bisection alone: ~60 for a
//! bracket of O(1) down to eps; Newton takes over long before).
constexpr int kMaxBracketIterations = 128;
//! Relative distance beyond 2 w from a near-real complex pair re +- i w at which a stationary point of p is not
//! taken as the pair's own (a rounded double root's pair lies far closer; see add_near_degenerate).
constexpr double kPairWindow = 1.0e-6;
//! Newton steps on p' when locating the stationary point of a near-double root.
constexpr int kMaxStationaryIterations = 16;
//! A quadratic factor whose roots re +- w or re +- i w have w <= kNearRealRatio * |re| is decided on p itself
//! (add_near_degenerate). Generous on purpose: the factorisation's error grows near multiple roots and clusters,
//! and the decision is the test at the stationary point, not this ratio.
constexpr double kNearRealRatio = 1.0e-2;

using Coeffs = std::array<double, kMaxPolynomialDegree + 1>;  // ascending: c[k] multiplies x^k

// ---- exact power-of-two helpers --------------------------------------------------------------------------------

int binary_exponent(double x) noexcept {  // floor(log2|x|) for finite x != 0
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7ffu);
  if (biased == 0) return std::ilogb(x);  // subnormal
  return biased - 1023;
}

double times_pow2(double x, int m) noexcept {  // x * 2^m, exact unless the result leaves the normal range
  if (m >= -1022 && m <= 1023) {
    const std::uint64_t bits = static_cast<std::uint64_t>(m + 1023) << 52;
    double f = 0.0;
    std::memcpy(&f, &bits, sizeof f);
    return x * f;
  }
  return std::ldexp(x, m);
}

int floor_div(int a, int b) noexcept {  // b > 0
  const int q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// ---- polynomial evaluation -------------------------------------------------------------------------------------

struct Eval {
  double p = 0.0;
  double dp = 0.0;
  double ddp = 0.0;
};

Eval evaluate(const Coeffs& c, int n, double x) noexcept {
  Eval e;
  e.p = c[n];
  for (int k = n - 1; k >= 0; --k) {  // bounded: n <= kMaxPolynomialDegree
    e.ddp = e.ddp * x + e.dp;
    e.dp = e.dp * x + e.p;
    e.p = e.p * x + c[k];
  }
  e.ddp *= 2.0;
  return e;
}

double abs_sum(const Coeffs& c, int n, double x) noexcept {  // sum |c_k| |x|^k
  const double ax = std::fabs(x);
  double s = std::fabs(c[n]);
  for (int k = n - 1; k >= 0; --k) s = s * ax + std::fabs(c[k]);  // bounded: n <= kMaxPolynomialDegree
  return s;
}

// ---- root collection -------------------------------------------------------------------------------------------

struct Candidates {
  std::array<double, kMaxPolynomialDegree> x{};
  std::array<bool, kMaxPolynomialDegree> polish{};
  int n = 0;
  void add(double v, bool do_polish) noexcept {
    if (n < kMaxPolynomialDegree) {
      x[n] = v;
      polish[n] = do_polish;
      ++n;
    }
  }
};

// last_step (optional): |size| of the last Newton step proposed, kept or refused (0 when p(x) == 0).
void polish(const Coeffs& c, int n, double& x, int max_iterations = kMaxPolishIterations,
            double* last_step = nullptr) noexcept;

// A nearly degenerate quadratic factor: roots re +- i w (complex pair) or re +- w (close real pair), w small.
// The factorisation cannot be trusted to tell these apart (its rounding is amplified near a double root), the
// polynomial itself can. In this order:
//   a real pair whose two members polish to two distinct genuine roots is kept;
//   at the stationary point x of p next to re (Newton on p'):
//     p(x) p''(x) < 0: two real roots straddle x; placed by the local parabola, kept if both polish to distinct
//       genuine roots near where the parabola put them;
//     |p(x)| <= kDoubleRootBackwardTolerance * sum |c_k| |x|^k: a real double root at x (reported twice);
//     otherwise p keeps its sign there: a complex pair, whatever the factorisation said;
//   no stationary point nearby: the factorisation's verdict (its real pair, polished, or nothing).
bool is_root(const Coeffs& c, int n, double x) noexcept {
  return std::fabs(evaluate(c, n, x).p) <= kSplitRootBackwardTolerance * abs_sum(c, n, x);
}

void add_near_degenerate(const Coeffs& c, int n, double re, double w, bool real_pair, Candidates& out,
                         bool check_pair_first = true) noexcept {
  double lo = re - w, hi = re + w;
  if (real_pair && check_pair_first) {
    double lo_step = 0.0, hi_step = 0.0;
    polish(c, n, lo, kMaxPolishIterations, &lo_step);
    polish(c, n, hi, kMaxPolishIterations, &hi_step);
    bool lo_ok = is_root(c, n, lo), hi_ok = is_root(c, n, hi);
    if (hi - lo >= w && lo_ok != hi_ok) {
      // One member is a genuine root, clearly apart from the other, and a real quadratic factor with one real root
      // has two: the other one sits in a cluster, where Newton converges only linearly. Polish it longer.
      polish(c, n, lo_ok ? hi : lo, kMaxStationaryIterations, lo_ok ? &hi_step : &lo_step);
      lo_ok = hi_ok = is_root(c, n, lo_ok ? hi : lo);
    }
    // Small backward errors alone do not make two roots: near the midpoint of a close pair |p| can stay below the
    // tolerance while Newton wants to jump far away from both points (and is refused). One such member is fine (it
    // sits in a near-double pair of its own, located to its merge radius); both are two points near a midpoint.
    if (lo_step > hi - lo && hi_step > hi - lo) lo_ok = hi_ok = false;
    if (hi - lo >= w && lo_ok && hi_ok) {
      out.add(lo, false);
      out.add(hi, false);
      return;
    }
  }
  double x = re;
  for (int it = 0; it < kMaxStationaryIterations; ++it) {
    const Eval e = evaluate(c, n, x);
    if (e.ddp == 0.0 || e.dp == 0.0) break;
    const double step = e.dp / e.ddp;
    const double next = x - step;
    if (!std::isfinite(next)) break;
    x = next;
    if (std::fabs(step) <= 2.0 * kEps * std::fabs(x)) break;
  }
  // This factor's stationary point? For a complex pair re +- i w the window is tight: a pair owns a stationary
  // point within ~w^2 / D of re (D: distance to the other roots; re itself, the mean of the pair, is accurate to
  // rounding in an accurate factorisation, the only kind used here). A wider window catches the stationary point
  // between two real roots of the other factor when w ~ D and reports those roots twice.
  const double window = real_pair ? 2.0 * w + kNearRealRatio * std::fabs(re) : 0.5 * w + kPairWindow * std::fabs(re);
  if (std::fabs(x - re) <= window) {
    const Eval e = evaluate(c, n, x);
    if (e.p != 0.0 && e.ddp != 0.0 && (e.p > 0.0) != (e.ddp > 0.0)) {
      const double half = std::sqrt(-2.0 * e.p / e.ddp);
      double slo = x - half, shi = x + half;
      polish(c, n, slo);
      polish(c, n, shi);
      if (std::fabs(slo - (x - half)) <= 0.5 * half && std::fabs(shi - (x + half)) <= 0.5 * half &&
          is_root(c, n, slo) && is_root(c, n, shi)) {
        out.add(slo, false);
        out.add(shi, false);
        return;
      }
    }
    if (std::fabs(e.p) <= kDoubleRootBackwardTolerance * abs_sum(c, n, x)) {
      out.add(x, false);
      out.add(x, false);
    }
    return;  // p keeps one sign, clearly away from 0, around its stationary point: a complex pair
  }
  if (real_pair) {  // no stationary point of this factor found: keep what the factorisation says
    if (!check_pair_first) {
      polish(c, n, lo);
      polish(c, n, hi);
    }
    out.add(lo, false);
    out.add(hi, false);
  }
}

// Real roots of x^2 + alpha x + beta (scaled space); c is the whole scaled polynomial for the near-double test.
void add_quadratic_roots(double alpha, double beta, const Coeffs& c, int n, Candidates& out) noexcept {
  const double h = 0.5 * alpha;
  const double disc = h * h - beta;
  const double w = std::sqrt(std::fabs(disc));
  if (w <= kNearRealRatio * std::fabs(h)) {
    add_near_degenerate(c, n, -h, w, disc >= 0.0, out);
    return;
  }
  if (disc >= 0.0) {
    // q has no cancellation; the second root comes from the product beta (Vieta), not from a difference.
    const double q = -(h + std::copysign(w, h));
    if (q == 0.0) {  // h == 0 and disc == 0, hence beta == 0: a double root at 0
      out.add(0.0, false);
      out.add(0.0, false);
      return;
    }
    out.add(q, true);
    out.add(beta / q, true);
  }
}

// ---- cube root and Viete's roots from basic operations ---------------------------------------------------------
// libm's cbrt, acos and cos differ in the last bits between platforms (glibc even picks FMA variants at run time
// on x86-64). These replacements use only +, -, *, / and sqrt, which IEEE 754 rounds exactly, so the solver gives
// the same bits on x86-64 and aarch64 (tests/test_crossarch_digest.cpp); they are also cheaper.

//! Halley steps of cube_root from its ~1e-4 polynomial start (cubic convergence: 1e-12, then rounding level).
constexpr int kCubeRootHalleySteps = 2;
//! Newton steps of viete_largest from its ~4e-7 polynomial start (quadratic convergence: ~2e-13, then rounding).
constexpr int kVieteNewtonSteps = 2;

// Real cube root of a finite v.
double cube_root(double v) noexcept {
  if (v == 0.0) return v;
  const double a = std::fabs(v);
  const int e = binary_exponent(a);
  const int q = floor_div(e, 3);
  const int r = e - 3 * q;             // 0, 1, 2
  const double m = times_pow2(a, -e);  // [1, 2), exact
  const double mm = times_pow2(m, r);  // m 2^r in [1, 8), exact; cbrt(a) = cbrt(mm) 2^q
  const double t = 2.0 * m - 3.0;      // [-1, 1)
  // Chebyshev fit of cbrt on [1, 2) (relative error 1.0e-4), times cbrt(2)^r.
  double y = ((0.0027685874010301426 * t - 0.01474832840402207) * t + 0.1271713653170891) * t + 1.1447918716844299;
  y *= r == 0 ? 1.0 : (r == 1 ? 1.2599210498948732 : 1.5874010519681994);
  for (int it = 0; it < kCubeRootHalleySteps; ++it) {  // Halley: y (y^3 + 2 mm) / (2 y^3 + mm)
    const double y3 = y * y * y;
    y = y * (y3 + 2.0 * mm) / (2.0 * y3 + mm);
  }
  return std::copysign(times_pow2(y, q), v);
}

// Largest root, in [1, 2], of u^3 - 3 u + 2 rho = 0 for rho in [-1, 1] (Viete: 2 cos(acos(-rho) / 3)). As a function
// of w = sqrt(1 - rho) it is analytic on [0, sqrt 2] (the square-root branch point at rho = 1, where it meets the
// middle root, is absorbed by w): a degree-6 fit (error 3.7e-7), then Newton, kept >= 1.
double viete_largest(double rho) noexcept {
  const double w = std::sqrt(rho < 1.0 ? 1.0 - rho : 0.0);
  const double t = 1.4142135623730951 * w - 1.0;
  double u =
      (((((-6.57340940727177e-05 * t + 0.0002619550352902828) * t - 0.001004182081111717) * t + 0.0049177302777804344) *
            t -
        0.031018890364933497) *
           t +
       0.49482002244599815) *
          t +
      1.5320888862379562;
  for (int it = 0; it < kVieteNewtonSteps; ++it) {
    const double d = 3.0 * (u * u - 1.0);
    if (!(d > 0.0)) break;
    const double next = u - ((u * u - 3.0) * u + 2.0 * rho) / d;
    u = next > 1.0 ? next : 1.0;
  }
  return u;
}

// The three roots of u^3 - 3 u + 2 rho = 0, rho in [-1, 1], descending (the depressed resolvent in units of sqrt Q).
void viete_roots(double rho, double& largest, double& middle, double& smallest) noexcept {
  largest = viete_largest(rho);
  smallest = -viete_largest(-rho);
  middle = -2.0 * rho / (largest * smallest);  // product of the roots is -2 rho; |largest * smallest| >= 1
}

// ---- cubic -----------------------------------------------------------------------------------------------------

double cubic_value(double p, double q, double r, double x) noexcept { return ((x + p) * x + q) * x + r; }

double polish_cubic_root(double p, double q, double r, double x) noexcept {
  double fx = cubic_value(p, q, r, x);
  for (int it = 0; it < kMaxResolventNewton && fx != 0.0; ++it) {
    const double d = (3.0 * x + 2.0 * p) * x + q;
    if (d == 0.0) break;
    const double next = x - fx / d;
    const double fn = cubic_value(p, q, r, next);
    if (!(std::fabs(fn) < std::fabs(fx))) break;
    x = next;
    fx = fn;
  }
  return x;
}

// Real roots of the monic resolvent cubic x^3 + p x^2 + q x + r with O(1) coefficients (Cardano / Viete), each
// computed and polished only when asked for: with three real roots, root(0..2) descend; with one, root(0) is it
// and root(1) the real part of the complex pair (a rounded near-double real root, possibly the stable choice).
class Resolvent {
 public:
  Resolvent(double p, double q, double r) noexcept : p_(p), q_(q), r_(r), p3_(p / 3.0) {
    const double Q = p3_ * p3_ - q / 3.0;                        // (p^2 - 3q) / 9
    const double R = p3_ * p3_ * p3_ - 0.5 * p3_ * q + 0.5 * r;  // (2p^3 - 9pq + 27r) / 54
    const double Q3 = Q * Q * Q;
    const double R2 = R * R;
    if (R2 < Q3) {
      sq_ = std::sqrt(Q);
      double ratio = R / (sq_ * Q);
      ratio = ratio > 1.0 ? 1.0 : (ratio < -1.0 ? -1.0 : ratio);  // rounding only: |ratio| < 1 in exact arithmetic
      viete_roots(ratio, u_[0], u_[1], u_[2]);
      count_ = 3;
    } else {
      A_ = -std::copysign(cube_root(std::fabs(R) + std::sqrt(R2 - Q3)), R);
      B_ = (A_ != 0.0) ? Q / A_ : 0.0;
      count_ = 2;
    }
  }
  int count() const noexcept { return count_; }
  double root(int k) const noexcept {
    double y = 0.0;
    if (count_ == 3) {
      y = sq_ * u_[k] - p3_;  // k = 0, 1, 2 descending
    } else {
      y = k == 0 ? A_ + B_ - p3_ : -0.5 * (A_ + B_) - p3_;
    }
    return polish_cubic_root(p_, q_, r_, y);
  }

 private:
  double p_, q_, r_, p3_;
  double sq_ = 0.0, A_ = 0.0, B_ = 0.0;
  std::array<double, 3> u_{};  // roots of the depressed cubic in units of sqrt(Q), three-real-root case
  int count_ = 0;
};

// Real roots of the scaled cubic c (c[3] in [1, 2)): the real root of largest modulus analytically (Viete's
// trigonometric form for three real roots, Cardano otherwise), polished; then deflation to a quadratic. Of the two
// deflations (forward from the x^2 coefficient, backward from the constant) the one that satisfies the unused
// coefficient equation better is kept: forward is the stable one when x1 dominates, backward when it is small.
void cubic_roots(const Coeffs& c, Candidates& out) noexcept {
  const double p = c[2] / c[3];
  const double q = c[1] / c[3];
  const double r = c[0] / c[3];
  const double p3 = p / 3.0;
  const double Q = p3 * p3 - q / 3.0;
  const double R = p3 * p3 * p3 - 0.5 * p3 * q + 0.5 * r;
  const double Q3 = Q * Q * Q;
  const double R2 = R * R;
  double x1 = 0.0;
  if (R2 < Q3) {
    const double sq = std::sqrt(Q);
    double ratio = R / (sq * Q);
    ratio = ratio > 1.0 ? 1.0 : (ratio < -1.0 ? -1.0 : ratio);  // rounding only: |ratio| < 1 in exact arithmetic
    const double largest = sq * viete_largest(ratio) - p3;
    const double smallest = -sq * viete_largest(-ratio) - p3;
    x1 = std::fabs(largest) >= std::fabs(smallest) ? largest : smallest;
  } else {
    const double A = -std::copysign(cube_root(std::fabs(R) + std::sqrt(R2 - Q3)), R);
    const double B = (A != 0.0) ? Q / A : 0.0;
    x1 = A + B - p3;
  }
  polish(c, 3, x1);
  out.add(x1, false);
  // (x - x1)(x^2 + B x + C) = x^3 + (B - x1) x^2 + (C - x1 B) x - x1 C.
  double B = p + x1;
  double C = q + x1 * B;
  if (x1 != 0.0) {
    const double Cb = -r / x1;
    const double Bb = (Cb - q) / x1;
    const double err_forward = std::fabs(x1 * C + r) / (std::fabs(x1 * C) + std::fabs(r));
    const double err_backward = std::fabs(Bb - x1 - p) / (std::fabs(Bb) + std::fabs(x1) + std::fabs(p));
    if (err_backward < err_forward) {
      B = Bb;
      C = Cb;
    }
  }
  add_quadratic_roots(B, C, c, 3, out);
}

// ---- quartic ---------------------------------------------------------------------------------------------------

struct Factorisation {  // (x^2 + a1 x + b1)(x^2 + a2 x + b2)
  double a1 = 0.0, b1 = 0.0, a2 = 0.0, b2 = 0.0;
};

// Residual of the four coefficient equations, each relative to the size of its terms.
double factor_error(const Factorisation& f, double a, double b, double c, double d) noexcept {
  auto rel = [](double e, double scale) noexcept { return scale > 0.0 ? std::fabs(e) / scale : std::fabs(e); };
  const double e1 = rel(f.a1 + f.a2 - a, std::fabs(a) + std::fabs(f.a1) + std::fabs(f.a2));
  const double e2 =
      rel(f.b1 + f.b2 + f.a1 * f.a2 - b, std::fabs(b) + std::fabs(f.b1) + std::fabs(f.b2) + std::fabs(f.a1 * f.a2));
  const double e3 = rel(f.a1 * f.b2 + f.a2 * f.b1 - c, std::fabs(c) + std::fabs(f.a1 * f.b2) + std::fabs(f.a2 * f.b1));
  const double e4 = rel(f.b1 * f.b2 - d, std::fabs(d) + std::fabs(f.b1 * f.b2));
  const double err = e1 + e2 + e3 + e4;
  return std::isfinite(err) ? err : std::numeric_limits<double>::infinity();
}

// Replaces the smaller of each pair by a value from the other coefficient equations, free of the cancellation
// that a/2 - sqrt(A) or y/2 - sqrt(C) suffer when the roots differ in magnitude: beta_small = d / beta_big, then
// alpha_small from alpha1 alpha2 = b - beta1 - beta2 (use_c == false), or both alphas from alpha1 + alpha2 = a
// and alpha1 beta2 + alpha2 beta1 = c (use_c == true; the accurate one when sqrt(A) is rounding noise).
Factorisation vieta_fixed(Factorisation f, double a, double b, double c, double d, bool use_c) noexcept {
  if (std::fabs(f.b1) >= std::fabs(f.b2)) {
    if (f.b1 != 0.0) f.b2 = d / f.b1;
  } else {
    f.b1 = d / f.b2;
  }
  const bool first_big = std::fabs(f.a1) >= std::fabs(f.a2);
  if (use_c) {
    // alpha1 + alpha2 = a and alpha1 beta2 + alpha2 beta1 = c: a 2x2 system with determinant beta2 - beta1.
    const double db = f.b2 - f.b1;
    if (db != 0.0) {
      f.a1 = (c - a * f.b1) / db;
      f.a2 = (a * f.b2 - c) / db;
    }
    return f;
  }
  const double prod = b - f.b1 - f.b2;  // alpha1 * alpha2
  if (first_big) {
    if (f.a1 != 0.0) f.a2 = prod / f.a1;
  } else {
    f.a1 = prod / f.a2;
  }
  return f;
}

void consider(const Factorisation& f, double a, double b, double c, double d, Factorisation& best,
              double& best_err) noexcept {
  const double err = factor_error(f, a, b, c, d);
  if (err < best_err) {
    best = f;
    best_err = err;
  }
}

// Newton on F(a1, b1, a2, b2) = (a1 + a2 - a, b1 + b2 + a1 a2 - b, a1 b2 + a2 b1 - c, b1 b2 - d) = 0.
// Eliminating da2 = -e1 - da1 leaves a 3x3 system whose determinant is the resultant of the two quadratics.
void refine(Factorisation& f, double& err, double a, double b, double c, double d) noexcept {
  for (int it = 0; it < kMaxFactorRefinements && err > kEps; ++it) {
    const double e1 = f.a1 + f.a2 - a;
    const double e2 = f.b1 + f.b2 + f.a1 * f.a2 - b;
    const double e3 = f.a1 * f.b2 + f.a2 * f.b1 - c;
    const double e4 = f.b1 * f.b2 - d;
    const double m00 = f.a2 - f.a1, m01 = 1.0, m02 = 1.0;
    const double m10 = f.b2 - f.b1, m11 = f.a2, m12 = f.a1;
    const double m20 = 0.0, m21 = f.b2, m22 = f.b1;
    const double r0 = -e2 + f.a1 * e1;
    const double r1 = -e3 + f.b1 * e1;
    const double r2 = -e4;
    const double c00 = m11 * m22 - m12 * m21;
    const double c01 = m12 * m20 - m10 * m22;
    const double c02 = m10 * m21 - m11 * m20;
    const double det = m00 * c00 + m01 * c01 + m02 * c02;
    if (det == 0.0 || !std::isfinite(det)) return;
    const double da1 = (r0 * c00 + m01 * (m12 * r2 - r1 * m22) + m02 * (r1 * m21 - m11 * r2)) / det;
    const double db1 = (m00 * (r1 * m22 - m12 * r2) + r0 * c01 + m02 * (m10 * r2 - r1 * m20)) / det;
    const double db2 = (m00 * (m11 * r2 - r1 * m21) + m01 * (r1 * m20 - m10 * r2) + r0 * c02) / det;
    Factorisation g{f.a1 + da1, f.b1 + db1, f.a2 + (-e1 - da1), f.b2 + db2};
    const double gerr = factor_error(g, a, b, c, d);
    if (!(gerr < err)) return;  // converged to the rounding level, or the step does not help
    f = g;
    err = gerr;
  }
}

void separate_close_roots(const Coeffs& s, int n, Candidates& cand) noexcept;

// The root of the quartic c in (lo, hi), where p(lo) (sign of p_lo) and p(hi) differ in sign and p is monotone:
// Newton, replaced by bisection whenever it would leave the shrinking bracket.
double bracketed_root(const Coeffs& c, double lo, double hi, double p_lo) noexcept {
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < kMaxBracketIterations; ++it) {
    const Eval e = evaluate(c, 4, x);
    if (e.p == 0.0) return x;
    if ((e.p > 0.0) == (p_lo > 0.0)) {
      lo = x;
    } else {
      hi = x;
    }
    double next = e.dp != 0.0 ? x - e.p / e.dp : lo;
    if (!(next > lo && next < hi)) next = lo + 0.5 * (hi - lo);
    if (!(next > lo && next < hi) || std::fabs(next - x) <= kEps * std::fabs(x)) return next;
    x = next;
  }
  return x;
}

// Real roots of the scaled quartic from its critical points, for the rare polynomials without an accurate
// factorisation (clusters: the resolvent root is then multiple and the factors ill-determined, which can smear a
// well-separated simple root next to a triple cluster out of both factors). p is monotone between consecutive real
// critical points, so a sign change there (both values clearly above the rounding level) is exactly one root,
// found by bracketing. A critical point where |p| is at the rounding level (kDoubleRootBackwardTolerance) lies in
// a cluster: a run of r such points between points of definite sign carries r + 1 roots (double root: one
// critical point, triple: two, quadruple: three), or r when the signs around the run demand the other parity;
// they are reported at the critical points, which is as accurate as such a cluster can be located (its rounding
// radius, ~eps^(1/m) for m roots).
void roots_from_critical_points(const Coeffs& s, Candidates& out) noexcept {
  const Coeffs dc{s[1], 2.0 * s[2], 3.0 * s[3], 4.0 * s[4], 0.0};  // p', exact (small integer multiples)
  Candidates crit;
  cubic_roots(dc, crit);
  separate_close_roots(dc, 3, crit);  // polished, ascending
  double bound = 0.0;                 // Cauchy: every root lies in (-1 - max|s_k / s_4|, 1 + max|s_k / s_4|)
  for (int k = 0; k < 4; ++k) bound = std::max(bound, std::fabs(s[k] / s[4]));  // bounded: degree 4
  bound += 1.0;
  std::array<double, kMaxPolynomialDegree + 1> t{}, v{};
  std::array<bool, kMaxPolynomialDegree + 1> zero{};
  int m = 0;
  t[m] = -bound;
  v[m++] = evaluate(s, 4, -bound).p;
  for (int i = 0; i < crit.n; ++i) {  // bounded: crit.n <= 3
    if (!(crit.x[i] > -bound && crit.x[i] < bound)) continue;
    t[m] = crit.x[i];
    v[m] = evaluate(s, 4, t[m]).p;
    zero[m] = std::fabs(v[m]) <= kDoubleRootBackwardTolerance * abs_sum(s, 4, t[m]);
    ++m;
  }
  t[m] = bound;
  v[m++] = evaluate(s, 4, bound).p;
  for (int i = 0; i + 1 < m;) {  // bounded: each pass advances i by at least one, m <= 5
    int j = i + 1;
    while (zero[j]) ++j;  // bounded: zero[m - 1] is false
    const int run = j - i - 1;
    const bool change = (v[i] > 0.0) != (v[j] > 0.0);
    if (run == 0) {
      if (change) out.add(bracketed_root(s, t[i], t[j], v[i]), false);
    } else {
      int flattest = i + 1;
      for (int k = i + 1; k < j; ++k) {  // bounded: run <= 3
        out.add(t[k], false);
        if (std::fabs(v[k]) < std::fabs(v[flattest])) flattest = k;
      }
      if (((run + 1) % 2 == 1) == change) out.add(t[flattest], false);
    }
    i = j;
  }
}

void quartic_roots(const Coeffs& s, Candidates& out) noexcept {
  const double a = s[3] / s[4];
  const double b = s[2] / s[4];
  const double c = s[1] / s[4];
  const double d = s[0] / s[4];
  // Ferrari: p = (x^2 + a/2 x + y/2)^2 - (A x^2 + B x + C) with A = a^2/4 - b + y, B = a y/2 - c, C = y^2/4 - d;
  // the bracket is a square when y solves y^3 - b y^2 + (ac - 4d) y - (a^2 d - 4bd + c^2) = 0. Its largest root
  // makes A >= 0 whenever a real factorisation needs it (two complex pairs) and is the stable choice otherwise.
  // Try the resolvent roots from the largest down; stop at the first factorisation that is accurate already.
  // The largest is the classical choice, but when the other two nearly coincide it can be the ill-conditioned
  // one (roots of very different magnitude), and a smaller, well-separated one pairs the roots stably.
  const Resolvent resolvent(-b, a * c - 4.0 * d, -(a * a * d - 4.0 * b * d + c * c));
  Factorisation best;
  double best_err = std::numeric_limits<double>::infinity();
  // Candidates in order of cost; each stage only runs while the best so far is not yet accurate.
  auto consider_all = [&](const Factorisation& f) noexcept {
    consider(f, a, b, c, d, best, best_err);
    if (best_err > kGoodFactorError) consider(vieta_fixed(f, a, b, c, d, false), a, b, c, d, best, best_err);
    if (best_err > kGoodFactorError) consider(vieta_fixed(f, a, b, c, d, true), a, b, c, d, best, best_err);
  };
  for (int iy = 0; iy < resolvent.count() && best_err > kGoodFactorError; ++iy) {  // bounded: count <= 3
    const double y = resolvent.root(iy);
    const double A = 0.25 * a * a - b + y;
    const double B = 0.5 * a * y - c;
    const double C = 0.25 * y * y - d;
    const double sA = std::sqrt(A > 0.0 ? A : 0.0);
    const double sC = std::copysign(std::sqrt(C > 0.0 ? C : 0.0), B);
    // B^2 = 4AC links sqrt(A) and sqrt(C): each can also come from the other, which is the accurate way when the
    // other is the larger one (cancellation in A or C hurts the smaller).
    consider_all(Factorisation{0.5 * a + sA, 0.5 * y + sC, 0.5 * a - sA, 0.5 * y - sC});
    if (sA > 0.0 && best_err > kGoodFactorError) {
      const double t = 0.5 * B / sA;
      consider_all(Factorisation{0.5 * a + sA, 0.5 * y + t, 0.5 * a - sA, 0.5 * y - t});
    }
    if (sC != 0.0 && best_err > kGoodFactorError) {
      const double t = 0.5 * B / sC;
      consider_all(Factorisation{0.5 * a + t, 0.5 * y + sC, 0.5 * a - t, 0.5 * y - sC});
    }
  }
  refine(best, best_err, a, b, c, d);
  if (!(best_err <= kAccurateFactorError)) {  // no accurate factorisation exists numerically: a cluster
    roots_from_critical_points(s, out);
    return;
  }
  add_quadratic_roots(best.a1, best.b1, s, 4, out);
  add_quadratic_roots(best.a2, best.b2, s, 4, out);
}

// ---- quartic fast path -----------------------------------------------------------------------------------------
// The common case (no near-double factor, no two real roots within 2 %) needs none of the candidate search above:
// the largest resolvent root gives a factorisation accurate enough for the polish, and the polish converges in
// one step. Everything the fast path cannot vouch for is handed to the full path (quartic_roots), unchanged.

//! Factorisation residual (factor_error) up to which the fast path uses the factorisation as it is: every root is
//! polished on p afterwards, so the factors only have to decide real / complex (w > kNearRealRatio |re|, far
//! from the boundary at this residual) and put each root well inside Newton's quadratic-convergence region.
constexpr double kFastFactorError = 1.0e-12;

// Largest real root of the monic cubic x^3 + p x^2 + q x + r (Viete / Cardano as in Resolvent, no extra polish).
double largest_cubic_root(double p, double q, double r) noexcept {
  const double p3 = p / 3.0;
  const double Q = p3 * p3 - q / 3.0;
  const double R = p3 * p3 * p3 - 0.5 * p3 * q + 0.5 * r;
  const double Q3 = Q * Q * Q;
  const double R2 = R * R;
  if (R2 < Q3) {
    const double sq = std::sqrt(Q);
    double ratio = R / (sq * Q);
    ratio = ratio > 1.0 ? 1.0 : (ratio < -1.0 ? -1.0 : ratio);  // rounding only
    return sq * viete_largest(ratio) - p3;
  }
  const double A = -std::copysign(cube_root(std::fabs(R) + std::sqrt(R2 - Q3)), R);
  const double B = (A != 0.0) ? Q / A : 0.0;
  return A + B - p3;
}

// Newton on the scaled quartic, continued from where the fast path's single step left a root unconverged; a step
// is kept only while |p| drops (the safeguard of polish()).
void polish_fast(const Coeffs& c, double& x) noexcept {
  double prev_x = x;
  double prev_p = std::numeric_limits<double>::infinity();
  for (int it = 0; it < kMaxPolishIterations; ++it) {
    const Eval e = evaluate(c, 4, x);
    if (!(std::fabs(e.p) < prev_p)) {
      x = prev_x;
      return;
    }
    if (e.dp == 0.0) return;
    const double step = e.p / e.dp;
    prev_x = x;
    prev_p = std::fabs(e.p);
    x -= step;
    if (std::fabs(e.ddp) * step * step <= 0.25 * kEps * std::fabs(e.dp) * std::fabs(x)) return;
  }
}

// Fast path for a scaled quartic. Returns the number of real roots written to x (ascending, polished), or -1 when
// the case needs the full path. Written with few data-dependent branches (selects, a sorting network, one Newton
// step for all candidates at once): on random inputs mispredicted branches cost more than the arithmetic.
int quartic_fast(const Coeffs& s, std::array<double, kMaxPolynomialDegree>& x) noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double a = s[3] / s[4];
  const double b = s[2] / s[4];
  const double c = s[1] / s[4];
  const double d = s[0] / s[4];
  const double y = largest_cubic_root(-b, a * c - 4.0 * d, -(a * a * d - 4.0 * b * d + c * c));
  const double h = 0.5 * a;
  const double hy = 0.5 * y;
  const double A = h * h - b + y;
  const double B = h * y - c;
  const double C = hy * hy - d;
  // B^2 = 4AC: the less cancelled of A and C (relative to the size of its terms) gives the other.
  const double sA0 = std::sqrt(A > 0.0 ? A : 0.0);
  const double sC0 = std::copysign(std::sqrt(C > 0.0 ? C : 0.0), B);
  const bool use_A = A * (hy * hy + std::fabs(d)) >= C * (h * h + std::fabs(b) + std::fabs(y));
  const double sA = use_A || sC0 == 0.0 ? sA0 : 0.5 * B / sC0;
  const double sC = !use_A || sA0 == 0.0 ? sC0 : 0.5 * B / sA0;
  Factorisation f{h + sA, hy + sC, h - sA, hy - sC};
  // The smaller constant from the product b1 b2 = d: no cancellation.
  const bool first_big = std::fabs(f.b1) >= std::fabs(f.b2);
  if (first_big) {
    if (f.b1 != 0.0) f.b2 = d / f.b1;
  } else {
    f.b1 = d / f.b2;
  }
  double err = factor_error(f, a, b, c, d);
  if (!(err <= kFastFactorError)) {
    refine(f, err, a, b, c, d);
    if (!(err <= kFastFactorError)) return -1;
  }
  // Roots of both factors; a complex pair becomes +inf, sorted to the end.
  const double alphas[2] = {f.a1, f.a2};
  const double betas[2] = {f.b1, f.b2};
  bool near_double = false;
  int n = 0;
  for (int k = 0; k < 2; ++k) {  // bounded: two quadratic factors
    const double hh = 0.5 * alphas[k];
    const double disc = hh * hh - betas[k];
    const double w = std::sqrt(std::fabs(disc));
    near_double = near_double || !(w > kNearRealRatio * std::fabs(hh));  // (or NaN): decided on p
    const double q = -(hh + std::copysign(w, hh));                       // w > 0 unless near_double, so q != 0
    const bool real = disc >= 0.0;
    x[2 * k] = real ? q : kInf;
    x[2 * k + 1] = real ? betas[k] / q : kInf;
    n += real ? 2 : 0;
  }
  if (near_double) return -1;
  auto order = [&x](int i, int j) noexcept {
    const double lo = std::min(x[i], x[j]);
    x[j] = std::max(x[i], x[j]);
    x[i] = lo;
  };
  order(0, 1);
  order(2, 3);
  order(0, 2);
  order(1, 3);
  order(1, 2);
  // Two real roots within 2 % (from different factors): separate_close_roots in the full path.
  bool close = false;
  for (int i = 0; i + 1 < n; ++i) {  // bounded: n <= kMaxPolynomialDegree
    const double half = 0.5 * (x[i + 1] - x[i]);
    close = close || !(half > kNearRealRatio * std::fabs(x[i] + half));
  }
  if (close) return -1;
  // One Newton step for every root; done when the quadratic-convergence estimate of the remaining error,
  // |p''| step^2 / (2 |p'|), is below eps/8 |x| (no confirming evaluation). Otherwise polish_fast goes on.
  std::array<double, kMaxPolynomialDegree> next{};
  bool converged = true;
  for (int i = 0; i < n; ++i) {  // bounded: n <= kMaxPolynomialDegree
    const Eval e = evaluate(s, 4, x[i]);
    const double step = e.dp != 0.0 ? e.p / e.dp : 0.0;
    next[i] = x[i] - step;
    converged = converged && std::fabs(e.ddp) * step * step <= 0.25 * kEps * std::fabs(e.dp) * std::fabs(next[i]);
  }
  if (converged) {
    x = next;
  } else {
    for (int i = 0; i < n; ++i) polish_fast(s, x[i]);  // bounded: n <= kMaxPolynomialDegree
  }
  return n;
}

// ---- driver ----------------------------------------------------------------------------------------------------

void polish(const Coeffs& c, int n, double& x, int max_iterations, double* last_step) noexcept {
  Eval e = evaluate(c, n, x);
  double proposed = 0.0;
  for (int it = 0; it < max_iterations && e.p != 0.0; ++it) {  // bounded: max_iterations <= kMaxStationaryIterations
    if (e.dp == 0.0) {
      proposed = std::numeric_limits<double>::infinity();
      break;
    }
    const double step = e.p / e.dp;
    proposed = std::fabs(step);
    const double next = x - step;
    const Eval en = evaluate(c, n, next);
    if (!(std::fabs(en.p) < std::fabs(e.p))) break;  // at the rounding floor
    x = next;
    e = en;
    if (std::fabs(step) <= kEps * std::fabs(x)) break;
  }
  if (last_step != nullptr) *last_step = proposed;
}

// Polishes the candidates, then re-examines adjacent ones that ended up close together: two close roots found in
// different quadratic factors, each with an error larger than their distance, polish towards the stationary point
// between them (where |p| is locally largest, so Newton cannot move them apart). They are replaced by what
// add_near_degenerate finds around their midpoint (straight to the stationary-point analysis: near a close pair
// the backward error cannot tell a root from the point between two roots).
void separate_close_roots(const Coeffs& s, int n, Candidates& cand) noexcept {
  for (int i = 0; i < cand.n; ++i) {  // bounded: cand.n <= kMaxPolynomialDegree
    if (cand.polish[i]) polish(s, n, cand.x[i]);
  }
  for (int i = 1; i < cand.n; ++i) {  // insertion sort, bounded: cand.n <= kMaxPolynomialDegree
    const double key = cand.x[i];
    const bool flag = cand.polish[i];
    int j = i;
    while (j > 0 && cand.x[j - 1] > key) {
      cand.x[j] = cand.x[j - 1];
      cand.polish[j] = cand.polish[j - 1];
      --j;
    }
    cand.x[j] = key;
    cand.polish[j] = flag;
  }
  for (int i = 0; i + 1 < cand.n; ++i) {  // bounded: cand.n <= kMaxPolynomialDegree
    const double lo = cand.x[i], hi = cand.x[i + 1];
    const double half = 0.5 * (hi - lo);
    const double mid = lo + half;
    if (!(cand.polish[i] && cand.polish[i + 1]) || !(half <= kNearRealRatio * std::fabs(mid))) continue;
    Candidates pair;
    add_near_degenerate(s, n, mid, half, true, pair, /*check_pair_first=*/false);
    if (pair.n == 2) {
      cand.x[i] = pair.x[0] <= pair.x[1] ? pair.x[0] : pair.x[1];
      cand.x[i + 1] = pair.x[0] <= pair.x[1] ? pair.x[1] : pair.x[0];
    }
    cand.polish[i] = false;
    cand.polish[i + 1] = false;
    ++i;
  }
}

void sort_ascending(FixedVector<double, kMaxPolynomialDegree>& v) noexcept {
  for (std::size_t i = 1; i < v.size(); ++i) {  // bounded: size <= kMaxPolynomialDegree
    const double key = v[i];
    std::size_t j = i;
    while (j > 0 && v[j - 1] > key) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = key;
  }
}

// ---- roots of very different magnitude --------------------------------------------------------------------------
// The magnitudes of the roots follow from the coefficients' exponents (Newton polygon): the upper convex hull of the
// points (k, log2|c_k|) has one edge per group of roots of about equal magnitude, |x| ~ 2^-slope, as many roots as
// the edge is long. Where two adjacent edges' slopes differ by kDecoupleBits or more, the polynomial factors into the
// part before the vertex (the small roots) and the part after it (the large ones) to far below rounding: at a small
// root every term beyond the vertex is smaller than the vertex term by at least 2^-kDecoupleBits, and likewise for the
// large roots. Each part is then solved on its own scale. Solving them together would scale the whole polynomial to
// its largest root, where the coefficients of the small ones underflow, or their products do inside the resolvent
// (found by fuzzing: roots 1e81 apart gave a spurious root and lost a real one).

//! Slope difference [bits] at a Newton-polygon vertex above which the two sides are solved separately: the terms
//! dropped are then below 2^-64 of the kept ones, 4096 times below the rounding of the coefficients themselves.
constexpr int kDecoupleBits = 64;

// Span of the root magnitudes of a scaled quartic s (s[0] != 0 before scaling) in bits, from the coefficients'
// exponents: the largest root's bound max_k (e_k - e_4) / (4 - k) minus the smallest's, min_k (e_0 - e_k) / k (the
// same bound on the reversed polynomial). An underflowed constant term means a span beyond the double range.
int root_span_bits(const Coeffs& s) noexcept {
  if (s[0] == 0.0) return std::numeric_limits<int>::max();
  const int e0 = binary_exponent(s[0]), e4 = binary_exponent(s[4]);
  int largest = floor_div(e0 - e4, 4), smallest = largest;
  for (int k = 1; k < 4; ++k) {  // bounded: degree 4
    if (s[k] == 0.0) continue;
    const int ek = binary_exponent(s[k]);
    largest = std::max(largest, floor_div(ek - e4, 4 - k));
    smallest = std::min(smallest, floor_div(e0 - ek, k));
  }
  return largest - smallest;
}

// Splits the coefficient range [0, n] (c[0] != 0, c[n] != 0) at the Newton-polygon vertices where the root
// magnitudes jump by kDecoupleBits or more. Writes the split indices 0 = cut[0] < ... < cut[m] = n; returns m.
int decouple(const Coeffs& c, int n, std::array<int, kMaxPolynomialDegree + 1>& cut) noexcept {
  // Upper hull of the points (k, e_k), k with c_k != 0 (monotone chain; at most 5 points).
  std::array<int, kMaxPolynomialDegree + 1> hull{};
  std::array<int, kMaxPolynomialDegree + 1> e{};
  int h = 0;
  for (int k = 0; k <= n; ++k) {  // bounded: n <= kMaxPolynomialDegree
    if (c[k] == 0.0) continue;
    e[k] = binary_exponent(c[k]);
    // Pop the last vertex while it lies on or below the segment from its predecessor to k (cross product >= 0).
    while (h >= 2) {  // bounded: h <= kMaxPolynomialDegree + 1, one pop per pass
      const int i = hull[h - 2], j = hull[h - 1];
      const std::int64_t cross =
          static_cast<std::int64_t>(j - i) * (e[k] - e[i]) - static_cast<std::int64_t>(k - i) * (e[j] - e[i]);
      if (cross < 0) break;
      --h;
    }
    hull[h++] = k;
  }
  int m = 0;
  cut[0] = 0;
  for (int v = 1; v + 1 < h; ++v) {  // bounded: h <= kMaxPolynomialDegree + 1
    const int i = hull[v - 1], j = hull[v], k = hull[v + 1];
    // Slopes of the two edges at vertex j, in bits per degree: (e_j - e_i) / (j - i) and (e_k - e_j) / (k - j).
    // The roots' log2 magnitudes are their negatives; the exponents are floor(log2), within one bit.
    const double left = static_cast<double>(e[j] - e[i]) / (j - i);
    const double right = static_cast<double>(e[k] - e[j]) / (k - j);
    if (left - right >= kDecoupleBits) cut[++m] = j;
  }
  cut[++m] = n;
  return m;
}

// Real roots of sum_{k = lo..hi} c_k x^(k - lo) (c[lo] != 0, c[hi] != 0, hi > lo), appended to result.
void solve_scaled(const Coeffs& c, int lo, int hi, PolynomialRoots& result) noexcept {
  const int n = hi - lo;
  // x = 2^K y with 2^K about the largest root (|c_k / c_n|^(1/(n-k)) bound); then divide by 2^(e_n + nK) so the
  // leading coefficient lies in [1, 2) and every |s_k| < 16. All of it exact (powers of two).
  const int en = binary_exponent(c[hi]);
  int K = std::numeric_limits<int>::min();
  for (int k = 0; k < n; ++k) {  // bounded: n <= kMaxPolynomialDegree
    if (c[lo + k] != 0.0) {
      const int kk = floor_div(binary_exponent(c[lo + k]) - en, n - k);
      if (kk > K) K = kk;
    }
  }
  Coeffs s{};
  for (int k = 0; k <= n; ++k) s[k] = times_pow2(c[lo + k], K * (k - n) - en);  // bounded: n <= kMaxPolynomialDegree
  Candidates cand;
  if (n == 1) {
    cand.add(-s[0] / s[1], false);
  } else if (n == 2) {
    add_quadratic_roots(s[1] / s[2], s[0] / s[2], s, 2, cand);
  } else if (n == 3) {
    cubic_roots(s, cand);
  } else {
    quartic_roots(s, cand);
  }
  separate_close_roots(s, n, cand);
  for (int i = 0; i < cand.n; ++i) {  // bounded: cand.n <= kMaxPolynomialDegree
    const double root = times_pow2(cand.x[i], K);
    if (std::isfinite(root)) {
      result.roots.push_back(root);
    } else {
      ++result.unrepresentable;
    }
  }
}

PolynomialRoots solve(Coeffs c, int n) noexcept {
  PolynomialRoots result;
  for (int k = 0; k <= n; ++k) {  // bounded: n <= kMaxPolynomialDegree
    if (!std::isfinite(c[k])) {
      result.status = Status::kInvalidInput;
      return result;
    }
  }
  while (n >= 0 && c[n] == 0.0) --n;  // bounded: n <= kMaxPolynomialDegree
  result.degree = n;
  if (n <= 0) return result;  // zero polynomial or non-zero constant: no roots reported
  // Exact zero roots: deflate them exactly instead of computing them.
  while (n > 0 && c[0] == 0.0) {  // bounded: n <= kMaxPolynomialDegree
    result.roots.push_back(0.0);
    for (int k = 0; k < n; ++k) c[k] = c[k + 1];
    c[n] = 0.0;
    --n;
  }
  if (n >= 1) {
    std::array<int, kMaxPolynomialDegree + 1> cut{};
    const int parts = decouple(c, n, cut);
    for (int i = 0; i < parts; ++i) solve_scaled(c, cut[i], cut[i + 1], result);  // bounded: parts <= n
  }
  sort_ascending(result.roots);
  return result;
}

// A true quartic without zero roots, through the fast path: solve()'s scaling unrolled for n = 4 (constant divisors,
// no integer division), no deflation, the roots come sorted. Returns false (result untouched) when the fast path
// declines; solve() then starts over with the same scaled polynomial.
bool solve_quartic_fast(const Coeffs& c, PolynomialRoots& result) noexcept {
  const int e4 = binary_exponent(c[4]);
  constexpr int kNone = std::numeric_limits<int>::min();
  const int k3 = c[3] != 0.0 ? binary_exponent(c[3]) - e4 : kNone;
  const int k2 = c[2] != 0.0 ? floor_div(binary_exponent(c[2]) - e4, 2) : kNone;
  const int k1 = c[1] != 0.0 ? floor_div(binary_exponent(c[1]) - e4, 3) : kNone;
  const int k0 = floor_div(binary_exponent(c[0]) - e4, 4);
  const int K = std::max(std::max(k3, k2), std::max(k1, k0));
  Coeffs s{};
  for (int k = 0; k <= 4; ++k) s[k] = times_pow2(c[k], K * (k - 4) - e4);  // bounded: degree 4
  // Roots spanning kDecoupleBits or more need decouple(), which solve() applies. Scaled to the largest root, such a
  // polynomial has |s0| < 2^-59 (from the exponents: some k has e0 - e_k < -61 k while e_k <= 3 - k), so the
  // common case pays one comparison and only those few polynomials the span's estimate.
  if (std::fabs(s[0]) < 0x1p-56 && root_span_bits(s) >= kDecoupleBits - 2) return false;
  std::array<double, kMaxPolynomialDegree> x{};
  const int n = quartic_fast(s, x);
  if (n < 0) return false;
  result.degree = 4;
  for (int i = 0; i < n; ++i) {  // bounded: n <= kMaxPolynomialDegree
    const double root = times_pow2(x[i], K);
    if (std::isfinite(root)) {
      result.roots.push_back(root);
    } else {
      ++result.unrepresentable;
    }
  }
  return true;
}

}  // namespace

PolynomialRoots solve_quartic(double a4, double a3, double a2, double a1, double a0) noexcept {
  const Coeffs c{a0, a1, a2, a3, a4};
  if (a4 != 0.0 && a0 != 0.0 && std::isfinite(a4) && std::isfinite(a3) && std::isfinite(a2) && std::isfinite(a1) &&
      std::isfinite(a0)) {
    PolynomialRoots result;
    if (solve_quartic_fast(c, result)) return result;
  }
  return solve(c, 4);
}

PolynomialRoots solve_cubic(double a3, double a2, double a1, double a0) noexcept {
  return solve(Coeffs{a0, a1, a2, a3, 0.0}, 3);
}

PolynomialRoots solve_quadratic(double a2, double a1, double a0) noexcept {
  return solve(Coeffs{a0, a1, a2, 0.0, 0.0}, 2);
}

}  // namespace pavise
