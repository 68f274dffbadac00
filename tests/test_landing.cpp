// Landing prediction: analytic cases, random throws verified independently (the point is on the sphere, the path
// before it stays outside, by dense sampling), grazing throws at +-1 micron and +-1 nm, starts on the surface,
// invalid input. Sizes: --cases=N, --seed=S.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <pavise/landing.hpp>
#include <random>

#include "alloc_trap.hpp"
#include "cases.hpp"

namespace {

using pavise::LandingPrediction;
using pavise::ObjectState;
using pavise::SphericalCap;
using pavise::Status;
using pavise::Vec3;

constexpr double kG = pavise::kGravity;

LandingPrediction predict(const ObjectState& s, const SphericalCap& surface = pavise::default_surface()) {
  LandingPrediction out;
  {
    pavise_test::NoHeapScope no_heap;
    out = pavise::predict_landing(s, surface);
  }
  return out;
}

Vec3 position_at(const ObjectState& s, double t) {
  Vec3 p = s.position + s.velocity * t;
  p.z() -= 0.5 * kG * t * t;
  return p;
}

ObjectState state(double x, double y, double z, double vx, double vy, double vz) {
  ObjectState s;
  s.position = Vec3(x, y, z);
  s.velocity = Vec3(vx, vy, vz);
  return s;
}

bool finite(const LandingPrediction& r) {
  return std::isfinite(r.time) && r.point.allFinite() && r.velocity.allFinite() && std::isfinite(r.angle);
}

// Independent verification of a reported landing: on the sphere, velocity consistent, and the path before it
// outside the sphere (dense sampling, 4000 samples).
void verify_landing(const ObjectState& s, const LandingPrediction& r, const SphericalCap& surf, double& max_dev) {
  ASSERT_TRUE(r.has_landing);
  ASSERT_GT(r.time, 0.0);
  const double dev = std::fabs((r.point - surf.centre).norm() - surf.radius);
  max_dev = std::max(max_dev, dev);
  EXPECT_LE(dev, 1e-12) << "landing point off the sphere";
  EXPECT_LE((r.point - position_at(s, r.time)).norm(), 1e-12);
  EXPECT_LE((r.velocity - (s.velocity - Vec3(0, 0, kG * r.time))).norm(), 1e-12);
  const double angle = std::acos(std::clamp((r.point - surf.centre).normalized().dot(surf.axis), -1.0, 1.0));
  EXPECT_NEAR(angle, r.angle, 1e-7);
  EXPECT_EQ(r.on_cap, r.angle <= surf.half_angle);
  EXPECT_EQ(r.status, r.on_cap ? Status::kOk : Status::kOutsideCap);
  constexpr int kSamples = 4000;
  for (int i = 1; i < kSamples; ++i) {
    const double t = r.time * i / kSamples;
    ASSERT_GE((position_at(s, t) - surf.centre).norm(), surf.radius - 1e-9) << "inside before landing at t=" << t;
  }
}

// Minimum distance to the centre over [0, horizon] by dense sampling plus golden-section refinement.
double min_distance(const ObjectState& s, const SphericalCap& surf, double horizon) {
  constexpr int kSamples = 20000;
  double best_t = 0, best = (s.position - surf.centre).norm();
  for (int i = 1; i <= kSamples; ++i) {
    const double t = horizon * i / kSamples;
    const double d = (position_at(s, t) - surf.centre).norm();
    if (d < best) {
      best = d;
      best_t = t;
    }
  }
  double lo = std::max(0.0, best_t - horizon / kSamples), hi = std::min(horizon, best_t + horizon / kSamples);
  for (int i = 0; i < 100; ++i) {
    const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
    if ((position_at(s, m1) - surf.centre).norm() < (position_at(s, m2) - surf.centre).norm())
      hi = m2;
    else
      lo = m1;
  }
  return std::min(best, (position_at(s, 0.5 * (lo + hi)) - surf.centre).norm());
}

TEST(Landing, DefaultSurfaceIsThePapersEq5WithNegativeXorg) {
  const SphericalCap s = pavise::default_surface();
  EXPECT_EQ(s.centre, Vec3(-0.7, 0.0, 0.9));
  EXPECT_EQ(s.radius, 1.56);
  EXPECT_EQ(s.axis, Vec3::UnitX());
  EXPECT_EQ(s.half_angle, 0.4);
  Status st;
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::validate_surface(s);
  }
  EXPECT_EQ(st, Status::kOk);
}

