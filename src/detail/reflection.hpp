#pragma once
//! @file reflection.hpp
//! Private helpers shared by mirror.cpp and motion_check.cpp: the reflection S = diag(1, -1, 1) through the x-z
//! plane of base_footprint (the PR2's mirror plane). Negations only, so they are exact.

#include <pavise/types.hpp>

namespace pavise {
namespace detail {

//! S v [m or unitless].
inline Vec3 reflected(const Vec3& v) noexcept { return Vec3(v(0), -v(1), v(2)); }

//! S R S: entry (r, c) changes sign iff exactly one of r, c is the y index.
inline Mat3 reflected(const Mat3& m) noexcept {
  Mat3 out = m;
  out(0, 1) = -m(0, 1);
  out(1, 0) = -m(1, 0);
  out(1, 2) = -m(1, 2);
  out(2, 1) = -m(2, 1);
  return out;
}

}  // namespace detail
}  // namespace pavise
