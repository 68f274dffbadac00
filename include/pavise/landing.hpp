#pragma once
//! @file landing.hpp
//! Where and when a thrown object (point mass, gravity only) first enters the protective sphere, and whether that
//! point lies on the protective cap: eq. (1)-(4) of the paper. Interpretation and contract: docs/landing.md.

#include <array>
#include <pavise/status.hpp>
#include <pavise/types.hpp>

namespace pavise {

inline constexpr double kGravity = 9.81;            //!< [m/s^2], acting along -z of base_footprint
inline constexpr double kMaxPositionNorm = 1.0e3;   //!< [m] larger |position| is kInvalidInput (far beyond sensing)
inline constexpr double kMaxSpeed = 1.0e3;          //!< [m/s] larger |velocity| is kInvalidInput (no shield blocks it)
inline constexpr double kMaxSurfaceRadius = 1.0e2;  //!< [m] larger sphere radius is kInvalidSurface
inline constexpr double kAxisNormTolerance =
    1.0e-9;  //!< allowed | |axis| - 1 | of the cap axis (it is never normalised)
//! [m] an object whose distance to the sphere is at most this at t = 0 counts as "on the surface"; it then
//! starts inside when it moves inward (or tangentially with gravity pulling it in), otherwise it is tracked until
//! it re-enters.
inline constexpr double kOnSurfaceTolerance = 1.0e-9;

//! The protective surface: the part of the sphere |p - centre| = radius within half_angle of axis (eq. 1).
struct SphericalCap {
  Vec3 centre = Vec3::Zero();  //!< [m], base_footprint
  double radius = 0.0;         //!< [m], in (0, kMaxSurfaceRadius]
  Vec3 axis = Vec3::UnitX();   //!< unit vector, base_footprint
  double half_angle = 0.0;     //!< [rad], in (0, pi]
};

//! The paper's surface, eq. (5) read with x_org = -0.7: centre (-0.7, 0, 0.9), radius 1.56, 0.4 rad about +x.
inline SphericalCap default_surface() noexcept {
  SphericalCap s;
  s.centre = Vec3(-0.7, 0.0, 0.9);
  s.radius = 1.56;
  s.axis = Vec3::UnitX();
  s.half_angle = 0.4;
  return s;
}

//! kOk, or kInvalidSurface for non-finite fields, radius outside (0, kMaxSurfaceRadius], |centre| above
//! kMaxPositionNorm, an axis not of unit length (kAxisNormTolerance), or half_angle outside (0, pi].
Status validate_surface(const SphericalCap& surface) noexcept;

//! Angle [rad] between (point - centre) and the cap axis; 0 when point == centre.
double cap_angle(const SphericalCap& surface, const Vec3& point) noexcept;

//! f(t) = |p(t) - centre|^2 - radius^2 = q[4] t^4 + q[3] t^3 + q[2] t^2 + q[1] t + q[0] (eq. 3, r^2 moved left):
//! q4 = g^2/4, q3 = -g vz, q2 = |v|^2 - g (z0 - zc), q1 = 2 (p0 - c).v, q0 = |p0 - c|^2 - r^2.
std::array<double, 5> landing_quartic(const ObjectState& state, const SphericalCap& surface) noexcept;

//! Result of predict_landing. Footprint: 8 doubles + 2 words.
struct LandingPrediction {
  Status status = Status::kInvalidInput;  //!< kOk (lands on the cap), kOutsideCap, kMissesSphere, kStartsInside, misuse
  bool has_landing = false;               //!< true for kOk and kOutsideCap: time/point/velocity are valid
  double time = 0.0;                      //!< [s] first t > 0 at which the object enters the sphere
  Vec3 point = Vec3::Zero();              //!< [m] position at `time` (on the sphere)
  Vec3 velocity = Vec3::Zero();           //!< [m/s] velocity at `time`
  bool on_cap = false;                    //!< cap_angle(point) <= half_angle (eq. 4)
  double angle = 0.0;                     //!< [rad] cap_angle of the landing point
};

//! First entry of the parabola p(t) = p0 + v t - g/2 t^2 e_z into the sphere of `surface` for t > 0.
//! Validation order: surface (kInvalidSurface), then state (kInvalidInput: NaN/Inf, |p0| > kMaxPositionNorm,
//! |v| > kMaxSpeed). Never returns NaN or Inf for valid input; bounded work.
LandingPrediction predict_landing(const ObjectState& state, const SphericalCap& surface) noexcept;

//! predict_landing on default_surface().
LandingPrediction predict_landing(const ObjectState& state) noexcept;

}  // namespace pavise
