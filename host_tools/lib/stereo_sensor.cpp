#include "stereo_sensor.hpp"

#include <cmath>
#include <pavise/landing.hpp>
#include <stdexcept>

#include "hash.hpp"

namespace pavise_host {
namespace {

using pavise::Mat3;
using pavise::Vec3;

constexpr double kTwoPi = 6.283185307179586;
constexpr double kMinRange = 1e-6;  // [m] a point this close to the camera has no viewing ray

void check(const StereoSensorOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(o.rate) || !positive(o.focal_px) || !positive(o.baseline) || !positive(o.detection_range) ||
      !positive(o.noise_scale) || !positive(o.sigma_disparity_px) || !positive(o.sigma_pixel) ||
      !(std::isfinite(o.latency) && o.latency >= 0.0) || !(o.outlier_rate >= 0.0 && o.outlier_rate <= 1.0) ||
      !(std::isfinite(o.outlier_distance) && o.outlier_distance >= 0.0) || !o.camera_position.allFinite()) {
    throw std::invalid_argument("stereo sensor: invalid options");
  }
}

double standard_normal(std::uint64_t& state) {
  const double u1 = 1.0 - splitmix64_unit(state);  // (0, 1]: the log is finite
  const double u2 = splitmix64_unit(state);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

// The unit ray u from the camera to `point`, two unit vectors completing it to an orthonormal basis, and the two
// standard deviations (noise_scale included).
struct RayFrame {
  Vec3 u, e1, e2;
  double sigma_r, sigma_l;
};

RayFrame ray_frame(const StereoSensorOptions& o, const Vec3& point) {
  check(o);
  const Vec3 d = point - o.camera_position;
  const double r = d.norm();
  if (!std::isfinite(r) || r < kMinRange) throw std::invalid_argument("stereo sensor: point at the camera");
  RayFrame f;
  f.u = d / r;
  const Vec3 helper = std::fabs(f.u.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  f.e1 = f.u.cross(helper).normalized();
  f.e2 = f.u.cross(f.e1);
  f.sigma_r = o.noise_scale * o.sigma_disparity_px * r * r / (o.focal_px * o.baseline);
  f.sigma_l = o.noise_scale * o.sigma_pixel * r / o.focal_px;
  return f;
}

Vec3 ballistic(const pavise::ObjectState& s, double t) {
  Vec3 p = s.position + s.velocity * t;
  p.z() -= 0.5 * pavise::kGravity * t * t;
  return p;
}

}  // namespace

Mat3 stereo_covariance(const StereoSensorOptions& options, const Vec3& point) {
  const RayFrame f = ray_frame(options, point);
  const Mat3 uu = f.u * f.u.transpose();
  Mat3 c = f.sigma_r * f.sigma_r * uu + f.sigma_l * f.sigma_l * (Mat3::Identity() - uu);
  return 0.5 * (c + c.transpose());  // exactly symmetric
}

Vec3 stereo_noise(const StereoSensorOptions& options, const Vec3& point, std::uint64_t& state) {
  const RayFrame f = ray_frame(options, point);
  const double n1 = standard_normal(state), n2 = standard_normal(state), n3 = standard_normal(state);
  return f.sigma_r * n1 * f.u + f.sigma_l * (n2 * f.e1 + n3 * f.e2);
}

std::vector<StereoMeasurement> stereo_measurements(const StereoSensorOptions& options,
                                                   const pavise::ObjectState& initial, double t_end) {
  check(options);
  if (!std::isfinite(t_end) || !initial.position.allFinite() || !initial.velocity.allFinite()) {
    throw std::invalid_argument("stereo sensor: invalid throw");
  }
  std::vector<StereoMeasurement> out;
  std::uint64_t state = options.seed;
  const auto frames = static_cast<long long>(std::floor(t_end * options.rate));
  bool detected = false;
  for (long long k = 0; k <= frames; ++k) {
    const double t = static_cast<double>(k) / options.rate;
    const Vec3 p = ballistic(initial, t);
    if (!detected) {
      if ((p - options.camera_position).norm() > options.detection_range) continue;
      detected = true;
    }
    StereoMeasurement m;
    m.measurement.time = t;
    m.arrival_time = t + options.latency;
    m.true_position = p;
    m.measurement.covariance = stereo_covariance(options, p);
    m.measurement.position = p + stereo_noise(options, p, state);
    // Always drawn (even at rate 0) so that the noise stream does not depend on the outlier rate.
    const double u = splitmix64_unit(state);
    Vec3 dir(standard_normal(state), standard_normal(state), standard_normal(state));
    if (u < options.outlier_rate) {
      m.outlier = true;
      m.measurement.position += options.outlier_distance * dir.normalized();
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace pavise_host
