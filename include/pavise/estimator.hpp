#pragma once
//! @file estimator.hpp
//! State estimation of a thrown object from time-stamped 3-D position measurements (docs/estimation.md).
//!
//! Model: a point mass under gravity (kGravity along -z of base_footprint, no drag), state x = (position [m],
//! velocity [m/s]). The motion is linear in x, so a linear Kalman filter is exact for it; the measurement is the
//! position with a per-measurement 3x3 covariance (a stereo camera's noise depends on the range, so the caller
//! passes the covariance with each measurement). Two-point initialisation, a chi-square gate on the innovation,
//! Joseph-form covariance update, recovery by re-initialisation after `max_consecutive_rejections` rejections or
//! a gap of more than `max_gap`. The landing (time, point on the cap) and its uncertainty come from
//! predict_landing on the mean and its linearisation by central finite differences (13 predict_landing calls).
//!
//! Streaming use: a caller (a blocker) feeds every measurement as it arrives with update(); a non-kOk status says
//! what happened to that measurement and is never fatal. Heap-free, bounded work per call, no libm beyond sqrt in
//! the filter (same bits on every IEEE-754 target; the landing uses predict_landing, see landing.hpp).

#include <cstdint>
#include <pavise/landing.hpp>
#include <pavise/status.hpp>
#include <pavise/types.hpp>

namespace pavise {

using Vec6 = Eigen::Matrix<double, 6, 1>;  //!< (position [m], velocity [m/s])
using Mat6 = Eigen::Matrix<double, 6, 6>;  //!< covariance of a Vec6 [m^2, m^2/s, m^2/s^2]
using Mat2 = Eigen::Matrix<double, 2, 2>;  //!< covariance in a tangent plane [m^2]

//! chi-square quantile with 3 degrees of freedom at 99.9 %: a correct measurement fails the default gate with
//! probability 0.001.
inline constexpr double kChi2Dof3P999 = 16.266236196238129;
//! Largest accepted measurement time |t| [s] (keeps every dt^2 and dt^3 finite).
inline constexpr double kMaxMeasurementTime = 1.0e6;
//! Largest accepted measurement variance (any diagonal entry) [m^2]: a 1 km standard deviation.
inline constexpr double kMaxMeasurementVariance = 1.0e6;
//! Allowed asymmetry of a measurement covariance, relative to its largest diagonal entry; the filter then uses
//! the symmetric part (covariances computed as R D R^T are symmetric only to rounding).
inline constexpr double kCovarianceSymmetryTolerance = 1.0e-9;
//! Largest prediction horizon of BallisticFilter::state, counted from the last accepted measurement [s].
inline constexpr double kMaxPredictionHorizon = 10.0;
//! Upper bound of EstimatorOptions::max_consecutive_rejections.
inline constexpr std::uint32_t kMaxConsecutiveRejectionsLimit = 1000;
//! predict_landing calls one landing estimate makes: the mean and 2 per state component.
inline constexpr std::uint32_t kLandingCallsPerEstimate = 13;
//! Central-difference steps of the landing linearisation, for position [m] and velocity [m/s]: about the cube
//! root of the double epsilon (6e-6) times the scale of the state (1 m, 1-10 m/s) balances the O(h^2)
//! truncation against the O(eps/h) rounding of the landing time and point (relative error ~1e-10 either way);
//! far below any standard deviation the filter reaches (~1e-4 m), so the linearisation is local.
inline constexpr double kLandingStepPosition = 1.0e-5;
inline constexpr double kLandingStepVelocity = 1.0e-5;

//! Tuning of BallisticFilter. Footprint: 6 doubles + 1 word.
struct EstimatorOptions {
  //! Spectral density of a white acceleration noise on each axis [m^2/s^3]; Q(dt) = q [[dt^3/3, dt^2/2],
  //! [dt^2/2, dt]] per axis. Default 0: the ballistic model is exact for the simulated point mass; raise it (e.g.
  //! 0.05-0.5) for a real object with drag or spin.
  double process_noise = 0.0;
  //! Velocity prior standard deviation per axis [m/s], zero mean: the plausibility check of the two-point
  //! initialisation (a pair whose implied velocity fails the gate against this prior plus its own noise is not
  //! used: the older point is dropped). 10 m/s covers every human throw at the default gate (~40 m/s).
  double init_velocity_std = 10.0;
  //! Gate on the squared Mahalanobis distance of the innovation (3 dof); default kChi2Dof3P999 (99.9 %).
  double gate_threshold = kChi2Dof3P999;
  //! Consecutive gated measurements after which the track is declared lost; the K-th rejected measurement then
  //! becomes the first point of a new track (kTrackLost). Default 5: 5 false rejections in a row at the default
  //! gate have probability 1e-15, 5 outliers in a row at 100 Hz mean the track follows something else. In [1,
  //! kMaxConsecutiveRejectionsLimit].
  std::uint32_t max_consecutive_rejections = 5;
  //! A measurement more than this after the last accepted one starts a new track from it (kTrackLost) [s];
  //! default 0.5 s (50 frames at 100 Hz). In (0, kMaxPredictionHorizon].
  double max_gap = 0.5;
};

//! kOk, or kInvalidInput for a non-finite field, process_noise < 0 or > 1e3, init_velocity_std outside (0,
//! kMaxSpeed], gate_threshold <= 0, max_consecutive_rejections outside [1, kMaxConsecutiveRejectionsLimit], max_gap
//! outside (0, kMaxPredictionHorizon].
Status validate(const EstimatorOptions& options) noexcept;

//! One position measurement: when it was taken (capture time, not arrival time), where, and how uncertain.
//! Footprint: 13 doubles.
struct Measurement {
  double time = 0.0;                   //!< [s] capture time, any fixed epoch; |time| <= kMaxMeasurementTime
  Vec3 position = Vec3::Zero();        //!< [m] base_footprint; |position| <= kMaxPositionNorm
  Mat3 covariance = Mat3::Identity();  //!< [m^2] symmetric positive definite, diagonal <= kMaxMeasurementVariance
};

//! The filter's phase.
enum class TrackPhase : std::uint8_t {
  kEmpty = 0,         //!< no measurement kept
  kInitialising = 1,  //!< one measurement kept, waiting for the second (no state yet)
  kTracking = 2,      //!< a state and covariance exist
};

//! A Kalman filter for a ballistic point mass fed one measurement at a time. Footprint: ~0.5 KiB (Mat6 + Vec6 +
//! one pending Measurement + options). Not thread-safe; copyable (a copy is a snapshot).
class BallisticFilter {
 public:
  //! A filter with the default options.
  BallisticFilter() noexcept = default;

