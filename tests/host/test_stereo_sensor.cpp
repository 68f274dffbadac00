// The stereo sensor model (host_tools/lib/stereo_sensor.hpp): the noise it draws has the covariance it reports,
// the frames come at the rate with the latency from the detection range on, outliers at the configured rate and
// distance, and the camera sits where the URDF puts the PR2's head_plate_frame.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <pavise/robot.hpp>
#include <string>

#include "stereo_sensor.hpp"

namespace {

using pavise::Mat3;
using pavise::Vec3;
using pavise_host::StereoSensorOptions;

// Empirical covariance of 40,000 draws against the model, in the ray frame. The relative standard error of a
// variance estimate is sqrt(2 / N) = 0.7 %; the tolerance, 4 %, is over 5 standard errors. Correlations between
// the ray-frame axes: standard error 1 / sqrt(N) = 0.005, tolerance 0.025.
TEST(StereoSensor, NoiseHasTheModelCovariance) {
  constexpr int kDraws = 40000;
  StereoSensorOptions o;
  const Vec3 cam = o.camera_position;
  for (const Vec3& p : {Vec3(2.0, 0.3, 1.2), Vec3(4.0, -1.0, 0.8), Vec3(6.0, 0.5, 1.5)}) {
    for (double scale : {1.0, 2.5}) {
      o.noise_scale = scale;
      const double r = (p - cam).norm();
      // The documented formula, independently: sigma_r = sigma_d r^2 / (f b), sigma_l = sigma_px r / f.
      const double sr = scale * 0.2 * r * r / (600.0 * 0.09), sl = scale * 0.5 * r / 600.0;
      const Vec3 u = (p - cam) / r;
      const Mat3 model = pavise_host::stereo_covariance(o, p);
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(model);
      EXPECT_NEAR(eig.eigenvalues()(0), sl * sl, 1e-12 * sr * sr);
      EXPECT_NEAR(eig.eigenvalues()(1), sl * sl, 1e-12 * sr * sr);
      EXPECT_NEAR(eig.eigenvalues()(2), sr * sr, 1e-12 * sr * sr);
      EXPECT_NEAR(std::fabs(eig.eigenvectors().col(2).dot(u)), 1.0, 1e-12);

      std::uint64_t state = 42;
      Mat3 sum = Mat3::Zero();
      for (int k = 0; k < kDraws; ++k) {
        const Vec3 n = pavise_host::stereo_noise(o, p, state);
        sum += n * n.transpose();
      }
      const Mat3 emp = sum / kDraws;
      // Ray frame: u and the two eigenvectors across it.
      Mat3 basis;
      basis << eig.eigenvectors().col(2), eig.eigenvectors().col(0), eig.eigenvectors().col(1);
      const Mat3 e = basis.transpose() * emp * basis;
      const Vec3 want(sr * sr, sl * sl, sl * sl);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(e(i, i) / want(i), 1.0, 0.04) << "range " << r << " axis " << i;
        for (int j = 0; j < i; ++j) EXPECT_LT(std::fabs(e(i, j) / std::sqrt(e(i, i) * e(j, j))), 0.025);
      }
      std::printf("range %.2f m, scale %.1f: sigma_r %.4f m (empirical %.4f), sigma_l %.5f m (empirical %.5f, %.5f)\n",
                  r, scale, sr, std::sqrt(e(0, 0)), sl, std::sqrt(e(1, 1)), std::sqrt(e(2, 2)));
    }
  }
}

pavise::ObjectState throw_from_8m() {
  pavise::ObjectState s;
  s.position = Vec3(8.0, 0.4, 1.2);
  s.velocity = Vec3(-7.5, -0.3, 3.5);
  return s;
}

