// The throw distributions (host_tools/lib/throws.hpp, docs/protocol.md). §IV as written keeps its landings within
// |y| <= ~0.35 m; the uniform-cap option must cover the whole right half of the cap, uniformly by area, with the
// horizontal heading uniform within +-50 deg of -x, the elevation at arrival uniform in +-50 deg, and the start 8 m
// from the robot horizontally, back along the heading from the landing point. Checked against independent computations:
// the free-flight position at the aimed time (object_position), the runtime's landing prediction, and
// Kolmogorov-Smirnov statistics of the draws against their uniform laws (seeded: the same verdict every run).
#include <gtest/gtest.h>
#include <pavise/landing.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "throws.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kN = 20000;
// KS critical value at alpha = 0.001: 1.95 / sqrt(n).
const double kKsLimit = 1.95 / std::sqrt(static_cast<double>(kN));

// Largest distance between the empirical CDF of v and the uniform CDF on [lo, hi].
double ks_uniform(std::vector<double> v, double lo, double hi) {
  std::sort(v.begin(), v.end());
  double d = 0.0;
  const double n = static_cast<double>(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = (v[i] - lo) / (hi - lo);
    d = std::max({d, std::fabs(f - static_cast<double>(i) / n), std::fabs(static_cast<double>(i + 1) / n - f)});
  }
  return d;
}

pavise_host::ThrowDistribution cap_distribution() {
  pavise_host::ThrowDistribution d;
  d.landing = pavise_host::LandingMode::kUniformCap;
  return d;
}

TEST(Throws, StraightAtTheRobotReachesOnlyThe035mMiddleOfTheCap) {
  pavise_host::ThrowSampler s(1);
  double max_abs_y = 0.0;
  for (std::size_t k = 0; k < kN; ++k) {
    const pavise_host::Throw t = s.next();
    const pavise::LandingPrediction l = pavise::predict_landing(t.start);
    if (l.status == pavise::Status::kOk) max_abs_y = std::max(max_abs_y, std::fabs(l.point.y()));
  }
  EXPECT_LT(max_abs_y, 0.36);  // the limitation the uniform-cap option removes
}

TEST(Throws, UniformCapLandsWhereItAimsFrom8mBackAlongItsHeading) {
  const pavise_host::ThrowDistribution d = cap_distribution();
  pavise_host::ThrowSampler s(3, d);
  const pavise::SphericalCap cap = pavise::default_surface();
  for (std::size_t k = 0; k < kN; ++k) {
    const pavise_host::Throw t = s.next();
    EXPECT_EQ(t.index, k);
    // Start 8 m away horizontally ...
    const double rho = std::hypot(t.start.position.x(), t.start.position.y());
    ASSERT_NEAR(rho, 8.0, 1e-9) << k;
    // ... heading within +-50 deg of -x ...
    const pavise::Vec3 vh(t.start.velocity.x(), t.start.velocity.y(), 0.0);
    const double heading = std::atan2(-vh.y(), -vh.x());
    ASSERT_GE(heading, -50.0 * kPi / 180.0 - 1e-12) << k;
    ASSERT_LE(heading, 50.0 * kPi / 180.0 + 1e-12) << k;
    ASSERT_NEAR(heading, t.heading, 1e-12) << k;
    // ... and behind the landing point along it: the horizontal offset from the landing point is along -v.
    const pavise::Vec3 back = pavise::Vec3(t.start.position.x(), t.start.position.y(), 0.0) -
                              pavise::Vec3(t.aimed_point.x(), t.aimed_point.y(), 0.0);
    ASSERT_LT((back.normalized() + vh.normalized()).norm(), 1e-9) << k;
    // Free flight reaches the aimed point at the aimed time (independent of the sampler's algebra) ...
    const pavise::Vec3 p = pavise_host::object_position(t.start, t.aimed_time);
    ASSERT_LT((p - t.aimed_point).norm(), 1e-9) << k;
    ASSERT_NEAR((t.aimed_point - cap.centre).norm(), cap.radius, 1e-9) << k;
    ASSERT_LT(t.aimed_point.y(), 0.0) << k;
    // ... and the runtime predicts that first entry, on the cap.
    const pavise::LandingPrediction l = pavise::predict_landing(t.start);
    ASSERT_EQ(l.status, pavise::Status::kOk) << k;
    ASSERT_NEAR(l.time, t.aimed_time, 1e-6) << k;
  }
  // Redraws (a parabola that enters the sphere elsewhere first) are rare.
  EXPECT_LT(static_cast<double>(s.redraws()), 0.01 * kN);
}

TEST(Throws, UniformCapIsUniformOverTheAreaTheHeadingAndTheElevation) {
  pavise_host::ThrowSampler s(11, cap_distribution());
  std::vector<double> cos_theta, psi, heading, elevation, speed;
  double max_abs_y = 0.0;
  for (std::size_t k = 0; k < kN; ++k) {
    const pavise_host::Throw t = s.next();
    const pavise::Vec3 u = (t.aimed_point - pavise::Vec3(-0.7, 0.0, 0.9)) / 1.56;
    cos_theta.push_back(u.x());           // area-uniform on a cap: cos(theta) uniform
    double a = std::atan2(u.z(), u.y());  // angle about the axis, in (pi/2, 3 pi/2) for y < 0
    if (a < 0.0) a += 2.0 * kPi;
    psi.push_back(a);
    // Elevation of the velocity at arrival, from the start state and gravity alone.
    const pavise::Vec3 v = t.start.velocity - pavise::Vec3(0.0, 0.0, pavise::kGravity * t.aimed_time);
    elevation.push_back(std::atan2(v.z(), std::hypot(v.x(), v.y())));
    speed.push_back(std::hypot(v.x(), v.y()));
    heading.push_back(std::atan2(-v.y(), -v.x()));  // from -x: 0 = flying straight along -x toward the robot
    max_abs_y = std::max(max_abs_y, -t.aimed_point.y());
  }
  EXPECT_LT(ks_uniform(cos_theta, std::cos(0.4), 1.0), kKsLimit);
  EXPECT_LT(ks_uniform(psi, 0.5 * kPi, 1.5 * kPi), kKsLimit);
  EXPECT_LT(ks_uniform(heading, -50.0 * kPi / 180.0, 50.0 * kPi / 180.0), kKsLimit);
  EXPECT_LT(ks_uniform(elevation, -50.0 * kPi / 180.0, 50.0 * kPi / 180.0), kKsLimit);
  EXPECT_LT(ks_uniform(speed, 3.0, 8.0), kKsLimit);
  // The whole right half: out to the cap's edge, 1.56 sin 0.4 = 0.607 m.
  EXPECT_GT(max_abs_y, 0.60);
  // A non-uniform law must fail the same test (the test can fail): cos(theta) against the angle itself.
  std::vector<double> theta;
  for (double c : cos_theta) theta.push_back(std::acos(std::min(1.0, c)));
  EXPECT_GT(ks_uniform(theta, 0.0, 0.4), kKsLimit);
}

}  // namespace