  //! Sets the options and resets. kOk, or validate()'s kInvalidInput (then nothing changes).
  Status configure(const EstimatorOptions& options) noexcept;

  //! Forgets every measurement (phase kEmpty, counters zero); the options stay.
  void reset() noexcept;

  //! Feeds one measurement. Returns:
  //! - kOk: used (it initialised, or updated the track);
  //! - kInvalidInput: NaN/Inf anywhere, |time| > kMaxMeasurementTime, |position| > kMaxPositionNorm, covariance not
  //!   symmetric (kCovarianceSymmetryTolerance), not positive definite or a variance > kMaxMeasurementVariance;
  //! - kOutOfOrder: time not strictly after the last used measurement;
  //! - kRejectedByGate: its innovation failed the gate; not used;
  //! - kTrackLost: the max_consecutive_rejections-th rejection in a row, a gap above max_gap, or (initialising) a
  //!   pair whose implied velocity fails the gate against the velocity prior: the track (or the pending point) was
  //!   dropped and this measurement is the first point of a new one.
  //! For kInvalidInput, kOutOfOrder and a gate rejection while tracking the filter is unchanged bit for bit
  //! except for its rejection counters. Work: a fixed number of 6x6 and 3x3 operations, no loop on data.
  Status update(const Measurement& m) noexcept;

  //! Mean and covariance predicted to time t (the prediction only; no measurement). Requires phase kTracking
  //! (else kNoTrack) and last_time() <= t <= last_time() + kMaxPredictionHorizon (t before: kOutOfOrder; NaN/Inf
  //! or beyond the horizon: kInvalidInput); null outputs give kInvalidInput. Outputs are written on kOk only.
  Status state(double t, ObjectState* mean, Mat6* covariance) const noexcept;

