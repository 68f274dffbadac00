#include "throws.hpp"

#include <pavise/landing.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hash.hpp"

namespace pavise_host {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

ThrowSampler::ThrowSampler(std::uint64_t seed, ThrowDistribution dist) : state_(seed), dist_(dist) {}

double ThrowSampler::uniform(double lo, double hi) {
  // SplitMix64: tiny, statistically sound for this use, and identical everywhere.
  return lo + (hi - lo) * splitmix64_unit(state_);
}

// Redraws of one kUniformCap throw before giving up (host code; the rate is ~1e-3, docs/protocol.md).
constexpr int kMaxRedraws = 1000;

Throw ThrowSampler::next() {
  if (dist_.landing == LandingMode::kStraightAtRobot) {
    Throw t = straight_at_robot();
    t.index = index_++;
    return t;
  }
  Throw t;
  for (int k = 0; k < kMaxRedraws; ++k) {
    if (uniform_cap(&t)) {
      t.index = index_++;
      return t;
    }
    ++redraws_;
  }
  throw std::runtime_error("ThrowSampler: no valid uniform-cap throw in 1000 draws (check the distribution)");
}

bool ThrowSampler::uniform_cap(Throw* out) {
  Throw& t = *out;
  t = Throw{};
  t.heading = uniform(dist_.heading_min, dist_.heading_max);
  t.speed = uniform(dist_.speed_min, dist_.speed_max);
  // Uniform over the cap's area: cos(angle from the axis) uniform in [cos a, 1]; the angle about the axis uniform
  // over the half with y < 0 (axis +x: y = R sin(theta) cos(psi) < 0 for psi in (pi/2, 3 pi/2)).
  const double cos_theta = uniform(std::cos(dist_.cap_half_angle), 1.0);
  const double psi = uniform(0.5 * kPi, 1.5 * kPi);
  t.pitch = uniform(dist_.pitch_min, dist_.pitch_max);
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  t.aimed_point =
      dist_.centre + dist_.radius * pavise::Vec3(cos_theta, sin_theta * std::cos(psi), sin_theta * std::sin(psi));
  t.height = t.aimed_point.z();
  // The object flies horizontally along -u (u = (cos heading, sin heading): heading 0 is along -x, toward the
  // robot), so the start lies back along +u from the landing point, at the arc's distance from the base_footprint
  // origin: |p_xy + s u| = R, s > 0. The landing point is inside the arc (|p_xy| < R), so exactly one root is
  // positive: s = -p.u + sqrt((p.u)^2 + R^2 - |p_xy|^2).
  const pavise::Vec3 u(std::cos(t.heading), std::sin(t.heading), 0.0);
  const pavise::Vec3 p_xy(t.aimed_point.x(), t.aimed_point.y(), 0.0);
  const double pu = p_xy.dot(u);
  const double r2 = dist_.arc_radius * dist_.arc_radius;
  if (p_xy.squaredNorm() >= r2) return false;  // a surface outside the arc: no start behind it (counted as a redraw)
  const double distance = -pu + std::sqrt(pu * pu + r2 - p_xy.squaredNorm());
  const pavise::Vec3 start_xy = p_xy + distance * u;
  t.azimuth = std::atan2(start_xy.y(), start_xy.x());
  t.aimed_time = distance / t.speed;
  const double vz_arrival = t.speed * std::tan(t.pitch);
  const double vz0 = vz_arrival + dist_.gravity * t.aimed_time;
  const double z0 = t.height - vz0 * t.aimed_time + 0.5 * dist_.gravity * t.aimed_time * t.aimed_time;
  t.start.position = start_xy + pavise::Vec3(0.0, 0.0, z0);
  t.start.velocity = -t.speed * u + pavise::Vec3(0.0, 0.0, vz0);
  t.aimed_velocity = -t.speed * u + pavise::Vec3(0.0, 0.0, vz_arrival);
  // The chosen point must be where the object first enters the sphere (a steep parabola can cut the sphere
  // earlier, or come from inside it); the runtime's prediction is the judge, to 1 um.
  pavise::SphericalCap sphere = pavise::default_surface();
  sphere.centre = dist_.centre;
  sphere.radius = dist_.radius;
  sphere.half_angle = dist_.cap_half_angle;
  const pavise::LandingPrediction l = pavise::predict_landing(t.start, sphere);
  return l.has_landing && (l.point - t.aimed_point).norm() < 1e-6;
}

Throw ThrowSampler::straight_at_robot() {
  Throw t;
  t.azimuth = uniform(dist_.azimuth_min, dist_.azimuth_max);
  t.heading = t.azimuth;  // straight at the robot: the flight is along -u, u toward the start
  t.speed = uniform(dist_.speed_min, dist_.speed_max);
  t.height = uniform(dist_.height_min, dist_.height_max);
  t.pitch = uniform(dist_.pitch_min, dist_.pitch_max);

  // The object flies straight at the robot: horizontally along -u, u the unit vector toward the start point.
  const pavise::Vec3 u(std::cos(t.azimuth), std::sin(t.azimuth), 0.0);
  // Arrival point: on the ray rho * u at the aimed height, on the sphere, the outer intersection (the one an
  // object coming from the arc meets first): |rho u + (0,0,h) - c|^2 = R^2, a quadratic in rho.
  const pavise::Vec3 w = pavise::Vec3(0.0, 0.0, t.height) - dist_.centre;
  const double b = u.dot(w);
  const double c = w.squaredNorm() - dist_.radius * dist_.radius;
  const double disc = b * b - c;  // > 0 for heights within the sphere's vertical extent, which 0.4..1.6 m is
  const double rho = -b + std::sqrt(disc);
  t.aimed_point = rho * u + pavise::Vec3(0.0, 0.0, t.height);

  // Simulate backward from the arrival: horizontal speed constant, vertical under gravity.
  t.aimed_time = (dist_.arc_radius - rho) / t.speed;
  const double vz_arrival = t.speed * std::tan(t.pitch);
  const double vz0 = vz_arrival + dist_.gravity * t.aimed_time;
  const double z0 = t.height - vz0 * t.aimed_time + 0.5 * dist_.gravity * t.aimed_time * t.aimed_time;
  t.start.position = dist_.arc_radius * u + pavise::Vec3(0.0, 0.0, z0);
  t.start.velocity = -t.speed * u + pavise::Vec3(0.0, 0.0, vz0);
  t.aimed_velocity = -t.speed * u + pavise::Vec3(0.0, 0.0, vz_arrival);
  return t;
}

std::vector<Throw> ThrowSampler::take(std::size_t n) {
  std::vector<Throw> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(next());
  return out;
}

pavise::Vec3 object_position(const pavise::ObjectState& start, double t) {
  return start.position + start.velocity * t - pavise::Vec3(0.0, 0.0, 0.5 * pavise::kGravity * t * t);
}

}  // namespace pavise_host
