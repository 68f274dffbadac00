// Portable elementary functions (pavise::pm): the same bits on every IEEE-754 binary64 target.
//
// Only +, -, *, / and sqrt are used on inexact values; IEEE 754 rounds each of them correctly, so with contraction
// off (-ffp-contract=off on pavise::headers) every target computes the same sequence of roundings. Exact operations
// (comparisons, fabs, copysign, integer conversion of values whose integer part is in range, power-of-two scaling
// that stays normal) complete the set. The error-free transformations below (TwoSum, Dekker's product with
// Veltkamp's split) carry the extra bits that keep the final results within about half an ulp, without an FMA.
//
// Constants: host_tools/scripts/portable_math_constants.py prints every one of them (mpmath, 200 bits). The
// polynomials are truncated Taylor series whose coefficients are the exact rationals 1/n! and 1/(2k+1), each
// written as a quotient the compiler rounds to nearest.
#include <pavise/portable_math.hpp>

#include <cmath>
#include <limits>

namespace pavise {
namespace pm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- error-free transformations --------------------------------------------------------------------------------

struct DD {  // an unevaluated sum hi + lo
  double hi;
  double lo;
};

// a + b = s + e exactly, for any finite a, b (Knuth's TwoSum).
DD two_sum(double a, double b) noexcept {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

// a + b = s + e exactly, when |a| >= |b| or a == 0 (Dekker's Fast2Sum).
DD fast_two_sum(double a, double b) noexcept {
  const double s = a + b;
  return {s, b - (s - a)};
}

// Veltkamp's split: a = hi + lo with hi on 26 bits and lo on 26 bits, exact while |a| < 2^996.
constexpr double kSplitter = 134217729.0;  // 2^27 + 1
DD split(double a) noexcept {
  const double c = kSplitter * a;
  const double hi = c - (c - a);
  return {hi, a - hi};
}

// a * b = p + e exactly (Dekker), when neither the product nor the partial products leave the normal range: the
// callers keep their operands within [2^-60, 2^2] or exactly zero.
DD two_prod(double a, double b) noexcept {
  const double p = a * b;
  const DD as = split(a);
  const DD bs = split(b);
  return {p, ((as.hi * bs.hi - p) + as.hi * bs.lo + as.lo * bs.hi) + as.lo * bs.lo};
}

// (n.hi + n.lo) / (d.hi + d.lo) as a double-double, relative error ~2^-104; d.hi > 0, both in range.
// One division: q = n.hi * (1 / d.hi) is within two ulps of the quotient, and the remainder, formed exactly, corrects
// it.
DD dd_div(DD n, DD d) noexcept {
  const double inv = 1.0 / d.hi;
  const double q = n.hi * inv;
  const DD p = two_prod(q, d.hi);
  // n.hi - p.hi is exact (Sterbenz: p.hi is within a few ulps of n.hi); the rest is the remainder's low-order part.
  const double r = (((n.hi - p.hi) - p.lo) + n.lo) - q * d.lo;
  return fast_two_sum(q, r * inv);
}

// sqrt(s.hi + s.lo) as a double-double (one Newton correction of the correctly rounded sqrt); s.hi >= 0.
DD dd_sqrt(DD s) noexcept {
  const double h = std::sqrt(s.hi);
  if (h == 0.0) return {0.0, 0.0};
  const DD p = two_prod(h, h);
  return fast_two_sum(h, (((s.hi - p.hi) - p.lo) + s.lo) / (2.0 * h));
}

// ---- sin and cos -------------------------------------------------------------------------------------------------

// pi/2 = kPio2Part1 + kPio2Part2 + kPio2Part3 + kPio2Part4 to 7.4e-49: three 33-bit parts (k * part is exact for
// |k| < 2^20) and the rounded tail.
constexpr double kPio2Part1 = 1.5707963267341256;
constexpr double kPio2Part2 = 6.077100506303966e-11;
constexpr double kPio2Part3 = 2.0222662487111665e-21;
constexpr double kPio2Part4 = 8.4784276603689e-32;
constexpr double kTwoOverPi = 0.6366197723675814;
// The double just below pi/4: |x| up to it needs no reduction.
constexpr double kPiOver4 = 0.7853981633974483;
// Below this |x|, sin x rounds to x and cos x to 1 (x^2 / 6 < 2^-56 and x^2 / 2 < 2^-54): returning them directly
// also keeps sin's sign of zero and keeps subnormals away from the kernels.
constexpr double kTrigTiny = 7.450580596923828e-09;  // 2^-27

// sin(hi + lo) for |hi| <= pi/4 + 2e-10 and |lo| <= ulp(hi): Taylor through x^17 (the next term is below 2^-62
// relative); lo enters through sin(hi + lo) ~ sin(hi) + lo cos(hi), cos(hi) ~ 1 - hi^2 / 2.
double sin_kernel(double hi, double lo) noexcept {
  const double z = hi * hi;
  const double s =
      -1.0 / 6.0 +
      z * (1.0 / 120.0 +
           z * (-1.0 / 5040.0 +
                z * (1.0 / 362880.0 +
                     z * (-1.0 / 39916800.0 +
                          z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)))))));
  return hi + (z * hi * s + lo * (1.0 - 0.5 * z));
}

