// predict_landing with decoded throws (fuzz_input.hpp). Besides crashes and sanitizer reports, checks the answer
// against the parabola itself: the landing point is on the sphere and is where the object is at that time, no
// sampled instant before it is inside the sphere, on_cap agrees with the angle, and a reported miss is never
// deep inside the sphere at a sampled instant.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <pavise/landing.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

//! Instants sampled on (0, time) (or on (0, kMissHorizon) for a miss).
constexpr int kSamples = 64;
//! [s] horizon over which a reported miss is sampled.
constexpr double kMissHorizon = 10.0;

pavise::Vec3 position_at(const pavise::ObjectState& s, double t) {
  return s.position + s.velocity * t - pavise::Vec3(0.0, 0.0, 0.5 * pavise::kGravity * t * t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pavise_fuzz::Reader in(data, size);
  const pavise::ObjectState s = pavise_fuzz::read_object(in);
  const pavise::SphericalCap cap = pavise::default_surface();
  const pavise::LandingPrediction l = pavise::predict_landing(s);
  const bool valid = s.position.allFinite() && s.velocity.allFinite() &&
                     s.position.norm() <= pavise::kMaxPositionNorm && s.velocity.norm() <= pavise::kMaxSpeed;
  if (!valid) {
    require(l.status == Status::kInvalidInput && !l.has_landing);
    return 0;
  }
  require(l.status == Status::kOk || l.status == Status::kOutsideCap || l.status == Status::kMissesSphere ||
          l.status == Status::kStartsInside);
  require(l.has_landing == (l.status == Status::kOk || l.status == Status::kOutsideCap));
  require(std::isfinite(l.time) && l.point.allFinite() && l.velocity.allFinite() && std::isfinite(l.angle));
  // Length scale of the problem, for relative tolerances.
  const double scale = 1.0 + s.position.norm() + s.velocity.norm() * (1.0 + l.time) + l.time * l.time * 10.0;
  if (l.has_landing) {
    require(l.time > 0.0);
    require((l.point - position_at(s, l.time)).norm() <= 1e-9 * scale);
    require((l.velocity - (s.velocity - pavise::Vec3(0.0, 0.0, pavise::kGravity * l.time))).norm() <= 1e-9 * scale);
    require(std::fabs((l.point - cap.centre).norm() - cap.radius) <= 1e-7 * scale);
    require(l.on_cap == (l.status == Status::kOk));
    require(std::fabs(l.angle - pavise::cap_angle(cap, l.point)) <= 1e-12);
    require(l.on_cap == (l.angle <= cap.half_angle));
  }
  if (l.status == Status::kStartsInside) return 0;
  // Before the landing (or over the horizon for a miss) the object is not inside the sphere.
  const double horizon = l.has_landing ? l.time : kMissHorizon;
  for (int k = 1; k < kSamples; ++k) {  // bounded: kSamples
    const double t = horizon * k / kSamples;
    const double d = (position_at(s, t) - cap.centre).norm();
    require(d >= cap.radius - 1e-6 * scale);
  }
  return 0;
}