TEST(Landing, QuarticCoefficientsMatchEq3) {
  const SphericalCap surf = pavise::default_surface();
  const ObjectState s = state(8.0, 0.5, 1.2, -6.0, 0.3, 2.0);
  std::array<double, 5> q;
  {
    pavise_test::NoHeapScope no_heap;
    q = pavise::landing_quartic(s, surf);
  }
  const double x0 = 8.0 + 0.7, y0 = 0.5, z0 = 1.2 - 0.9;
  EXPECT_DOUBLE_EQ(q[4], kG * kG / 4);
  EXPECT_DOUBLE_EQ(q[3], -kG * 2.0);
  EXPECT_DOUBLE_EQ(q[2], 36.0 + 0.09 + 4.0 - kG * z0);
  EXPECT_DOUBLE_EQ(q[1], 2 * (x0 * -6.0 + y0 * 0.3 + z0 * 2.0));
  EXPECT_DOUBLE_EQ(q[0], x0 * x0 + y0 * y0 + z0 * z0 - 1.56 * 1.56);
  // f(t) = |p(t) - c|^2 - r^2 at a few times
  for (double t : {0.3, 1.1, 2.5}) {
    const double f = (position_at(s, t) - surf.centre).squaredNorm() - 1.56 * 1.56;
    const double poly = (((q[4] * t + q[3]) * t + q[2]) * t + q[1]) * t + q[0];
    EXPECT_NEAR(poly, f, 1e-12 * (1 + std::fabs(f)));
  }
}

TEST(Landing, StraightDownOntoTheCap) {
  const SphericalCap surf = pavise::default_surface();
  for (double theta : {0.0, 0.1, 0.2, 0.35}) {
    // Cap point at elevation theta in the x-z plane; dropped from h above it, at rest.
    const Vec3 p = surf.centre + surf.radius * Vec3(std::cos(theta), 0.0, std::sin(theta));
    const double h = 2.0;
    const ObjectState s = state(p.x(), p.y(), p.z() + h, 0, 0, 0);
    const LandingPrediction r = predict(s);
    ASSERT_EQ(r.status, Status::kOk) << theta;
    // The vertical line meets the sphere first at its upper intersection, which is p itself for theta >= 0.
    EXPECT_NEAR(r.time, std::sqrt(2 * h / kG), 1e-12);
    EXPECT_NEAR((r.point - p).norm(), 0.0, 1e-11);
    EXPECT_NEAR(r.velocity.z(), -std::sqrt(2 * kG * h), 1e-10);
    EXPECT_NEAR(r.angle, theta, 1e-9);
  }
}