// cos(hi + lo) for |hi| <= pi/4 + 2e-10 and |lo| <= ulp(hi): Taylor through x^18 (the next term is below 2^-67
// relative). hi^2 is carried exactly (Dekker) and 1 - hi^2 / 2 with its rounding error (Fast2Sum), since that is the
// term a rounding would hurt most; lo enters through -lo sin(hi) ~ -lo hi.
double cos_kernel(double hi, double lo) noexcept {
  const DD z2 = two_prod(hi, hi);
  const double z = z2.hi;
  const double c =
      1.0 / 24.0 +
      z * (-1.0 / 720.0 +
           z * (1.0 / 40320.0 +
                z * (-1.0 / 3628800.0 +
                     z * (1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 +
                                                   z * (1.0 / 20922789888000.0 + z * (-1.0 / 6402373705728000.0)))))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double w_err = (1.0 - w) - hz;  // exact: 1 >= hz
  return w + (w_err + (z * z * c - (0.5 * z2.lo + hi * lo)));
}

// x = k pi/2 + (r.hi + r.lo), |r| <= pi/4 + 2e-10, for |x| <= kMaxTrigArgument. Returns k mod 4.
int reduce(double x, DD* r) noexcept {
  if (std::fabs(x) <= kPiOver4) {
    *r = {x, 0.0};
    return 0;
  }
  const double t = x * kTwoOverPi;
  // Nearest integer (ties away from zero; any neighbour would do, the kernels cover |r| slightly beyond pi/4).
  // |t| < 2^20, so the conversion is exact and in range (an int: one instruction on 32-bit targets too).
  const int k = static_cast<int>(t + std::copysign(0.5, t));
  const double kf = static_cast<double>(k);
  // x - k * part1 is exact: k * part1 is exact (20 + 33 bits) and within a factor 2 of x (Sterbenz). k * part2 and
  // k * part3 are exact too; TwoSum keeps what their subtractions round off; the product with the tail rounds, an
  // absolute error below 2^-133. The remainder of a double below 1e6 is far above 2^-80 in magnitude, so r keeps
  // better than 2^-53 relative accuracy even after the worst cancellation.
  const double a = x - kf * kPio2Part1;
  const DD s1 = two_sum(a, -(kf * kPio2Part2));
  const DD s2 = two_sum(s1.hi, -(kf * kPio2Part3));
  const double lo = (s1.lo + s2.lo) - kf * kPio2Part4;
  *r = two_sum(s2.hi, lo);
  return static_cast<int>(static_cast<unsigned>(k) & 3u);  // k mod 4 in 0..3 for negative k too
}

// ---- arctangent ----------------------------------------------------------------------------------------------------

// pi/2 and pi as double-doubles.
constexpr double kPio2Hi = 1.5707963267948966;
constexpr double kPio2Lo = 6.123233995736766e-17;
constexpr double kPiHi = 3.141592653589793;
constexpr double kPiLo = 1.2246467991473532e-16;

// atan(i / 16), i = 0..16, as double-doubles: the breakpoints of the arctangent's argument reduction.
constexpr int kAtanTableLast = 16;
constexpr DD kAtanTable[kAtanTableLast + 1] = {
    {0.0, 0.0},
    {0.06241880999595735, -1.5490756308295046e-18},
    {0.12435499454676144, -3.1253241424539383e-18},
    {0.18534794999569476, 4.180692268843079e-18},
    {0.24497866312686414, 1.0698755618734451e-17},
    {0.3028848683749714, -1.1010827903001369e-17},
    {0.35877067027057225, -2.4623815582638635e-17},
    {0.4124104415973873, -1.587652227770689e-17},
    {0.4636476090008061, 2.2698777452961687e-17},
    {0.5123894603107377, -2.5462781472855804e-17},
    {0.5585993153435624, -5.4556305485916264e-18},
    {0.6022873461349642, 2.950430737228402e-17},
    {0.6435011087932844, 1.5834785051444286e-17},
    {0.6823165548747481, 6.943223671560008e-18},
    {0.7188299996216245, -2.1478388444456983e-17},
    {0.7531512809621944, -2.4256934659182068e-17},
    {0.7853981633974483, 3.061616997868383e-17},
};

// Below this ratio atan(t) is t to within t^2 / 3 < 2^-61 relative; the dd arithmetic is skipped so that subnormal
// ratios never reach Dekker's product (whose error term would underflow).
constexpr double kAtanTiny = 9.313225746154785e-10;  // 2^-30
// Below this |x|, asin x rounds to x (x^2 / 6 < 2^-56): returned directly, which keeps the sign of zero.
constexpr double kAsinTiny = 7.450580596923828e-09;  // 2^-27

// atan2 scales its arguments only outside [kUnscaledLow, kUnscaledHigh]: inside, the smaller argument is at least
// 2^-30 times the larger (else the tiny-ratio path), so every operand of atan_ratio's Dekker products and their
// error terms (down to ~2^-106 times the operands) stays normal and far from overflow.
constexpr double kUnscaledLow = 0x1p-400;
constexpr double kUnscaledHigh = 0x1p400;

// atan(n / d) in [0, pi/2] as a double-double, for n, d >= 0, not both zero, whose hi parts lie in [2^-430, 2^400]
// (or are exactly zero), except when the ratio min/max of the hi parts is below kAtanTiny (then any finite values).
DD atan_ratio(DD n, DD d) noexcept {
  const bool swapped = n.hi > d.hi;  // atan(n / d) = pi/2 - atan(d / n)
  if (swapped) {
    const DD tmp = n;
    n = d;
    d = tmp;
  }
  DD theta;
  const double t0 = n.hi / d.hi;
  if (t0 < kAtanTiny) {
    theta = {t0, 0.0};
  } else {
    // atan(n/d) = atan(c) + atan(u), c = i / 16 the breakpoint nearest t0, u = (n - c d) / (d + c n): one
    // double-double division for both the ratio and the reduction; |u| <= 1/32 (+ an ulp).
    int i = static_cast<int>(t0 * 16.0 + 0.5);
    if (i > kAtanTableLast) i = kAtanTableLast;  // never taken: n.hi <= d.hi, so t0 <= 1
    DD u;
    if (i == 0) {
      u = dd_div(n, d);
    } else {
      const double c = i * 0.0625;
      const DD cd = two_prod(c, d.hi);
      const DD nm = two_sum(n.hi, -cd.hi);
      const DD num = two_sum(nm.hi, nm.lo + ((n.lo - cd.lo) - c * d.lo));
      const DD cn = two_prod(c, n.hi);
      const DD dn = two_sum(d.hi, cn.hi);
      const DD den = fast_two_sum(dn.hi, dn.lo + ((d.lo + cn.lo) + c * n.lo));
      u = dd_div(num, den);
    }
    // atan(u) = u + u^3 P(u^2): Taylor through u^13, the next term below 2^-70 relative.
    const double z = u.hi * u.hi;
    const double p =
        -1.0 / 3.0 + z * (1.0 / 5.0 + z * (-1.0 / 7.0 + z * (1.0 / 9.0 + z * (-1.0 / 11.0 + z * (1.0 / 13.0)))));
    const double tail = u.lo + z * u.hi * p;
    const DD s = two_sum(kAtanTable[i].hi, u.hi);
    theta = fast_two_sum(s.hi, (s.lo + kAtanTable[i].lo) + tail);
  }
  if (swapped) {
    const DD s = two_sum(kPio2Hi, -theta.hi);
    theta = fast_two_sum(s.hi, (s.lo + kPio2Lo) - theta.lo);
  }
  return theta;
}

// pi - theta for theta in [0, pi/2].
DD pi_minus(DD theta) noexcept {
  const DD s = two_sum(kPiHi, -theta.hi);
  return fast_two_sum(s.hi, (s.lo + kPiLo) - theta.lo);
}

// sqrt(1 - a^2) for a in [0, 1] as a double-double: (1 - a)(1 + a) with both factors and their product exact.
DD sqrt_one_minus_square(double a) noexcept {
  const DD u = two_sum(1.0, -a);
  const DD v = two_sum(1.0, a);
  const DD p = two_prod(u.hi, v.hi);
  const DD s = fast_two_sum(p.hi, p.lo + (u.hi * v.lo + u.lo * v.hi));
  return dd_sqrt(s);
}

}  // namespace

