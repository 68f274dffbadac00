#include "throws.hpp"

#include <pavise/landing.hpp>

#include <cmath>

#include "hash.hpp"

namespace pavise_host {

ThrowSampler::ThrowSampler(std::uint64_t seed, ThrowDistribution dist) : state_(seed), dist_(dist) {}

double ThrowSampler::uniform(double lo, double hi) {
  // SplitMix64: tiny, statistically sound for this use, and identical everywhere.
  return lo + (hi - lo) * splitmix64_unit(state_);
}

Throw ThrowSampler::next() {
  Throw t;
  t.index = index_++;
  t.azimuth = uniform(dist_.azimuth_min, dist_.azimuth_max);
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