TEST(Landing, HorizontalThrowsAndAnalyticMiss) {
  const SphericalCap surf = pavise::default_surface();
  // Horizontal throw straight at the robot, from the height that brings it to z = 0.9 at the cap's front
  // (x = 0.86, t = 7.14 / 8 s): it enters just before, above the axis, on the cap.
  const double T = (8.0 - 0.86) / 8.0;
  const ObjectState s = state(8.0, 0.0, 0.9 + 0.5 * kG * T * T, -8.0, 0.0, 0.0);
  const LandingPrediction r = predict(s);
  double dev = 0;
  verify_landing(s, r, surf, dev);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_LT(r.time, T);
  EXPECT_GT(r.point.z(), 0.9);
  EXPECT_NEAR(r.point.y(), 0.0, 1e-15);
  // Thrown horizontally from the centre's height it drops ~3.9 m over 7 m and passes under the sphere.
  EXPECT_EQ(predict(state(8.0, 0.0, 0.9, -8.0, 0.0, 0.0)).status, Status::kMissesSphere);
  // Fired horizontally away from the sphere: never comes back.
  const LandingPrediction miss = predict(state(8.0, 0.0, 3.0, 8.0, 0.0, 0.0));
  EXPECT_EQ(miss.status, Status::kMissesSphere);
  EXPECT_FALSE(miss.has_landing);
  // Passing far to the side: the sphere spans |y| <= 1.56; y = 3 with no lateral speed misses.
  EXPECT_EQ(predict(state(8.0, 3.0, 1.0, -8.0, 0.0, 0.0)).status, Status::kMissesSphere);
  // Dropped onto the top of the sphere: lands outside the cap (angle pi/2).
  const LandingPrediction top = predict(state(-0.7, 0.0, 5.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(top.status, Status::kOutsideCap);
  EXPECT_NEAR(top.angle, M_PI / 2, 1e-12);
  EXPECT_NEAR(top.time, std::sqrt(2 * (5.0 - 0.9 - 1.56) / kG), 1e-12);
}

// Throws drawn like the paper's §IV: start on an 8 m arc, horizontal speed 3-8 m/s toward the robot, aimed at a
// point on the cap with pitch -50..50 degrees; the trajectory is built backward from the aim point.
TEST(Landing, RandomThrowsVerifiedIndependently) {
  const SphericalCap surf = pavise::default_surface();
  std::mt19937_64 rng(pavise_test::seed() + 101);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  double max_dev = 0;
  int on_cap = 0, outside = 0, n = 0;
  for (std::size_t i = 0; i < pavise_test::cases(2000); ++i) {
    const double polar = U(0, surf.half_angle), az = U(-M_PI, M_PI);
    const Vec3 dir(std::cos(polar), std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az));
    const Vec3 aim = surf.centre + surf.radius * dir;
    const double speed = U(3, 8), heading = std::atan2(aim.y(), aim.x()) + U(-0.3, 0.3);
    const double pitch = U(-50, 50) * M_PI / 180;
    const Vec3 v_aim(-speed * std::cos(heading), -speed * std::sin(heading), speed * std::tan(pitch));
    const double T = 8.0 / speed;  // flight time for ~8 m horizontal distance
    ObjectState s;
    s.velocity = v_aim + Vec3(0, 0, kG * T);
    s.position = aim - v_aim * T - Vec3(0, 0, 0.5 * kG * T * T);
    const LandingPrediction r = predict(s, surf);
    ASSERT_TRUE(finite(r));
    if ((s.position - surf.centre).norm() <= surf.radius) continue;  // started inside: not a throw
    ++n;
    ASSERT_TRUE(r.has_landing) << "passes through the aim point, so it must land";
    verify_landing(s, r, surf, max_dev);
    if (HasFatalFailure()) return;
    EXPECT_LE(r.time, T + 1e-9);
    (r.on_cap ? on_cap : outside)++;
  }
  std::printf("[random throws] %d throws (%d on cap, %d outside), max |dist - r| %.3g m\n", n, on_cap, outside,
              max_dev);
}

// Throws from anywhere in a 20 m box with any velocity: every outcome consistent with the independent checks.
TEST(Landing, ArbitraryThrowsAreConsistent) {
  const SphericalCap surf = pavise::default_surface();
  std::mt19937_64 rng(pavise_test::seed() + 202);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int counts[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < pavise_test::cases(1000); ++i) {
    const ObjectState s = state(U(-10, 10), U(-10, 10), U(-2, 10), U(-15, 15), U(-15, 15), U(-15, 15));
    const LandingPrediction r = predict(s, surf);
    ASSERT_TRUE(finite(r));
    const double d0 = (s.position - surf.centre).norm();
    if (d0 < surf.radius) {
      EXPECT_EQ(r.status, Status::kStartsInside);
      ++counts[3];
      continue;
    }
    if (r.has_landing) {
      double dev = 0;
      verify_landing(s, r, surf, dev);
      if (HasFatalFailure()) return;
      ++counts[r.on_cap ? 0 : 1];
    } else {
      ASSERT_EQ(r.status, Status::kMissesSphere);
      // Independent: the path never comes within the sphere (until it has fallen far below it).
      const double horizon =
          (std::max(s.velocity.z(), 0.0) + std::sqrt(s.velocity.z() * s.velocity.z() + 2 * kG * (s.position.z() + 5))) /
              kG +
          0.1;
      EXPECT_GE(min_distance(s, surf, horizon), surf.radius - 1e-9);
      ++counts[2];
    }
  }
  std::printf("[arbitrary throws] on cap %d, outside cap %d, miss %d, inside %d\n", counts[0], counts[1], counts[2],
              counts[3]);
}

// Grazing: the closest approach is r -+ delta at time tm with the velocity there tangential. delta = 1 micron
// (the brief's bar) and 1 nm: inside must hit, outside must miss.
TEST(Landing, GrazingThrowsDecidedByAMicron) {
  const SphericalCap surf = pavise::default_surface();
  std::mt19937_64 rng(pavise_test::seed() + 303);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  int tested = 0;
  for (std::size_t i = 0; i < pavise_test::cases(500); ++i) {
    const double polar = U(0, 1.2), az = U(-M_PI, M_PI);
    const Vec3 u(std::cos(polar), std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az));
    Vec3 e = u.cross(Vec3(U(-1, 1), U(-1, 1), U(-1, 1))).normalized();  // tangential direction
    const double speed = U(5, 9), tm = U(0.2, 1.0);
    const Vec3 vm = speed * e;
    // A local minimum of the distance needs |v|^2 > g u_z r (curvature of the path vs the sphere's).
    if (speed * speed <= kG * u.z() * surf.radius * 1.2) continue;
    for (double delta : {1e-6, 1e-9}) {
      for (int sign : {-1, +1}) {
        const Vec3 wm = (surf.radius + sign * delta) * u;
        ObjectState s;
        s.velocity = vm + Vec3(0, 0, kG * tm);
        s.position = surf.centre + wm - vm * tm - Vec3(0, 0, 0.5 * kG * tm * tm);
        // Only throws that stay outside before tm are grazing throws (the path may dip in earlier elsewhere).
        if (min_distance(s, surf, tm * 0.98) < surf.radius + 1e-3) goto next_throw;
        const LandingPrediction r = predict(s, surf);
        ASSERT_TRUE(finite(r));
        // After tm the path may still re-enter the sphere much later; the graze decides only around tm.
        if (sign < 0) {
          ASSERT_TRUE(r.has_landing) << "a " << delta << " m deep graze must hit";
          EXPECT_NEAR(r.time, tm, 1e-2);
          EXPECT_LE(std::fabs((r.point - surf.centre).norm() - surf.radius), 1e-12);
        } else {
          EXPECT_FALSE(r.has_landing && std::fabs(r.time - tm) < 0.05)
              << "a graze " << delta << " m outside must miss, got t=" << r.time;
        }
      }
    }
    ++tested;
  next_throw:;
  }
  EXPECT_GT(tested, 50);
  std::printf("[grazing] %d throws at +-1e-6 and +-1e-9 m\n", tested);
}