// ---- public functions ----------------------------------------------------------------------------------------------

void sincos(double x, double* s, double* c) noexcept {
  double sv = kNaN;
  double cv = kNaN;
  const double ax = std::fabs(x);
  if (ax < kTrigTiny) {
    sv = x;
    cv = 1.0;
  } else if (ax <= kMaxTrigArgument) {  // false for NaN and Inf
    DD r;
    const int q = reduce(x, &r);
    const double sr = sin_kernel(r.hi, r.lo);
    const double cr = cos_kernel(r.hi, r.lo);
    switch (q) {
      case 0:
        sv = sr;
        cv = cr;
        break;
      case 1:
        sv = cr;
        cv = -sr;
        break;
      case 2:
        sv = -sr;
        cv = -cr;
        break;
      default:
        sv = -cr;
        cv = sr;
        break;
    }
  }
  if (s != nullptr) *s = sv;
  if (c != nullptr) *c = cv;
}

double sin(double x) noexcept {
  const double ax = std::fabs(x);
  if (ax < kTrigTiny) return x;
  if (!(ax <= kMaxTrigArgument)) return kNaN;
  DD r;
  const int q = reduce(x, &r);
  const double v = (q & 1) == 0 ? sin_kernel(r.hi, r.lo) : cos_kernel(r.hi, r.lo);
  return q >= 2 ? -v : v;
}

