// Portable elementary functions (pavise::pm) against x86-64 long double (sinl, cosl, atan2l, asinl, acosl: 64-bit
// significands, so the reference's own error is ~2^-11 of a double ulp). Errors are in ulps of the double nearest
// the reference. Sizes: --cases=N (the main random set of each suite; the extra sets scale with it), --seed=S.
//   build/native/tests/test_portable_math --cases=10000000      (the figures in docs/portable_math.md)
// Bars: kMaxUlp below (the measured maxima are printed). Also: std semantics of every special case (compared bit for
// bit with glibc, whose special values are the correctly rounded constants), odd symmetry, sincos == (sin, cos) bit
// for bit, NaN outside the domain, and sane output for arbitrary bit patterns.
#include <pavise/portable_math.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

namespace {

namespace pm = pavise::pm;

constexpr double kPi = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long double kPiL = 3.141592653589793238462643383279502884L;

//! The bar for every function [ulp]: faithful rounding. The implementation is designed for ~0.5 ulp on atan2, asin
//! and acos and < 0.9 ulp on sin and cos (docs/portable_math.md).
constexpr double kMaxUlp = 1.0;

static_assert(sizeof(long double) > sizeof(double), "the reference needs x86-64's 80-bit long double");

// The spacing of doubles at |ref| (binade [2^(e-1), 2^e) -> 2^(e-53); subnormals 2^-1074).
long double ulp_of(long double ref) {
  const long double a = std::fabs(ref);
  if (a < 0x1p-1022L) return 0x1p-1074L;
  int e = 0;
  (void)std::frexp(a, &e);
  return std::ldexp(1.0L, e - 53);
}

double ulp_error(double got, long double ref) {
  if (std::isnan(got)) return kInf;
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp_of(ref));
}

struct MaxError {
  const char* name;
  double max = 0.0;
  double at_a = 0.0;
  double at_b = 0.0;
  std::size_t count = 0;
  void add(double err, double a, double b = 0.0) {
    ++count;
    if (err > max) {
      max = err;
      at_a = a;
      at_b = b;
    }
  }
  void report_and_check() const {
    std::printf("  %-6s max error %.4f ulp over %zu arguments (at %.17g, %.17g)\n", name, max, count, at_a, at_b);
    EXPECT_LE(max, kMaxUlp) << name << " at " << at_a << ", " << at_b;
  }
};

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

bool same_bits(double a, double b) { return bits(a) == bits(b); }

// Evaluates sin, cos and sincos at x and records their errors; sincos must match sin and cos bit for bit.
void check_trig(double x, MaxError& es, MaxError& ec, std::size_t& sincos_mismatches) {
  double s = 0.0, c = 0.0, ss = 0.0, cc = 0.0;
  {
    pavise_test::NoHeapScope no_heap;
    s = pm::sin(x);
    c = pm::cos(x);
    pm::sincos(x, &ss, &cc);
  }
  if (!same_bits(s, ss) || !same_bits(c, cc)) ++sincos_mismatches;
  const long double xl = x;
  es.add(ulp_error(s, std::sin(xl)), x);
  ec.add(ulp_error(c, std::cos(xl)), x);
}

TEST(PortableMath, SinCosWithinOneUlp) {
  const std::size_t n = pavise_test::cases(500000);
  std::mt19937_64 rng(pavise_test::seed() ^ 0x5151u);
  MaxError es{"sin"}, ec{"cos"};
  std::size_t mismatches = 0;
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  // The joint-angle range and beyond: [-4 pi, 4 pi].
  for (std::size_t i = 0; i < n; ++i) check_trig(uniform(-4.0 * kPi, 4.0 * kPi), es, ec, mismatches);
  // Larger arguments: [-1e5, 1e5] and up to the reduction bound.
  for (std::size_t i = 0; i < n / 10 + 1; ++i) check_trig(uniform(-1.0e5, 1.0e5), es, ec, mismatches);
  for (std::size_t i = 0; i < n / 100 + 1; ++i)
    check_trig(uniform(-pm::kMaxTrigArgument, pm::kMaxTrigArgument), es, ec, mismatches);
  // Log-uniform magnitudes from 2^-40 to the bound, both signs (small arguments and every binade the reduction sees).
  for (std::size_t i = 0; i < n / 10 + 1; ++i) {
    double x = std::ldexp(uniform(1.0, 2.0), static_cast<int>(uniform(-40.0, 19.99)));
    if (x > pm::kMaxTrigArgument) x *= 0.5;
    check_trig(uniform(0.0, 1.0) < 0.5 ? -x : x, es, ec, mismatches);
  }
  // The hardest reductions: the doubles nearest k pi/2 and their neighbours (the remainder is a few ulps of x).
  for (std::size_t i = 0; i < n / 20 + 1; ++i) {
    const long double k = i < 4000 ? static_cast<long double>(i + 1) : std::floor(uniform(1.0, 636000.0));
    double x = static_cast<double>(k * (kPiL / 2));
    for (int j = 0; j < 3; ++j) x = std::nextafter(x, -kInf);
    for (int j = 0; j < 7; ++j) {  // the nearest double and three neighbours on each side, both signs
      check_trig(x, es, ec, mismatches);
      check_trig(-x, es, ec, mismatches);
      x = std::nextafter(x, kInf);
    }
  }
  es.report_and_check();
  ec.report_and_check();
  EXPECT_EQ(mismatches, 0u) << "sincos differs from sin/cos";
}

