#pragma once
//! @file portable_math.hpp
//! Elementary functions that return the same bits on every IEEE-754 binary64 target (x86-64 and aarch64 with glibc,
//! Cortex-M7 with newlib, ...). libm's sin, cos, atan2, asin and acos are not correctly rounded and differ between
//! libcs (and between glibc's run-time selected variants) in the last bit; anything that goes into a digest or
//! decides a branch must not depend on that. These use only +, -, *, /, std::sqrt (correctly rounded by IEEE 754)
//! and exact operations (comparisons, copysign, fabs, exact power-of-two scaling, integer conversion of exact
//! values), never a fused multiply-add (the runtime builds with -ffp-contract=off). Method and measurements:
//! docs/portable_math.md.
//!
//! Accuracy, measured against x86-64 long double (sinl, cosl, atan2l, asinl, acosl) over 10^7 seeded random
//! arguments per function plus edge cases (tests/test_portable_math.cpp --cases=10000000): see each brief. Finite
//! inputs follow the std functions' semantics, including signed zeros and atan2's special cases; NaN input, sin/cos
//! of +-Inf or beyond kMaxTrigArgument and asin/acos outside [-1, 1] give a quiet NaN. No heap, no loops, no
//! errno, no floating-point environment access.

namespace pavise {
namespace pm {

//! Largest |x| [rad] that sin, cos and sincos reduce (Cody-Waite with pi/2 carried to 152 bits: the integer
//! multiple k of pi/2 stays below 2^20, so k times each 33-bit part of pi/2 is exact). Beyond it they return NaN.
inline constexpr double kMaxTrigArgument = 1.0e6;

//! sin(x), x [rad], |x| <= kMaxTrigArgument (else NaN). Max error 0.76 ulp measured.
double sin(double x) noexcept;
//! cos(x), x [rad], |x| <= kMaxTrigArgument (else NaN). Max error 0.77 ulp measured.
double cos(double x) noexcept;
//! sin(x) and cos(x) from one range reduction; bit-identical to pm::sin(x) and pm::cos(x). Either pointer may be
//! null.
void sincos(double x, double* s, double* c) noexcept;
//! The angle [rad] in [-pi, pi] of the point (x, y), with std::atan2's quadrant rules and special cases (signed
//! zeros, infinities). Max error 0.502 ulp measured.
double atan2(double y, double x) noexcept;
//! asin(x) [rad] in [-pi/2, pi/2] for x in [-1, 1] (else NaN). Max error 0.501 ulp measured.
double asin(double x) noexcept;
//! acos(x) [rad] in [0, pi] for x in [-1, 1] (else NaN). Max error 0.501 ulp measured.
double acos(double x) noexcept;

}  // namespace pm
}  // namespace pavise
