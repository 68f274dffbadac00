#pragma once
// Seeded throws of the paper's §IV protocol for the runtime tests (the law of host_tools/lib/throws.cpp, restated so
// that these tests stay runtime-only and run under qemu too): SplitMix64 draws, a start 8 m out on the right half
// of the arc, 3..8 m/s horizontal toward the robot, arriving at 0.4..1.6 m height with a pitch of +-50 degrees.
#include <cmath>
#include <cstdint>
#include <pavise/landing.hpp>
#include <pavise/types.hpp>

namespace pavise_test {

//! A §IV throw aimed straight at the robot from azimuth `az` [rad] at `speed` [m/s], crossing the cap's sphere at
//! height `h` [m] with flight-path angle `pitch` [rad] there, started 8 m out: it lands at y = rho sin(az) (y = 0
//! for az = 0, where the arms' halves meet). ThrowRng::next_throw draws its four arguments.
inline pavise::ObjectState protocol_throw(double az, double speed, double h, double pitch) {
  const pavise::Vec3 dir(std::cos(az), std::sin(az), 0.0);
  const pavise::Vec3 w = pavise::Vec3(0.0, 0.0, h) - pavise::Vec3(-0.7, 0.0, 0.9);
  const double b = dir.dot(w), c = w.squaredNorm() - 1.56 * 1.56;
  const double rho = -b + std::sqrt(b * b - c);
  const double T = (8.0 - rho) / speed, g = pavise::kGravity;
  const double vz0 = speed * std::tan(pitch) + g * T;
  pavise::ObjectState o;
  o.position = 8.0 * dir + pavise::Vec3(0.0, 0.0, h - vz0 * T + 0.5 * g * T * T);
  o.velocity = -speed * dir + pavise::Vec3(0.0, 0.0, vz0);
  return o;
}

struct ThrowRng {
  std::uint64_t s;
  //! Uniform in [lo, hi).
  double u(double lo, double hi) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  //! A standard normal draw (Box-Muller from two uniform draws).
  double normal() {
    const double a = u(0x1.0p-53, 1.0), b = u(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(a)) * std::cos(2.0 * M_PI * b);
  }
  pavise::ObjectState next_throw() {
    const double az = u(-0.4, 0.0), speed = u(3.0, 8.0), h = u(0.4, 1.6), pitch = u(-50.0, 50.0) * M_PI / 180.0;
    return protocol_throw(az, speed, h, pitch);
  }
};

//! The object `dt` seconds later on its parabola.
inline pavise::ObjectState advance(const pavise::ObjectState& o, double dt) {
  pavise::ObjectState a;
  a.position = o.position + o.velocity * dt + pavise::Vec3(0.0, 0.0, -0.5 * pavise::kGravity * dt * dt);
  a.velocity = o.velocity + pavise::Vec3(0.0, 0.0, -pavise::kGravity * dt);
  return a;
}

}  // namespace pavise_test