TEST(PortableMath, Atan2WithinOneUlp) {
  const std::size_t n = pavise_test::cases(500000);
  std::mt19937_64 rng(pavise_test::seed() ^ 0xa7a2u);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  MaxError e{"atan2"};
  auto check = [&](double y, double x) {
    double got = 0.0;
    {
      pavise_test::NoHeapScope no_heap;
      got = pm::atan2(y, x);
    }
    e.add(ulp_error(got, std::atan2(static_cast<long double>(y), static_cast<long double>(x))), y, x);
  };
  // Unit-scale points in all four quadrants.
  for (std::size_t i = 0; i < n; ++i) check(uniform(-1.0, 1.0), uniform(-1.0, 1.0));
  // Independent magnitudes 10^-8 .. 10^8 (ratios from tiny to huge), random signs.
  for (std::size_t i = 0; i < n; ++i) {
    const double y = std::copysign(std::pow(10.0, uniform(-8.0, 8.0)), uniform(-1.0, 1.0));
    const double x = std::copysign(std::pow(10.0, uniform(-8.0, 8.0)), uniform(-1.0, 1.0));
    check(y, x);
  }
  // Nearly equal magnitudes (the breakpoints near pi/4, 3pi/4) and ratios near every table breakpoint i/16.
  for (std::size_t i = 0; i < n / 10 + 1; ++i) {
    const double x = uniform(0.5, 2.0);
    const double r = std::floor(uniform(0.0, 17.0)) / 16.0 + uniform(-1e-3, 1e-3);
    check(x * r, x);
    check(x, -x * r);
  }
  // The whole exponent range: common scale 2^-1000 .. 2^1000, ratios down to 2^-60.
  for (std::size_t i = 0; i < n / 10 + 1; ++i) {
    const int s = static_cast<int>(uniform(-1000.0, 1000.0));
    const double y = std::ldexp(uniform(-1.0, 1.0), s);
    const double x = std::ldexp(uniform(-1.0, 1.0), s + static_cast<int>(uniform(-60.0, 60.0)));
    check(y, x);
  }
  // Subnormal and tiny ratios.
  check(4.9e-324, 1.0);
  check(1.0e-300, 1.0e300);
  check(1.0e-300, -1.0e300);
  check(1.0e300, 1.0e-300);
  check(2.2250738585072014e-308, 3.0);
  e.report_and_check();
}

TEST(PortableMath, AsinAcosWithinOneUlp) {
  const std::size_t n = pavise_test::cases(500000);
  std::mt19937_64 rng(pavise_test::seed() ^ 0xa5c0u);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  MaxError es{"asin"}, ec{"acos"};
  auto check = [&](double x) {
    double s = 0.0, c = 0.0;
    {
      pavise_test::NoHeapScope no_heap;
      s = pm::asin(x);
      c = pm::acos(x);
    }
    es.add(ulp_error(s, std::asin(static_cast<long double>(x))), x);
    ec.add(ulp_error(c, std::acos(static_cast<long double>(x))), x);
  };
  for (std::size_t i = 0; i < n; ++i) check(uniform(-1.0, 1.0));
  // Dense near +-1: 1 - 10^-u, u in [0, 16], and the last 2000 doubles below 1.
  for (std::size_t i = 0; i < n / 2 + 1; ++i) {
    const double x = 1.0 - std::pow(10.0, -uniform(0.0, 16.0));
    check(x);
    check(-x);
  }
  double x = 1.0;
  for (int i = 0; i < 2000; ++i) {
    check(x);
    check(-x);
    x = std::nextafter(x, 0.0);
  }
  // Dense near 0: 10^-u, u in [0, 20], both signs; the subnormals.
  for (std::size_t i = 0; i < n / 2 + 1; ++i) {
    const double v = std::pow(10.0, -uniform(0.0, 20.0));
    check(v);
    check(-v);
  }
  check(4.9e-324);
  check(-2.2250738585072014e-308);
  es.report_and_check();
  ec.report_and_check();
}