TEST(Landing, StartsOnTheSurface) {
  const SphericalCap surf = pavise::default_surface();
  const Vec3 top = surf.centre + Vec3(0, 0, surf.radius);
  // On the surface moving inward: starts inside.
  EXPECT_EQ(predict(state(top.x(), top.y(), top.z(), 0, 0, -1)).status, Status::kStartsInside);
  // Tangential and too slow to leave: gravity pulls it in.
  EXPECT_EQ(predict(state(top.x(), top.y(), top.z(), 1, 0, 0)).status, Status::kStartsInside);
  // Straight up from the top: leaves and lands back on the same point at t = 2 vz / g.
  const LandingPrediction up = predict(state(top.x(), top.y(), top.z(), 0, 0, 3));
  ASSERT_EQ(up.status, Status::kOutsideCap);
  EXPECT_NEAR(up.time, 2 * 3 / kG, 1e-12);
  EXPECT_NEAR((up.point - top).norm(), 0, 1e-11);
  // Tangential and fast: flies off, never re-enters.
  EXPECT_EQ(predict(state(top.x(), top.y(), top.z(), 6, 0, 0)).status, Status::kMissesSphere);
  // On the cap moving outward along the axis: leaves for good.
  const Vec3 front = surf.centre + surf.radius * Vec3::UnitX();
  EXPECT_EQ(predict(state(front.x(), front.y(), front.z(), 5, 0, 0)).status, Status::kMissesSphere);
  // Random points on the surface, a nanometre below it, with random velocities: never a landing at t ~ 0 and
  // never NaN; inward radial velocity gives kStartsInside.
  std::mt19937_64 rng(pavise_test::seed() + 404);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  for (std::size_t i = 0; i < pavise_test::cases(2000); ++i) {
    const Vec3 u = Vec3(U(-1, 1), U(-1, 1), U(-1, 1)).normalized();
    const double depth = i % 2 ? 0.0 : U(-0.9e-9, 0.9e-9);
    const Vec3 p = surf.centre + (surf.radius + depth) * u;
    const Vec3 v(U(-8, 8), U(-8, 8), U(-8, 8));
    const LandingPrediction r = predict(state(p.x(), p.y(), p.z(), v.x(), v.y(), v.z()), surf);
    ASSERT_TRUE(finite(r));
    if (v.dot(u) < 0) {
      EXPECT_EQ(r.status, Status::kStartsInside);
    } else if (r.has_landing) {
      EXPECT_GT(r.time, 1e-6);
      EXPECT_LE(std::fabs((r.point - surf.centre).norm() - surf.radius), 1e-12);
    }
  }
}

