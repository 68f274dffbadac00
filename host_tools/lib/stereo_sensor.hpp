#pragma once
// A head-mounted stereo camera seeing a thrown object (docs/estimation.md, "Sensor model"): seeded, time-stamped
// 3-D position measurements in base_footprint with the covariance each was drawn with, as the runtime's
// BallisticFilter takes them.
#include <pavise/estimator.hpp>
#include <pavise/types.hpp>

#include <cstdint>
#include <vector>

namespace pavise_host {

//! The camera position [m] in base_footprint: the PR2's head_plate_frame (where the head stereo pair sits) at
//! head pan 0, tilt 0 and the runtime's torso height (pavise::robot::kTorsoLift = 0.2 m): base_footprint_joint (0, 0,
//! 0.051) + torso_lift_joint (-0.05, 0, 0.739675 + 0.2) + head_pan_joint (-0.01707, 0, 0.38145) + head_tilt_joint
//! (0.068, 0, 0) + head_plate_frame (0.0232, 0, 0.0645). tests/host/test_stereo_sensor.cpp recomputes it from the URDF.
inline const pavise::Vec3 kHeadCameraPosition(0.02413, 0.0, 1.436625);

//! Stereo camera model. The constants are assumptions (no figure for the PR2 head cameras is known): a
//! 640x480-class camera with a 600 px focal length, a 9 cm baseline, 0.2 px disparity noise (sub-pixel matching),
//! 0.5 px centroid noise.
struct StereoSensorOptions {
  pavise::Vec3 camera_position = kHeadCameraPosition;  //!< [m] base_footprint
  double rate = 100.0;                                 //!< [Hz] frames per second; captures at k / rate
  double latency = 0.020;                              //!< [s] a capture at t arrives at t + latency
  double focal_px = 600.0;                             //!< f [px]
  double baseline = 0.09;                              //!< b [m]
  double sigma_disparity_px = 0.2;                     //!< sigma_d [px]: along the ray, sigma_r = sigma_d r^2 / (f b)
  double sigma_pixel = 0.5;       //!< sigma_px [px]: across the ray, sigma_l = sigma_px r / f (each axis)
  double noise_scale = 1.0;       //!< multiplies both standard deviations
  double outlier_rate = 0.0;      //!< probability that a measurement is an outlier
  double outlier_distance = 1.0;  //!< [m] an outlier is displaced by this, in a uniformly random direction
  double detection_range = 6.0;   //!< [m] the first capture is the first frame at range <= this
  std::uint64_t seed = 1;         //!< SplitMix64 seed of the noise and outlier draws
};

//! One measurement as the camera delivers it.
struct StereoMeasurement {
  pavise::Measurement measurement;  //!< capture time, measured position, the covariance the noise was drawn with
  double arrival_time = 0.0;        //!< [s] capture time + latency
  pavise::Vec3 true_position = pavise::Vec3::Zero();  //!< [m] the object at the capture time
  bool outlier = false;                               //!< displaced by outlier_distance
};

//! The model covariance [m^2] at `point`: sigma_r^2 u u^T + sigma_l^2 (I - u u^T), u the unit ray from the camera,
//! both sigmas times noise_scale. Throws std::invalid_argument for bad options or a point at the camera.
pavise::Mat3 stereo_covariance(const StereoSensorOptions& options, const pavise::Vec3& point);

//! A noise draw at `point` from N(0, stereo_covariance) (Box-Muller on SplitMix64; advances `state`).
pavise::Vec3 stereo_noise(const StereoSensorOptions& options, const pavise::Vec3& point, std::uint64_t& state);

//! The measurements of a ballistic object (state `initial` at time 0, pavise::kGravity, no drag) from the first
//! frame within detection_range up to capture times <= t_end, in capture order. Empty if it is never detected.
std::vector<StereoMeasurement> stereo_measurements(const StereoSensorOptions& options,
                                                   const pavise::ObjectState& initial, double t_end);

}  // namespace pavise_host
