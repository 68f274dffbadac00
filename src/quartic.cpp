// Robust real-root solver for degree <= 4. Stages (docs/landing.md explains the why of each):
//   1. validate, drop zero leading coefficients, deflate exact zero roots;
//   2. scale the variable and the coefficients by powers of two (exact) so that the largest root is O(1) and the
//      leading coefficient lies in [1, 2);
//   3. quartic: largest root of Ferrari's resolvent cubic -> factorisation into two real quadratics, the best of a
//      few algebraically equivalent candidates, refined by Newton on the four coefficient equations;
//      cubic: analytic roots; quadratic: directly;
//   4. cancellation-free quadratic formula; a near-real complex pair is tested for being a double real root at
//      the nearby stationary point of p;
//   5. Newton polish of each simple root on the scaled polynomial (= the original up to exact powers of two);
//   6. unscale, sort.
#include <pavise/quartic.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace pavise {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;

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

void polish(const Coeffs& c, int n, double& x) noexcept;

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
    polish(c, n, lo);
    polish(c, n, hi);
    if (hi - lo >= w && is_root(c, n, lo) && is_root(c, n, hi)) {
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
  if (std::fabs(x - re) <= 2.0 * w + kNearRealRatio * std::fabs(re)) {  // this factor's stationary point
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
    const double Q = p3_ * p3_ - q / 3.0;                       // (p^2 - 3q) / 9
    const double R = p3_ * p3_ * p3_ - 0.5 * p3_ * q + 0.5 * r;  // (2p^3 - 9pq + 27r) / 54
    const double Q3 = Q * Q * Q;
    const double R2 = R * R;
    if (R2 < Q3) {
      sq_ = std::sqrt(Q);
      double ratio = R / (sq_ * Q);
      ratio = ratio > 1.0 ? 1.0 : (ratio < -1.0 ? -1.0 : ratio);  // rounding only: |ratio| < 1 in exact arithmetic
      theta_ = std::acos(ratio);
      count_ = 3;
    } else {
      A_ = -std::copysign(std::cbrt(std::fabs(R) + std::sqrt(R2 - Q3)), R);
      B_ = (A_ != 0.0) ? Q / A_ : 0.0;
      count_ = 2;
    }
  }
  int count() const noexcept { return count_; }
  double root(int k) const noexcept {
    double y = 0.0;
    if (count_ == 3) {
      // k = 1, 2, 0 of -2 sqrt(Q) cos((theta + 2 pi k) / 3) - p/3 are descending for theta in [0, pi].
      const double shift = k == 0 ? 2.0 * kPi : (k == 1 ? 4.0 * kPi : 0.0);
      y = -2.0 * sq_ * std::cos((theta_ + shift) / 3.0) - p3_;
    } else {
      y = k == 0 ? A_ + B_ - p3_ : -0.5 * (A_ + B_) - p3_;
    }
    return polish_cubic_root(p_, q_, r_, y);
  }

 private:
  double p_, q_, r_, p3_;
  double sq_ = 0.0, theta_ = 0.0, A_ = 0.0, B_ = 0.0;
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
    const double theta = std::acos(ratio);
    const double largest = -2.0 * sq * std::cos((theta + 2.0 * kPi) / 3.0) - p3;
    const double smallest = -2.0 * sq * std::cos(theta / 3.0) - p3;
    x1 = std::fabs(largest) >= std::fabs(smallest) ? largest : smallest;
  } else {
    const double A = -std::copysign(std::cbrt(std::fabs(R) + std::sqrt(R2 - Q3)), R);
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
  const double e2 = rel(f.b1 + f.b2 + f.a1 * f.a2 - b,
                        std::fabs(b) + std::fabs(f.b1) + std::fabs(f.b2) + std::fabs(f.a1 * f.a2));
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
  add_quadratic_roots(best.a1, best.b1, s, 4, out);
  add_quadratic_roots(best.a2, best.b2, s, 4, out);
}

// ---- driver ----------------------------------------------------------------------------------------------------

void polish(const Coeffs& c, int n, double& x) noexcept {
  Eval e = evaluate(c, n, x);
  for (int it = 0; it < kMaxPolishIterations && e.p != 0.0; ++it) {
    if (e.dp == 0.0) return;
    const double step = e.p / e.dp;
    const double next = x - step;
    const Eval en = evaluate(c, n, next);
    if (!(std::fabs(en.p) < std::fabs(e.p))) return;  // at the rounding floor
    x = next;
    e = en;
    if (std::fabs(step) <= kEps * std::fabs(x)) return;
  }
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
    // x = 2^K y with 2^K about the largest root (|c_k / c_n|^(1/(n-k)) bound); then divide by 2^(e_n + nK) so the
    // leading coefficient lies in [1, 2) and every |s_k| < 16. All of it exact (powers of two).
    const int en = binary_exponent(c[n]);
    int K = std::numeric_limits<int>::min();
    for (int k = 0; k < n; ++k) {  // bounded: n <= kMaxPolynomialDegree
      if (c[k] != 0.0) {
        const int kk = floor_div(binary_exponent(c[k]) - en, n - k);
        if (kk > K) K = kk;
      }
    }
    Coeffs s{};
    for (int k = 0; k <= n; ++k) s[k] = times_pow2(c[k], K * (k - n) - en);  // bounded: n <= kMaxPolynomialDegree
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
  sort_ascending(result.roots);
  return result;
}

}  // namespace

PolynomialRoots solve_quartic(double a4, double a3, double a2, double a1, double a0) noexcept {
  return solve(Coeffs{a0, a1, a2, a3, a4}, 4);
}

PolynomialRoots solve_cubic(double a3, double a2, double a1, double a0) noexcept {
  return solve(Coeffs{a0, a1, a2, a3, 0.0}, 3);
}

PolynomialRoots solve_quadratic(double a2, double a1, double a0) noexcept {
  return solve(Coeffs{a0, a1, a2, 0.0, 0.0}, 2);
}

}  // namespace pavise