double cos(double x) noexcept {
  const double ax = std::fabs(x);
  if (ax < kTrigTiny) return 1.0;
  if (!(ax <= kMaxTrigArgument)) return kNaN;
  DD r;
  const int q = reduce(x, &r);
  const double v = (q & 1) == 0 ? cos_kernel(r.hi, r.lo) : sin_kernel(r.hi, r.lo);
  return (q == 1 || q == 2) ? -v : v;
}

double atan2(double y, double x) noexcept {
  if (std::isnan(x) || std::isnan(y)) return kNaN;
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const bool x_negative = std::signbit(x);
  double angle = 0.0;  // in [0, pi], the sign of y applied last
  if (ay == 0.0) {
    angle = x_negative ? kPiHi : 0.0;  // atan2(+-0, -0) = +-pi, atan2(+-0, +0) = +-0
  } else if (std::isinf(ay)) {
    if (std::isinf(ax)) {  // +-pi/4 or +-3pi/4
      const DD quarter = {0.5 * kPio2Hi, 0.5 * kPio2Lo};
      const DD theta = x_negative ? pi_minus(quarter) : quarter;
      angle = theta.hi + theta.lo;
    } else {
      angle = kPio2Hi;
    }
  } else if (ax == 0.0) {
    angle = kPio2Hi;
  } else if (std::isinf(ax)) {
    angle = x_negative ? kPiHi : 0.0;
  } else {
    DD theta;
    const double big = ax > ay ? ax : ay;
    const double small = ax > ay ? ay : ax;
    if (small / big < kAtanTiny) {
      theta = atan_ratio({ay, 0.0}, {ax, 0.0});  // the tiny-ratio path: no scaling needed
    } else if (big >= kUnscaledLow && big <= kUnscaledHigh) {
      // Dekker's products of these magnitudes neither overflow nor lose their error terms to underflow: no scaling
      // (the common case; frexp and ldexp are calls into the C library on the Cortex-M7).
      theta = atan_ratio({ay, 0.0}, {ax, 0.0});
    } else {
      // Scale both by the same power of two so that the larger lies in [0.5, 1): exact (the smaller stays above
      // 2^-31, normal) and keeps Dekker's products in range.
      int e = 0;
      (void)std::frexp(big, &e);
      theta = atan_ratio({std::ldexp(ay, -e), 0.0}, {std::ldexp(ax, -e), 0.0});
    }
    if (x_negative) theta = pi_minus(theta);
    angle = theta.hi + theta.lo;
  }
  return std::copysign(angle, y);
}

double asin(double x) noexcept {
  const double a = std::fabs(x);
  if (!(a <= 1.0)) return kNaN;  // also NaN
  if (a < kAsinTiny) return x;
  const DD theta = atan_ratio({a, 0.0}, sqrt_one_minus_square(a));
  return std::copysign(theta.hi + theta.lo, x);
}

double acos(double x) noexcept {
  const double a = std::fabs(x);
  if (!(a <= 1.0)) return kNaN;  // also NaN
  DD theta = atan_ratio(sqrt_one_minus_square(a), {a, 0.0});
  if (std::signbit(x)) theta = pi_minus(theta);
  return theta.hi + theta.lo;
}

}  // namespace pm
}  // namespace pavise