TEST(StereoSensor, FramesRateLatencyAndFirstDetection) {
  StereoSensorOptions o;
  const pavise::ObjectState s = throw_from_8m();
  const auto ms = pavise_host::stereo_measurements(o, s, 1.0);
  ASSERT_GT(ms.size(), 50u);
  auto range_at = [&](double t) {
    Vec3 p = s.position + s.velocity * t;
    p.z() -= 0.5 * pavise::kGravity * t * t;
    return (p - o.camera_position).norm();
  };
  const double t0 = ms.front().measurement.time;
  EXPECT_LE(range_at(t0), 6.0);
  EXPECT_GT(range_at(t0 - 0.01), 6.0);                    // the frame before was out of range
  EXPECT_NEAR(std::round(t0 * 100.0), t0 * 100.0, 1e-9);  // on the 100 Hz grid
  for (std::size_t k = 0; k < ms.size(); ++k) {
    EXPECT_NEAR(ms[k].measurement.time, t0 + 0.01 * static_cast<double>(k), 1e-12);
    EXPECT_DOUBLE_EQ(ms[k].arrival_time, ms[k].measurement.time + 0.020);
    EXPECT_NEAR(range_at(ms[k].measurement.time), (ms[k].true_position - o.camera_position).norm(), 1e-12);
    EXPECT_EQ(ms[k].measurement.covariance, pavise_host::stereo_covariance(o, ms[k].true_position));
    EXPECT_FALSE(ms[k].outlier);
  }
  EXPECT_LE(ms.back().measurement.time, 1.0);
  // Configurable: 50 Hz, 35 ms, first detection at 4 m.
  o.rate = 50.0;
  o.latency = 0.035;
  o.detection_range = 4.0;
  const auto slow = pavise_host::stereo_measurements(o, s, 1.0);
  ASSERT_GT(slow.size(), 10u);
  EXPECT_LE(range_at(slow.front().measurement.time), 4.0);
  EXPECT_GT(range_at(slow.front().measurement.time - 0.02), 4.0);
  EXPECT_NEAR(slow[1].measurement.time - slow[0].measurement.time, 0.02, 1e-12);
  EXPECT_NEAR(slow[0].arrival_time - slow[0].measurement.time, 0.035, 1e-15);
  // Seeded: the same seed gives the same bits, another seed other noise.
  o = StereoSensorOptions{};
  const auto again = pavise_host::stereo_measurements(o, s, 1.0);
  ASSERT_EQ(again.size(), ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) EXPECT_EQ(again[k].measurement.position, ms[k].measurement.position);
  o.seed = 2;
  EXPECT_NE(pavise_host::stereo_measurements(o, s, 1.0)[0].measurement.position, ms[0].measurement.position);
}

TEST(StereoSensor, OutliersAtTheRateAndDistance) {
  StereoSensorOptions o;
  o.outlier_rate = 0.1;
  o.outlier_distance = 1.0;
  std::size_t n = 0, outliers = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    o.seed = seed;
    for (const auto& m : pavise_host::stereo_measurements(o, throw_from_8m(), 1.0)) {
      ++n;
      if (!m.outlier) continue;
      ++outliers;
      // 1 m displacement plus the ordinary noise (sigma_r <= 0.14 m within 6 m): within 5 sigma_r of 1 m.
      EXPECT_NEAR((m.measurement.position - m.true_position).norm(), 1.0, 0.7);
    }
  }
  const double rate = static_cast<double>(outliers) / static_cast<double>(n);
  const double se = std::sqrt(0.1 * 0.9 / static_cast<double>(n));
  std::printf("outliers: %zu of %zu (rate %.4f, configured 0.1, 4 standard errors %.4f)\n", outliers, n, rate,
              4.0 * se);
  EXPECT_NEAR(rate, 0.1, 4.0 * se);
  // The outlier draw does not disturb the noise stream: rate 0 gives the same non-outlier positions.
  o.seed = 7;
  const auto with = pavise_host::stereo_measurements(o, throw_from_8m(), 1.0);
  o.outlier_rate = 0.0;
  const auto without = pavise_host::stereo_measurements(o, throw_from_8m(), 1.0);
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t k = 0; k < with.size(); ++k) {
    if (!with[k].outlier) {
      EXPECT_EQ(with[k].measurement.position, without[k].measurement.position);
    }
  }
}

TEST(StereoSensor, CameraIsTheHeadPlateFrameOfTheUrdf) {
  const auto model = urdf::parseURDFFile(std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf");
  ASSERT_TRUE(model);
  // base_footprint -> head_tilt_link: every joint on the way has rpy 0 (fixed head, pan 0, tilt 0), so the
  // translations add; the prismatic torso adds its value along +z.
  Vec3 p = Vec3::Zero();
  for (auto link = model->getLink("head_tilt_link"); link && link->parent_joint; link = link->getParent()) {
    const auto& o = link->parent_joint->parent_to_joint_origin_transform;
    double r, pi, y;
    o.rotation.getRPY(r, pi, y);
    EXPECT_EQ(r, 0.0);
    EXPECT_EQ(pi, 0.0);
    EXPECT_EQ(y, 0.0);
    p += Vec3(o.position.x, o.position.y, o.position.z);
    if (link->parent_joint->type == urdf::Joint::PRISMATIC) p.z() += pavise::robot::kTorsoLift;
  }
  p += Vec3(0.0232, 0.0, 0.0645);  // head_plate_frame in head_tilt_link (PR2 description, head_v0)
  EXPECT_NEAR((p - pavise_host::kHeadCameraPosition).norm(), 0.0, 1e-12);
}

TEST(StereoSensor, RejectsBadOptions) {
  StereoSensorOptions o;
  o.rate = 0.0;
  EXPECT_THROW(pavise_host::stereo_measurements(o, throw_from_8m(), 1.0), std::invalid_argument);
  o = StereoSensorOptions{};
  o.outlier_rate = 1.5;
  EXPECT_THROW(pavise_host::stereo_covariance(o, Vec3(1, 0, 0)), std::invalid_argument);
  o = StereoSensorOptions{};
  EXPECT_THROW(pavise_host::stereo_covariance(o, o.camera_position), std::invalid_argument);
}

}  // namespace
