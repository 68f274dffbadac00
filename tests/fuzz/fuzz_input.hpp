#pragma once
//! @file fuzz_input.hpp
//! Decoding libFuzzer's bytes into the runtime's documented input space. Raw bytes read as doubles are almost
//! never a valid throw (|position| <= 1000 m, |velocity| <= 1000 m/s) and almost never reach the cap, so nearly
//! every input would stop at invalid_input or misses_sphere. Instead the first byte picks a mode:
//!   kThrowProtocol  a throw of the paper's §IV protocol (azimuth, speed, height, pitch from the bytes)
//!   kThrowAimed     a throw built backwards from a landing point on or near the cap, an incoming direction, a
//!                   speed and a flight time: reaches every part of the cap from every side
//!   kThrowAnywhere  position and velocity anywhere in the documented ranges, magnitudes log-uniform over 10 decades
//!   kRaw            the bytes as doubles (NaN, Inf, subnormals, huge values: the edges of the input space)
//! Every decoder reads the bytes in order and reads zeros past the end, so any byte string is a valid input and
//! short inputs still decode. Seed files for each mode: seed_corpus.cpp.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <pavise/landing.hpp>
#include <pavise/types.hpp>

#include "protocol_throws.hpp"

namespace pavise_fuzz {

//! Input modes selected by the first byte (modulo kModeCount).
enum class Mode : std::uint8_t { kThrowProtocol = 0, kThrowAimed = 1, kThrowAnywhere = 2, kRaw = 3 };
inline constexpr std::uint8_t kModeCount = 4;

inline constexpr double kPi = 3.14159265358979323846;

//! Sequential reader over the fuzzer's bytes; reads past the end give zeros.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(byte()) << (8 * i);
    return v;
  }
  //! In [0, 1]: 32 bits, so both ends are reachable (0x00000000 and 0xFFFFFFFF).
  double unit() { return static_cast<double>(u32()) / 4294967295.0; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  //! Eight bytes as a double, any bit pattern.
  double raw() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(byte()) << (8 * i);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  //! A unit vector from two uniforms (uniform on the sphere).
  pavise::Vec3 direction() {
    const double z = uniform(-1.0, 1.0), phi = uniform(-kPi, kPi);
    const double r = std::sqrt(std::fmax(0.0, 1.0 - z * z));
    return pavise::Vec3(r * std::cos(phi), r * std::sin(phi), z);
  }
  //! Magnitude log-uniform in [1e-7, 1e3] times `limit` / 1e3, so the full documented range and the small scales.
  double magnitude(double limit) { return limit * std::pow(10.0, uniform(-10.0, 0.0)); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

//! The §IV law (pavise_test::protocol_throw, tests/support/protocol_throws.hpp) with its parameters in [0, 1]:
//! start 8 m out on the right half of the arc, horizontal speed 3..8 m/s toward the robot, arriving at 0.4..1.6 m
//! height with a pitch of +-50 deg.
inline pavise::ObjectState protocol_throw(double u_az, double u_speed, double u_h, double u_pitch) {
  return pavise_test::protocol_throw(-0.4 + 0.4 * u_az, 3.0 + 5.0 * u_speed, 0.4 + 1.2 * u_h,
                                     (-50.0 + 100.0 * u_pitch) * kPi / 180.0);
}

//! A throw that is at `point` with velocity `v_land` after `flight` seconds (gravity along -z).
inline pavise::ObjectState backward_throw(const pavise::Vec3& point, const pavise::Vec3& v_land, double flight) {
  const double g = pavise::kGravity;
  pavise::ObjectState o;
  o.velocity = v_land + pavise::Vec3(0.0, 0.0, g * flight);
  o.position = point - v_land * flight - pavise::Vec3(0.0, 0.0, 0.5 * g * flight * flight);
  return o;
}

//! An object state in the chosen mode. Consumes the mode byte and the mode's parameters.
inline pavise::ObjectState read_object(Reader& in) {
  const auto mode = static_cast<Mode>(in.byte() % kModeCount);
  switch (mode) {
    case Mode::kThrowProtocol: {
      const double a = in.unit(), s = in.unit(), h = in.unit(), p = in.unit();
      return protocol_throw(a, s, h, p);
    }
    case Mode::kThrowAimed: {
      // Landing point on the sphere within 1.5x the cap's half-angle of its axis (some outside the cap), an
      // incoming direction within 90 deg of the inward normal, 0.5..20 m/s, 0.02..2 s of flight before it.
      const pavise::SphericalCap cap = pavise::default_surface();
      const double polar = 1.5 * cap.half_angle * std::sqrt(in.unit()), around = in.uniform(-kPi, kPi);
      const pavise::Vec3 outward(std::cos(polar), std::sin(polar) * std::cos(around),
                                 std::sin(polar) * std::sin(around));
      const pavise::Vec3 point = cap.centre + cap.radius * outward;
      pavise::Vec3 incoming = in.direction();
      if (incoming.dot(outward) > 0.0) incoming = -incoming;  // moving inward (or tangentially)
      const double speed = in.uniform(0.5, 20.0), flight = in.uniform(0.02, 2.0);
      return backward_throw(point, speed * incoming, flight);
    }
    case Mode::kThrowAnywhere: {
      pavise::ObjectState o;
      const pavise::Vec3 dp = in.direction();
      const double rp = in.magnitude(pavise::kMaxPositionNorm);
      const pavise::Vec3 dv = in.direction();
      const double rv = in.magnitude(pavise::kMaxSpeed);
      o.position = rp * dp;
      o.velocity = rv * dv;
      return o;
    }
    case Mode::kRaw:
    default: {
      pavise::ObjectState o;
      for (int i = 0; i < 3; ++i) o.position[i] = in.raw();
      for (int i = 0; i < 3; ++i) o.velocity[i] = in.raw();
      return o;
    }
  }
}

//! Traps (the fuzzer reports a crash with the input) unless `ok`.
inline void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace pavise_fuzz
