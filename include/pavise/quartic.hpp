#pragma once
//! @file quartic.hpp
//! Real roots of polynomials of degree <= 4 with double coefficients: allocation-free, exception-free, bounded
//! work. Algorithm, tolerances and the multiplicity convention: docs/landing.md ("Quartic solver").
//!
//! Contract, in short:
//! - roots are sorted ascending; a real root of multiplicity m is reported m times (a double root twice);
//! - a numerically double root (a complex pair whose imaginary part the rounding of the coefficients cannot tell
//!   from zero, i.e. |p| at the nearby stationary point is below kDoubleRootBackwardTolerance * sum|a_k||x|^k) is
//!   reported as a real double root, so rounding never makes a real double root vanish; a well-separated pair
//!   with |Im z| > ~1e-7 |z| is never reported (ill-conditioned clusters: see docs/landing.md);
//! - zero leading coefficients lower the degree; the zero polynomial and non-zero constants have no roots;
//! - NaN or Inf coefficients give Status::kInvalidInput and no roots;
//! - roots whose magnitude exceeds the double range cannot be represented: they are counted in `unrepresentable`,
//!   not reported. Groups of roots whose magnitudes differ by 2^64 or more are solved apart, each on its own scale,
//!   so widely spread roots keep their relative accuracy;
//! - only +, -, *, / and sqrt are used (no libm transcendentals): the same bits on x86-64 and aarch64.

#include <pavise/fixed_vector.hpp>
#include <pavise/status.hpp>

namespace pavise {

//! Highest polynomial degree the solvers accept.
inline constexpr int kMaxPolynomialDegree = 4;

//! Backward-error level [relative] below which a near-real complex pair counts as a real double root.
inline constexpr double kDoubleRootBackwardTolerance = 16.0 * 2.220446049250313e-16;

//! The real roots of a polynomial. Footprint: 4 doubles + 3 words.
struct PolynomialRoots {
  Status status = Status::kOk;  //!< kOk, or kInvalidInput for NaN/Inf coefficients
  int degree = -1;              //!< degree after dropping zero leading coefficients (-1: zero polynomial)
  int unrepresentable = 0;      //!< real roots beyond +-DBL_MAX, not reported
  FixedVector<double, kMaxPolynomialDegree> roots;  //!< real roots, ascending, with multiplicity
};

//! Real roots of a4 t^4 + a3 t^3 + a2 t^2 + a1 t + a0.
PolynomialRoots solve_quartic(double a4, double a3, double a2, double a1, double a0) noexcept;

//! Real roots of a3 t^3 + a2 t^2 + a1 t + a0 (same conventions as solve_quartic).
PolynomialRoots solve_cubic(double a3, double a2, double a1, double a0) noexcept;

//! Real roots of a2 t^2 + a1 t + a0 (same conventions as solve_quartic).
PolynomialRoots solve_quadratic(double a2, double a1, double a0) noexcept;

}  // namespace pavise