  TrackPhase phase() const noexcept { return phase_; }
  //! Time of the last used measurement [s] (0 in phase kEmpty).
  double last_time() const noexcept { return last_time_; }
  //! Mean at last_time() (valid in phase kTracking).
  const Vec6& mean() const noexcept { return x_; }
  //! Covariance at last_time() (valid in phase kTracking).
  const Mat6& covariance() const noexcept { return p_; }
  //! Gate rejections since the last used measurement.
  std::uint32_t consecutive_rejections() const noexcept { return consecutive_rejections_; }
  //! Measurements used by the current track (0, 1 while initialising, >= 2 tracking).
  std::uint32_t track_length() const noexcept { return track_length_; }
  //! Tracks started since reset() (counts re-initialisations).
  std::uint32_t tracks_started() const noexcept { return tracks_started_; }
  const EstimatorOptions& options() const noexcept { return options_; }

 private:
  void start_track(const Measurement& m, const Mat3& r) noexcept;
  Status initialise(const Measurement& m, const Mat3& r, double dt) noexcept;  // the second point of a track

  EstimatorOptions options_{};
  Vec6 x_ = Vec6::Zero();
  Mat6 p_ = Mat6::Zero();
  Measurement first_{};  // the pending first point (phase kInitialising); its covariance already symmetrised
  double last_time_ = 0.0;
  std::uint32_t consecutive_rejections_ = 0;
  std::uint32_t track_length_ = 0;
  std::uint32_t tracks_started_ = 0;
  TrackPhase phase_ = TrackPhase::kEmpty;
};

//! The landing of the filter's mean and its first-order uncertainty. Footprint: ~40 doubles + 2 words.
struct LandingEstimate {
  Status status = Status::kNoTrack;  //!< predict_landing's status on the mean (kOk: on the cap), or kNoTrack, misuse,
                                     //!< kGrazing (the mean lands, a perturbed state does not: no derivative)
  bool has_landing = false;          //!< time / point valid (kOk, kOutsideCap, kGrazing)
  bool has_covariance = false;       //!< the *_std / *_covariance fields valid (kOk, kOutsideCap)
  bool on_cap = false;               //!< the mean's landing point lies on the cap
  double time = 0.0;                 //!< [s] absolute landing time (same epoch as the measurements)
  double time_std = 0.0;             //!< [s] standard deviation of `time`
  Vec3 point = Vec3::Zero();         //!< [m] landing point of the mean (on the sphere)
  Mat3 point_covariance = Mat3::Zero();  //!< [m^2] covariance of `point` (rank 2 to first order: the tangent plane)
  Vec3 time_point_covariance = Vec3::Zero();  //!< [m s] cross-covariance of `time` and `point`
  Vec3 tangent_u = Vec3::Zero();  //!< unit tangent of the sphere at `point`, horizontal: normal x e_z normalised
                                  //!< (e_x x normal when the normal is vertical)
  Vec3 tangent_v = Vec3::Zero();  //!< unit tangent normal x tangent_u (upward for a normal in the horizontal plane)
  Mat2 tangent_covariance = Mat2::Zero();  //!< [m^2] covariance of the point in (tangent_u, tangent_v)
  double angle = 0.0;                      //!< [rad] cap_angle of `point`
  std::uint32_t landing_calls = 0;         //!< predict_landing calls made (<= kLandingCallsPerEstimate)
};

//! Landing of `filter`'s mean state (at filter.last_time()) on `surface`, with its covariance from the central
//! differences of (landing time, landing point) with respect to the 6 state components (steps
//! kLandingStepPosition, kLandingStepVelocity) and the filter covariance: C = J P J^T. The process noise after the
//! last measurement is not included (exact for the default process_noise 0). Returns out->status: kNoTrack
//! (phase not kTracking), kInvalidSurface / kInvalidInput (null out, too fast a state) from predict_landing,
//! kMissesSphere / kStartsInside (no landing), kOutsideCap (landing off the cap, with covariance), kGrazing.
//! Work: at most kLandingCallsPerEstimate predict_landing calls (counted in out->landing_calls).
Status predict_landing(const BallisticFilter& filter, const SphericalCap& surface, LandingEstimate* out) noexcept;

}  // namespace pavise
