#pragma once
//! @file fixed_order.hpp
//! 3-vector and 3×3 arithmetic written out in one evaluation order, for the runtime's paths.
//!
//! Why not Eigen's operators: Eigen picks the order of a reduction and whether to fuse a multiply-add by target.
//! Its dot products and norms sum (x² + y²) + z² with SSE2 or NEON packets but x² + (y² + z²) in its scalar code
//! (the Cortex-M7 has no double-precision SIMD), and its NEON products call vfmaq_f64, a fused multiply-add that
//! -ffp-contract=off does not reach. Either changes the last bit of a result, and a last bit can flip a decision
//! (a collision margin, a tie between candidates). These helpers are plain scalar expressions, each sum left to
//! right, so with -ffp-contract=off (set on pavise::headers) every IEEE-754 target computes the same bits.
//! The aarch64 build checks that no runtime object contains a fused multiply-add (test runtime_has_no_fma).

#include <pavise/types.hpp>

#include <cmath>

namespace pavise {
namespace detail {

//! a · b, summed (a0 b0 + a1 b1) + a2 b2.
inline double dot3(const Vec3& a, const Vec3& b) noexcept { return a(0) * b(0) + a(1) * b(1) + a(2) * b(2); }

//! |a|², summed (a0² + a1²) + a2².
inline double squared_norm3(const Vec3& a) noexcept { return a(0) * a(0) + a(1) * a(1) + a(2) * a(2); }

//! |a| (std::sqrt is correctly rounded on every IEEE-754 target).
inline double norm3(const Vec3& a) noexcept { return std::sqrt(squared_norm3(a)); }

//! a × b.
inline Vec3 cross3(const Vec3& a, const Vec3& b) noexcept {
  return Vec3(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}

//! m v.
inline Vec3 mul(const Mat3& m, const Vec3& v) noexcept {
  return Vec3(m(0, 0) * v(0) + m(0, 1) * v(1) + m(0, 2) * v(2), m(1, 0) * v(0) + m(1, 1) * v(1) + m(1, 2) * v(2),
              m(2, 0) * v(0) + m(2, 1) * v(1) + m(2, 2) * v(2));
}

//! mᵀ v (the column dot products of m with v).
inline Vec3 mul_transposed(const Mat3& m, const Vec3& v) noexcept {
  return Vec3(m(0, 0) * v(0) + m(1, 0) * v(1) + m(2, 0) * v(2), m(0, 1) * v(0) + m(1, 1) * v(1) + m(2, 1) * v(2),
              m(0, 2) * v(0) + m(1, 2) * v(1) + m(2, 2) * v(2));
}

//! a b.
inline Mat3 mul(const Mat3& a, const Mat3& b) noexcept {
  Mat3 r;
  for (int j = 0; j < 3; ++j)    // bounded: 3 columns
    for (int i = 0; i < 3; ++i)  // bounded: 3 rows
      r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}

//! a bᵀ.
inline Mat3 mul_transposed(const Mat3& a, const Mat3& b) noexcept {
  Mat3 r;
  for (int j = 0; j < 3; ++j)    // bounded: 3 columns
    for (int i = 0; i < 3; ++i)  // bounded: 3 rows
      r(i, j) = a(i, 0) * b(j, 0) + a(i, 1) * b(j, 1) + a(i, 2) * b(j, 2);
  return r;
}

//! aᵀ b.
inline Mat3 transposed_mul(const Mat3& a, const Mat3& b) noexcept {
  Mat3 r;
  for (int j = 0; j < 3; ++j)    // bounded: 3 columns
    for (int i = 0; i < 3; ++i)  // bounded: 3 rows
      r(i, j) = a(0, i) * b(0, j) + a(1, i) * b(1, j) + a(2, i) * b(2, j);
  return r;
}

//! Column k of a dotted with column l of b.
inline double col_dot(const Mat3& a, int k, const Mat3& b, int l) noexcept {
  return a(0, k) * b(0, l) + a(1, k) * b(1, l) + a(2, k) * b(2, l);
}

}  // namespace detail
}  // namespace pavise