// Special values, bit for bit against glibc (its results there are exact or the correctly rounded constants).
TEST(PortableMath, SpecialCasesMatchStd) {
  const double zeros[] = {0.0, -0.0};
  const double values[] = {0.0, -0.0, 1.0, -1.0, 2.5, -2.5, 1e-310, -1e-310, 1e300, -1e300, kInf, -kInf};
  int failures = 0;
  for (double y : values) {
    for (double x : values) {
      double got = 0.0;
      {
        pavise_test::NoHeapScope no_heap;
        got = pm::atan2(y, x);
      }
      const double want = std::atan2(y, x);
      const bool special = y == 0.0 || x == 0.0 || std::isinf(x) || std::isinf(y);
      if (special) {
        EXPECT_TRUE(same_bits(got, want)) << "atan2(" << y << ", " << x << ") = " << got << ", std " << want;
        failures += same_bits(got, want) ? 0 : 1;
      }
    }
  }
  EXPECT_EQ(failures, 0);
  for (double z : zeros) {
    EXPECT_TRUE(same_bits(pm::sin(z), z));
    EXPECT_TRUE(same_bits(pm::asin(z), z));
    EXPECT_EQ(pm::cos(z), 1.0);
    EXPECT_EQ(pm::acos(z), kPi / 2);
    double s = 1.0, c = 0.0;
    pm::sincos(z, &s, &c);
    EXPECT_TRUE(same_bits(s, z));
    EXPECT_EQ(c, 1.0);
  }
  EXPECT_EQ(pm::asin(1.0), kPi / 2);
  EXPECT_EQ(pm::asin(-1.0), -kPi / 2);
  EXPECT_TRUE(same_bits(pm::acos(1.0), 0.0));
  EXPECT_EQ(pm::acos(-1.0), kPi);
  EXPECT_TRUE(same_bits(pm::sin(1e-310), 1e-310));
  EXPECT_TRUE(same_bits(pm::asin(-1e-310), -1e-310));
  pm::sincos(1.0, nullptr, nullptr);  // null outputs are allowed
}

TEST(PortableMath, NaNOutsideTheDomain) {
  const double bad_trig[] = {kNaN, kInf, -kInf, std::nextafter(pm::kMaxTrigArgument, kInf), -2.0e6, 1e300};
  for (double x : bad_trig) {
    EXPECT_TRUE(std::isnan(pm::sin(x))) << x;
    EXPECT_TRUE(std::isnan(pm::cos(x))) << x;
    double s = 0.0, c = 0.0;
    pm::sincos(x, &s, &c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << x;
  }
  EXPECT_FALSE(std::isnan(pm::sin(pm::kMaxTrigArgument)));
  EXPECT_FALSE(std::isnan(pm::cos(-pm::kMaxTrigArgument)));
  const double bad_inverse[] = {kNaN, std::nextafter(1.0, 2.0), -std::nextafter(1.0, 2.0), 2.0, kInf, -kInf};
  for (double x : bad_inverse) {
    EXPECT_TRUE(std::isnan(pm::asin(x))) << x;
    EXPECT_TRUE(std::isnan(pm::acos(x))) << x;
  }
  EXPECT_TRUE(std::isnan(pm::atan2(kNaN, 1.0)));
  EXPECT_TRUE(std::isnan(pm::atan2(1.0, kNaN)));
  EXPECT_TRUE(std::isnan(pm::atan2(kNaN, kNaN)));
}

// sin, asin and atan2 (in y) are odd, cos is even: bit for bit, since every step rounds symmetrically.
TEST(PortableMath, SymmetriesHoldBitForBit) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0x5e11u);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const std::size_t n = pavise_test::cases(500000) / 10 + 1;
  std::size_t broken = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = uniform(0.0, 1.0e4), v = uniform(0.0, 1.0), y = uniform(-5.0, 5.0), w = uniform(-5.0, 5.0);
    pavise_test::NoHeapScope no_heap;
    broken += same_bits(pm::sin(-x), -pm::sin(x)) ? 0 : 1;
    broken += same_bits(pm::cos(-x), pm::cos(x)) ? 0 : 1;
    broken += same_bits(pm::asin(-v), -pm::asin(v)) ? 0 : 1;
    broken += same_bits(pm::atan2(-y, w), -pm::atan2(y, w)) ? 0 : 1;
  }
  EXPECT_EQ(broken, 0u);
}

// Arbitrary bit patterns (NaN payloads, subnormals, huge values): every result is NaN or within the function's range,
// and no input traps or hangs.
TEST(PortableMath, ArbitraryBitPatternsGiveSaneResults) {
  std::mt19937_64 rng(pavise_test::seed() ^ 0xb175u);
  const std::size_t n = pavise_test::cases(500000) / 4 + 1;
  std::size_t bad = 0;
  auto as_double = [](std::uint64_t b) {
    double d = 0.0;
    std::memcpy(&d, &b, sizeof d);
    return d;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double a = as_double(rng()), b = as_double(rng());
    pavise_test::NoHeapScope no_heap;
    const double s = pm::sin(a), c = pm::cos(a), t = pm::atan2(a, b), as = pm::asin(a), ac = pm::acos(a);
    const bool trig_ok = std::fabs(a) <= pm::kMaxTrigArgument ? (std::fabs(s) <= 1.0 && std::fabs(c) <= 1.0)
                                                              : (std::isnan(s) && std::isnan(c));
    const bool atan2_ok = std::isnan(a) || std::isnan(b) ? std::isnan(t) : std::fabs(t) <= kPi;
    const bool inverse_ok =
        std::fabs(a) <= 1.0 ? (std::fabs(as) <= kPi / 2 && ac >= 0.0 && ac <= kPi) : (std::isnan(as) && std::isnan(ac));
    bad += (trig_ok && atan2_ok && inverse_ok) ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u);
}

}  // namespace
