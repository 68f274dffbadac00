#pragma once
//! @file portable_math.hpp
//! Math functions whose results are the same bits on every target. libm's transcendental functions are not
//! correctly rounded, and implementations differ: cbrt returns different last bits on glibc x86-64, glibc aarch64
//! and newlib (tests/test_crossarch_digest.cpp showed it). Functions here use only IEEE-754 basic operations
//! (+ - * /, each correctly rounded) and exact scaling (frexp/ldexp), so -ffp-contract=off makes them portable.

#include <cfloat>
#include <cmath>

namespace pavise::detail {

//! Newton steps of portable_cbrt: the start is within 1.9 %, and each step roughly squares the relative error
//! (1.9e-2 -> 3.6e-4 -> 1.3e-7 -> 1.7e-14 -> rounding).
inline constexpr int kCbrtNewtonSteps = 5;

//! Real cube root, error <= 1 ulp, identical bits on every IEEE-754 target. NaN, +-0 and +-Inf pass through.
inline double portable_cbrt(double x) noexcept {
  if (!(x == x) || x == 0.0 || std::fabs(x) > DBL_MAX) return x;
  int e = 0;
  const double m = std::frexp(std::fabs(x), &e);  // |x| = m 2^e, m in [0.5, 1); exact
  int r = e % 3;
  if (r < 0) r += 3;
  const double a = std::ldexp(m, r);  // in [0.5, 4); exact
  const int q = (e - r) / 3;          // |x| = a 2^(3q)
  // Quadratic start, within 1.9 % of a^(1/3) on [0.5, 4) (minimax over a grid, rounded coefficients).
  double y = 0.6 + a * (0.43 - 0.047 * a);
  // Newton in correction form: the correction (y - a / y^2) / 3 is tiny near the root, so its own rounding
  // barely matters and the result is within 1 ulp.
  for (int i = 0; i < kCbrtNewtonSteps; ++i) y -= (y - a / (y * y)) / 3.0;
  return std::copysign(std::ldexp(y, q), x);  // exact: the result is a normal number for every finite x
}

}  // namespace pavise::detail