TEST(Landing, StartsInside) {
  EXPECT_EQ(predict(state(-0.7, 0, 0.9, 5, 0, 0)).status, Status::kStartsInside);
  EXPECT_EQ(predict(state(0.5, 0.2, 1.0, 5, 0, 0)).status, Status::kStartsInside);
}

TEST(Landing, InvalidInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6; ++k) {
    for (double bad : {nan, inf, -inf, 1e300}) {
      double v[6] = {8, 0, 1, -6, 0, 2};
      v[k] = bad;
      const LandingPrediction r = predict(state(v[0], v[1], v[2], v[3], v[4], v[5]));
      EXPECT_EQ(r.status, Status::kInvalidInput);
      EXPECT_FALSE(r.has_landing);
      EXPECT_TRUE(finite(r));
    }
  }
  EXPECT_EQ(predict(state(pavise::kMaxPositionNorm * 1.01, 0, 0, 0, 0, 0)).status, Status::kInvalidInput);
  EXPECT_EQ(predict(state(8, 0, 1, -pavise::kMaxSpeed * 1.01, 0, 0)).status, Status::kInvalidInput);
  // At the limits: still valid, still finite.
  const LandingPrediction edge =
      predict(state(pavise::kMaxPositionNorm * 0.999, 0, 0, -pavise::kMaxSpeed * 0.999, 0, 0));
  EXPECT_FALSE(pavise::is_misuse(edge.status));
  EXPECT_TRUE(finite(edge));

  SphericalCap s = pavise::default_surface();
  auto bad_surface = [&](auto mutate) {
    SphericalCap c = pavise::default_surface();
    mutate(c);
    return predict(state(8, 0, 1, -6, 0, 2), c).status;
  };
  EXPECT_EQ(bad_surface([](SphericalCap& c) { c.radius = 0; }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([](SphericalCap& c) { c.radius = -1; }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([](SphericalCap& c) { c.radius = 1e3; }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([&](SphericalCap& c) { c.centre.x() = nan; }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([](SphericalCap& c) { c.axis = Vec3(1, 1, 0); }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([](SphericalCap& c) { c.half_angle = 0; }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([](SphericalCap& c) { c.half_angle = 4; }), Status::kInvalidSurface);
  EXPECT_EQ(bad_surface([&](SphericalCap& c) { c.half_angle = nan; }), Status::kInvalidSurface);
  (void)s;
}

}  // namespace
