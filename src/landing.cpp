// Landing prediction: first entry of a ballistic point into the protective sphere (paper eq. 2-4).
//
// The quartic f(t) = |w(t)|^2 - r^2 (w = p - centre) of eq. (3) gives the candidate entry times. The decision
// "enters or not" is not taken from the quartic's root list, because a grazing throw turns the entry into a
// near-double root whose realness rounding can flip. Instead: f has at most three critical points (roots of the
// cubic f'), f is monotone between consecutive ones, and f -> +inf. So the object enters iff f <= 0 at some local
// minimum reached while outside; the entry is then the unique root of f on the monotone stretch before that
// minimum, found by a bracketed Newton iteration started from the quartic root. Every decision hinges on the sign
// of f evaluated geometrically (|w|^2 - r^2, absolute error ~ eps r^2, i.e. ~1e-16 m in distance), so a micron
// (or a nanometre) decides reliably between hit and miss.
#include <cmath>
#include <limits>
#include <pavise/landing.hpp>
#include <pavise/portable_math.hpp>
#include <pavise/quartic.hpp>

#include "detail/fixed_order.hpp"

namespace pavise {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;
//! Bracketed Newton on the entry root: Newton needs a handful, the bisection fallback at most ~60 halvings of a
//! [0, 400 s] bracket down to eps; 100 leaves margin. Hitting it still leaves t inside the (tiny) bracket.
constexpr int kMaxBracketIterations = 100;

// The relative trajectory w(t) = w0 + v t - g/2 t^2 e_z and f(t) = |w|^2 - r^2.
struct Trajectory {
  Vec3 w0;
  Vec3 v;
  double r2;

  Vec3 w(double t) const noexcept {
    Vec3 p = w0 + v * t;
    p.z() -= 0.5 * kGravity * t * t;
    return p;
  }
  Vec3 dw(double t) const noexcept {
    Vec3 d = v;
    d.z() -= kGravity * t;
    return d;
  }
  double f(double t) const noexcept { return detail::squared_norm3(w(t)) - r2; }
  double df(double t) const noexcept { return 2.0 * detail::dot3(w(t), dw(t)); }
  double ddf(double t) const noexcept { return 2.0 * (detail::squared_norm3(dw(t)) - kGravity * w(t).z()); }
};

// Root of f on (lo, hi], where f(lo) > 0 >= f(hi) and f is monotone: Newton from `guess`, bisection whenever a
// step leaves the bracket.
double entry_time(const Trajectory& tr, double lo, double hi, double guess) noexcept {
  double t = (guess > lo && guess <= hi) ? guess : 0.5 * (lo + hi);
  for (int it = 0; it < kMaxBracketIterations; ++it) {
    const double ft = tr.f(t);
    if (ft == 0.0) return t;
    if (ft > 0.0) {
      lo = t;
    } else {
      hi = t;
    }
    const double d = tr.df(t);
    double next = (d != 0.0) ? t - ft / d : hi;
    if (!(next > lo && next <= hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - t) <= 2.0 * kEps * t || hi - lo <= 2.0 * kEps * hi) return next;
    t = next;
  }
  return t;
}

bool finite_vec(const Vec3& v) noexcept { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

Status validate_surface(const SphericalCap& s) noexcept {
  if (!finite_vec(s.centre) || !finite_vec(s.axis) || !std::isfinite(s.radius) || !std::isfinite(s.half_angle)) {
    return Status::kInvalidSurface;
  }
  if (!(s.radius > 0.0 && s.radius <= kMaxSurfaceRadius)) return Status::kInvalidSurface;
  if (!(detail::norm3(s.centre) <= kMaxPositionNorm)) return Status::kInvalidSurface;
  if (!(std::fabs(detail::norm3(s.axis) - 1.0) <= kAxisNormTolerance)) return Status::kInvalidSurface;
  if (!(s.half_angle > 0.0 && s.half_angle <= kPi)) return Status::kInvalidSurface;
  return Status::kOk;
}

double cap_angle(const SphericalCap& surface, const Vec3& point) noexcept {
  const Vec3 w = point - surface.centre;
  // atan2 of |a x w| and a.w: accurate near 0 and pi, unlike acos of the normalised dot product.
  return pm::atan2(detail::norm3(detail::cross3(surface.axis, w)), detail::dot3(surface.axis, w));
}

std::array<double, 5> landing_quartic(const ObjectState& state, const SphericalCap& surface) noexcept {
  const Vec3 w0 = state.position - surface.centre;
  const Vec3& v = state.velocity;
  return {detail::squared_norm3(w0) - surface.radius * surface.radius,  // e - r^2
          2.0 * detail::dot3(w0, v),                                    // d
          detail::squared_norm3(v) - kGravity * w0.z(),                 // c
          -kGravity * v.z(),                                            // b
          0.25 * kGravity * kGravity};                                  // a
}

LandingPrediction predict_landing(const ObjectState& state, const SphericalCap& surface) noexcept {
  LandingPrediction out;
  out.status = validate_surface(surface);
  if (out.status != Status::kOk) return out;
  out.status = Status::kInvalidInput;
  if (!finite_vec(state.position) || !finite_vec(state.velocity)) return out;
  if (!(detail::norm3(state.position) <= kMaxPositionNorm) || !(detail::norm3(state.velocity) <= kMaxSpeed)) return out;

  const double r = surface.radius;
  const Trajectory tr{state.position - surface.centre, state.velocity, r * r};
  const double dist0 = detail::norm3(tr.w0);
  // While "armed" the object is known to be outside, so the next local minimum with f <= 0 is an entry.
  bool armed = true;
  if (dist0 < r - kOnSurfaceTolerance) {
    out.status = Status::kStartsInside;
    return out;
  }
  if (dist0 <= r + kOnSurfaceTolerance) {
    const double radial = detail::dot3(tr.w0, tr.v);
    if (radial < 0.0 || (radial == 0.0 && tr.ddf(0.0) < 0.0)) {
      out.status = Status::kStartsInside;
      return out;
    }
    armed = false;  // leaving the surface: arm once it has been clearly outside (past a local maximum of f)
  }

  const std::array<double, 5> q = landing_quartic(state, surface);
  const PolynomialRoots roots = solve_quartic(q[4], q[3], q[2], q[1], q[0]);
  const PolynomialRoots crit = solve_cubic(4.0 * q[4], 3.0 * q[3], 2.0 * q[2], q[1]);
  // A local minimum this far inside means the object went in from the surface without leaving it first.
  const double inside_threshold = -2.0 * r * kOnSurfaceTolerance;

  double left = 0.0;
  for (std::size_t i = 0; i < crit.roots.size(); ++i) {  // bounded: at most 3 critical points
    const double tc = crit.roots[i];
    if (!(tc > left)) continue;
    const double fc = tr.f(tc);
    if (armed) {
      if (fc <= 0.0) {
        double guess = -1.0;
        for (std::size_t j = 0; j < roots.roots.size(); ++j) {  // bounded: at most 4 roots
          if (roots.roots[j] > left && roots.roots[j] <= tc) {
            guess = roots.roots[j];
            break;
          }
        }
        const double t = entry_time(tr, left, tc, guess);
        out.has_landing = true;
        out.time = t;
        out.point = surface.centre + tr.w(t);
        out.velocity = tr.dw(t);
        out.angle = cap_angle(surface, out.point);
        out.on_cap = out.angle <= surface.half_angle;
        out.status = out.on_cap ? Status::kOk : Status::kOutsideCap;
        return out;
      }
    } else {
      if (fc < inside_threshold) {
        out.status = Status::kStartsInside;
        return out;
      }
      if (fc > 0.0 && tr.ddf(tc) < 0.0) armed = true;
    }
    left = tc;
  }
  out.status = Status::kMissesSphere;
  return out;
}

LandingPrediction predict_landing(const ObjectState& state) noexcept {
  return predict_landing(state, default_surface());
}

}  // namespace pavise
