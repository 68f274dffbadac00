// Ballistic Kalman filter and the landing estimate with its linearised uncertainty (docs/estimation.md).
//
// Every product below is a plain scalar loop summed left to right (6x6 helpers here, 3x3 ones in
// detail/fixed_order.hpp): Eigen's products pick their summation order and their use of fused multiply-adds by
// target (NEON's vfmaq_f64 on aarch64), which would change the last bits between the host and the target. The only
// libm function is sqrt, correctly rounded on every IEEE-754 target.
#include <cmath>
#include <pavise/estimator.hpp>

#include "detail/fixed_order.hpp"

namespace pavise {
namespace {

constexpr int kN = 6;                       // state dimension
constexpr int kM = 3;                       // measurement dimension
constexpr int kLandingOutputs = 4;          // landing time, point x, y, z
constexpr double kMaxProcessNoise = 1.0e3;  // [m^2/s^3] anything above is a misconfiguration (1 km/s^2 jitter)
//! A normal closer than this to the vertical gives no horizontal tangent (|n_xy| below it): use e_x x n instead.
constexpr double kVerticalNormalTolerance = 1.0e-6;

using Mat63 = Eigen::Matrix<double, kN, kM>;
using Mat46 = Eigen::Matrix<double, kLandingOutputs, kN>;
using Mat4 = Eigen::Matrix<double, kLandingOutputs, kLandingOutputs>;

bool finite3(const Vec3& v) noexcept { return std::isfinite(v(0)) && std::isfinite(v(1)) && std::isfinite(v(2)); }

bool finite33(const Mat3& m) noexcept {
  for (int j = 0; j < kM; ++j)    // bounded: kM columns
    for (int i = 0; i < kM; ++i)  // bounded: kM rows
      if (!std::isfinite(m(i, j))) return false;
  return true;
}

// Lower Cholesky factor of a symmetric 3x3 matrix; false unless it is (numerically) positive definite.
bool cholesky3(const Mat3& s, Mat3* l) noexcept {
  Mat3& L = *l;
  L.setZero();
  const double d0 = s(0, 0);
  if (!(d0 > 0.0)) return false;
  L(0, 0) = std::sqrt(d0);
  L(1, 0) = s(1, 0) / L(0, 0);
  L(2, 0) = s(2, 0) / L(0, 0);
  const double d1 = s(1, 1) - L(1, 0) * L(1, 0);
  if (!(d1 > 0.0)) return false;
  L(1, 1) = std::sqrt(d1);
  L(2, 1) = (s(2, 1) - L(2, 0) * L(1, 0)) / L(1, 1);
  const double d2 = s(2, 2) - L(2, 0) * L(2, 0) - L(2, 1) * L(2, 1);
  if (!(d2 > 0.0)) return false;
  L(2, 2) = std::sqrt(d2);
  return std::isfinite(L(0, 0)) && std::isfinite(L(1, 1)) && std::isfinite(L(2, 2)) && std::isfinite(L(2, 1));
}

// Inverse of a lower-triangular 3x3 matrix with a positive diagonal.
Mat3 lower_inverse3(const Mat3& L) noexcept {
  Mat3 r = Mat3::Zero();
  r(0, 0) = 1.0 / L(0, 0);
  r(1, 1) = 1.0 / L(1, 1);
  r(2, 2) = 1.0 / L(2, 2);
  r(1, 0) = -(L(1, 0) * r(0, 0)) / L(1, 1);
  r(2, 1) = -(L(2, 1) * r(1, 1)) / L(2, 2);
  r(2, 0) = -(L(2, 0) * r(0, 0) + L(2, 1) * r(1, 0)) / L(2, 2);
  return r;
}

// Symmetric part of a measurement covariance, or false (invalid input) when it is not finite, not symmetric within
// kCovarianceSymmetryTolerance, has a variance above kMaxMeasurementVariance or is not positive definite.
bool checked_covariance(const Mat3& c, Mat3* out, Mat3* chol) noexcept {
  if (!finite33(c)) return false;
  double largest = 0.0;
  for (int i = 0; i < kM; ++i) {  // bounded: kM diagonal entries
    if (!(c(i, i) > 0.0 && c(i, i) <= kMaxMeasurementVariance)) return false;
    if (c(i, i) > largest) largest = c(i, i);
  }
  Mat3 s;
  for (int j = 0; j < kM; ++j) {    // bounded: kM columns
    for (int i = 0; i < kM; ++i) {  // bounded: kM rows
      if (!(std::fabs(c(i, j) - c(j, i)) <= kCovarianceSymmetryTolerance * largest)) return false;
      s(i, j) = 0.5 * (c(i, j) + c(j, i));  // the same value for (i, j) and (j, i): exactly symmetric
    }
  }
  if (!cholesky3(s, chol)) return false;
  *out = s;
  return true;
}

// a b for 6x6 matrices, each entry summed over k = 0..5 left to right.
Mat6 mul6(const Mat6& a, const Mat6& b) noexcept {
  Mat6 r;
  for (int j = 0; j < kN; ++j) {    // bounded: kN columns
    for (int i = 0; i < kN; ++i) {  // bounded: kN rows
      double s = a(i, 0) * b(0, j);
      for (int k = 1; k < kN; ++k) s += a(i, k) * b(k, j);  // bounded: kN terms
      r(i, j) = s;
    }
  }
  return r;
}

// a b^T for 6x6 matrices.
Mat6 mul6_transposed(const Mat6& a, const Mat6& b) noexcept {
  Mat6 r;
  for (int j = 0; j < kN; ++j) {    // bounded: kN columns
    for (int i = 0; i < kN; ++i) {  // bounded: kN rows
      double s = a(i, 0) * b(j, 0);
      for (int k = 1; k < kN; ++k) s += a(i, k) * b(j, k);  // bounded: kN terms
      r(i, j) = s;
    }
  }
  return r;
}

// (m + m^T) / 2: the covariance stays exactly symmetric whatever the rounding of the update.
void symmetrise6(Mat6* m) noexcept {
  Mat6& p = *m;
  for (int j = 0; j < kN; ++j) {        // bounded: kN columns
    for (int i = j + 1; i < kN; ++i) {  // bounded: kN rows
      const double s = 0.5 * (p(i, j) + p(j, i));
      p(i, j) = s;
      p(j, i) = s;
    }
  }
}

// White-acceleration process noise over dt, added per axis to the (p, p), (p, v), (v, v) blocks.
void add_process_noise(double q, double dt, Mat6* p) noexcept {
  if (q == 0.0) return;  // the default: exactly the noiseless prediction
  const double qpp = q * dt * dt * dt / 3.0;
  const double qpv = q * dt * dt / 2.0;
  const double qvv = q * dt;
  for (int a = 0; a < kM; ++a) {  // bounded: kM axes
    (*p)(a, a) += qpp;
    (*p)(a, a + kM) += qpv;
    (*p)(a + kM, a) += qpv;
    (*p)(a + kM, a + kM) += qvv;
  }
}

// x(t + dt) = F x - g (dt^2/2, dt) e_z, P(t + dt) = F P F^T + Q with F = [[I, dt I], [0, I]], written by blocks
// (Pvv unchanged, Ppv + dt Pvv, Ppp + dt (Ppv + Pvp) + dt^2 Pvv) so that nothing multiplies by F's zeros.
void predict(const Vec6& x, const Mat6& p, double dt, double q, Vec6* xo, Mat6* po) noexcept {
  Vec6& y = *xo;
  for (int a = 0; a < kM; ++a) {  // bounded: kM axes
    y(a) = x(a) + x(a + kM) * dt;
    y(a + kM) = x(a + kM);
  }
  y(2) -= 0.5 * kGravity * dt * dt;
  y(5) -= kGravity * dt;

  Mat6& r = *po;
  const double dt2 = dt * dt;
  for (int j = 0; j < kM; ++j) {    // bounded: kM columns
    for (int i = 0; i < kM; ++i) {  // bounded: kM rows
      const double pp = p(i, j), pv = p(i, j + kM), vp = p(i + kM, j), vv = p(i + kM, j + kM);
      r(i, j) = pp + dt * (pv + vp) + dt2 * vv;
      r(i, j + kM) = pv + dt * vv;
      r(i + kM, j) = vp + dt * vv;
      r(i + kM, j + kM) = vv;
    }
  }
  add_process_noise(q, dt, &r);
  symmetrise6(&r);
}

Vec3 position_of(const Vec6& x) noexcept { return Vec3(x(0), x(1), x(2)); }
Vec3 velocity_of(const Vec6& x) noexcept { return Vec3(x(3), x(4), x(5)); }

bool finite_options(const EstimatorOptions& o) noexcept {
  return std::isfinite(o.process_noise) && std::isfinite(o.init_velocity_std) && std::isfinite(o.gate_threshold) &&
         std::isfinite(o.max_gap);
}

}  // namespace

Status validate(const EstimatorOptions& o) noexcept {
  if (!finite_options(o)) return Status::kInvalidInput;
  if (!(o.process_noise >= 0.0 && o.process_noise <= kMaxProcessNoise)) return Status::kInvalidInput;
  if (!(o.init_velocity_std > 0.0 && o.init_velocity_std <= kMaxSpeed)) return Status::kInvalidInput;
  if (!(o.gate_threshold > 0.0)) return Status::kInvalidInput;
  if (o.max_consecutive_rejections < 1 || o.max_consecutive_rejections > kMaxConsecutiveRejectionsLimit) {
    return Status::kInvalidInput;
  }
  if (!(o.max_gap > 0.0 && o.max_gap <= kMaxPredictionHorizon)) return Status::kInvalidInput;
  return Status::kOk;
}

Status BallisticFilter::configure(const EstimatorOptions& options) noexcept {
  const Status s = validate(options);
  if (s != Status::kOk) return s;
  options_ = options;
  reset();
  return Status::kOk;
}

void BallisticFilter::reset() noexcept {
  x_.setZero();
  p_.setZero();
  first_ = Measurement{};
  last_time_ = 0.0;
  consecutive_rejections_ = 0;
  track_length_ = 0;
  tracks_started_ = 0;
  phase_ = TrackPhase::kEmpty;
}

void BallisticFilter::start_track(const Measurement& m, const Mat3& r) noexcept {
  x_.setZero();
  p_.setZero();
  first_.time = m.time;
  first_.position = m.position;
  first_.covariance = r;
  last_time_ = m.time;
  consecutive_rejections_ = 0;
  track_length_ = 1;
  ++tracks_started_;
  phase_ = TrackPhase::kInitialising;
}

Status BallisticFilter::initialise(const Measurement& m, const Mat3& r, double dt) noexcept {
  // Two-point initialisation at the second point: p = z2, v = (z2 - z1)/dt - g dt/2 e_z (the velocity at t2 of
  // the parabola through both). Errors: e_p = n2, e_v = (n2 - n1)/dt, so the covariance is exact:
  // [[R2, R2/dt], [R2/dt, (R1 + R2)/dt^2]] (plus Q(dt) as an approximation when process noise is on).
  const double inv_dt = 1.0 / dt;
  Vec3 v = (m.position - first_.position) * inv_dt;
  v.z() -= 0.5 * kGravity * dt;
  Mat3 cv = (first_.covariance + r) * (inv_dt * inv_dt);
  // Plausibility against the velocity prior N(0, sigma^2 I): a pair that implies an impossible throw contains an
  // outlier; the older point goes, the newer one waits for a partner.
  Mat3 prior = cv;
  const double var0 = options_.init_velocity_std * options_.init_velocity_std;
  for (int a = 0; a < kM; ++a) prior(a, a) += var0;  // bounded: kM axes
  Mat3 prior_chol;
  const bool ok = cholesky3(prior, &prior_chol);
  const double d2 = ok ? detail::squared_norm3(detail::mul(lower_inverse3(prior_chol), v)) : 0.0;
  if (!ok || !(d2 <= options_.gate_threshold)) {
    start_track(m, r);
    return Status::kTrackLost;
  }
  for (int j = 0; j < kM; ++j) {    // bounded: kM columns
    for (int i = 0; i < kM; ++i) {  // bounded: kM rows
      p_(i, j) = r(i, j);
      p_(i, j + kM) = r(i, j) * inv_dt;
      p_(i + kM, j) = r(i, j) * inv_dt;
      p_(i + kM, j + kM) = cv(i, j);
    }
  }
  add_process_noise(options_.process_noise, dt, &p_);
  symmetrise6(&p_);
  for (int a = 0; a < kM; ++a) {  // bounded: kM axes
    x_(a) = m.position(a);
    x_(a + kM) = v(a);
  }
  last_time_ = m.time;
  consecutive_rejections_ = 0;
  track_length_ = 2;
  phase_ = TrackPhase::kTracking;
  return Status::kOk;
}

Status BallisticFilter::update(const Measurement& m) noexcept {
  if (!std::isfinite(m.time) || !(std::fabs(m.time) <= kMaxMeasurementTime)) return Status::kInvalidInput;
  if (!finite3(m.position) || !(detail::norm3(m.position) <= kMaxPositionNorm)) return Status::kInvalidInput;
  Mat3 r, r_chol;
  if (!checked_covariance(m.covariance, &r, &r_chol)) return Status::kInvalidInput;

  if (phase_ == TrackPhase::kEmpty) {
    start_track(m, r);
    return Status::kOk;
  }
  if (!(m.time > last_time_)) return Status::kOutOfOrder;
  const double dt = m.time - last_time_;
  if (dt > options_.max_gap) {
    start_track(m, r);
    return Status::kTrackLost;
  }

  if (phase_ == TrackPhase::kInitialising) return initialise(m, r, dt);

  // Tracking: predict, gate, update.
  Vec6 xp;
  Mat6 pp;
  predict(x_, p_, dt, options_.process_noise, &xp, &pp);
  const Vec3 innovation = m.position - position_of(xp);
  Mat3 s;
  for (int j = 0; j < kM; ++j)                                  // bounded: kM columns
    for (int i = 0; i < kM; ++i) s(i, j) = pp(i, j) + r(i, j);  // bounded: kM rows
  Mat3 s_chol;
  // S = Ppp + R with R positive definite and Ppp positive semi-definite: a failure here is a state that rounding
  // has ruined, never an input the caller could fix; refuse the measurement rather than corrupt the track.
  if (!cholesky3(s, &s_chol)) return Status::kInvalidInput;
  const Mat3 s_chol_inv = lower_inverse3(s_chol);
  const double d2 = detail::squared_norm3(detail::mul(s_chol_inv, innovation));
  if (!(d2 <= options_.gate_threshold)) {
    ++consecutive_rejections_;
    if (consecutive_rejections_ >= options_.max_consecutive_rejections) {
      start_track(m, r);
      return Status::kTrackLost;
    }
    return Status::kRejectedByGate;
  }

  // Gain K = P H^T S^-1 (P H^T: the first three columns of P).
  const Mat3 s_inv = detail::transposed_mul(s_chol_inv, s_chol_inv);
  Mat63 k;
  for (int j = 0; j < kM; ++j)    // bounded: kM columns
    for (int i = 0; i < kN; ++i)  // bounded: kN rows
      k(i, j) = pp(i, 0) * s_inv(0, j) + pp(i, 1) * s_inv(1, j) + pp(i, 2) * s_inv(2, j);
  Vec6 x;
  for (int i = 0; i < kN; ++i)  // bounded: kN rows
    x(i) = xp(i) + (k(i, 0) * innovation(0) + k(i, 1) * innovation(1) + k(i, 2) * innovation(2));

  // Joseph form P = (I - K H) P (I - K H)^T + K R K^T: positive semi-definite whatever the rounding of K.
  Mat6 a = Mat6::Identity();
  for (int j = 0; j < kM; ++j)                        // bounded: kM columns
    for (int i = 0; i < kN; ++i) a(i, j) -= k(i, j);  // bounded: kN rows
  Mat6 p = mul6_transposed(mul6(a, pp), a);
  Mat63 kr;
  for (int j = 0; j < kM; ++j)    // bounded: kM columns
    for (int i = 0; i < kN; ++i)  // bounded: kN rows
      kr(i, j) = k(i, 0) * r(0, j) + k(i, 1) * r(1, j) + k(i, 2) * r(2, j);
  for (int j = 0; j < kN; ++j)    // bounded: kN columns
    for (int i = 0; i < kN; ++i)  // bounded: kN rows
      p(i, j) += kr(i, 0) * k(j, 0) + kr(i, 1) * k(j, 1) + kr(i, 2) * k(j, 2);
  symmetrise6(&p);

  x_ = x;
  p_ = p;
  last_time_ = m.time;
  consecutive_rejections_ = 0;
  ++track_length_;
  return Status::kOk;
}

Status BallisticFilter::state(double t, ObjectState* mean, Mat6* covariance) const noexcept {
  if (mean == nullptr || covariance == nullptr) return Status::kInvalidInput;
  if (!std::isfinite(t)) return Status::kInvalidInput;
  if (phase_ != TrackPhase::kTracking) return Status::kNoTrack;
  if (!(t >= last_time_)) return Status::kOutOfOrder;
  const double dt = t - last_time_;
  if (!(dt <= kMaxPredictionHorizon)) return Status::kInvalidInput;
  Vec6 x;
  Mat6 p;
  predict(x_, p_, dt, options_.process_noise, &x, &p);
  mean->position = position_of(x);
  mean->velocity = velocity_of(x);
  *covariance = p;
  return Status::kOk;
}

Status predict_landing(const BallisticFilter& filter, const SphericalCap& surface, LandingEstimate* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  *out = LandingEstimate{};
  if (filter.phase() != TrackPhase::kTracking) {
    out->status = Status::kNoTrack;
    return out->status;
  }
  const Vec6& x = filter.mean();
  ObjectState s0;
  s0.position = position_of(x);
  s0.velocity = velocity_of(x);
  const LandingPrediction mean = predict_landing(s0, surface);
  out->landing_calls = 1;
  out->status = mean.status;
  if (!mean.has_landing) return out->status;
  out->has_landing = true;
  out->on_cap = mean.on_cap;
  out->time = filter.last_time() + mean.time;
  out->point = mean.point;
  out->angle = mean.angle;

  // Jacobian of (time, point) by central differences; the divisor is the step actually taken (x + h) - (x - h).
  Mat46 jac;
  for (int c = 0; c < kN; ++c) {  // bounded: kN state components (2 predict_landing calls each)
    const double h = c < kM ? kLandingStepPosition : kLandingStepVelocity;
    Vec6 up = x, down = x;
    up(c) += h;
    down(c) -= h;
    const LandingPrediction lu = predict_landing(ObjectState{position_of(up), velocity_of(up)}, surface);
    const LandingPrediction ld = predict_landing(ObjectState{position_of(down), velocity_of(down)}, surface);
    out->landing_calls += 2;
    if (!lu.has_landing || !ld.has_landing) {
      out->status = Status::kGrazing;
      return out->status;
    }
    const double inv = 1.0 / (up(c) - down(c));
    jac(0, c) = (lu.time - ld.time) * inv;
    for (int a = 0; a < kM; ++a) jac(1 + a, c) = (lu.point(a) - ld.point(a)) * inv;  // bounded: kM axes
  }

  // C = J P J^T (4x4), entries summed left to right.
  const Mat6& p = filter.covariance();
  Mat46 jp;
  for (int j = 0; j < kN; ++j) {                 // bounded: kN columns
    for (int i = 0; i < kLandingOutputs; ++i) {  // bounded: kLandingOutputs rows
      double sum = jac(i, 0) * p(0, j);
      for (int k = 1; k < kN; ++k) sum += jac(i, k) * p(k, j);  // bounded: kN terms
      jp(i, j) = sum;
    }
  }
  Mat4 c;
  for (int j = 0; j < kLandingOutputs; ++j) {  // bounded: kLandingOutputs columns
    for (int i = 0; i <= j; ++i) {             // bounded: kLandingOutputs rows
      double sum = jp(i, 0) * jac(j, 0);
      for (int k = 1; k < kN; ++k) sum += jp(i, k) * jac(j, k);  // bounded: kN terms
      c(i, j) = sum;
      c(j, i) = sum;
    }
  }
  // A quadratic form of a positive semi-definite matrix: below zero only by rounding (then it is ~1e-30 s^2).
  out->time_std = c(0, 0) > 0.0 ? std::sqrt(c(0, 0)) : 0.0;
  for (int j = 0; j < kM; ++j) {  // bounded: kM columns
    out->time_point_covariance(j) = c(0, 1 + j);
    for (int i = 0; i < kM; ++i) out->point_covariance(i, j) = c(1 + i, 1 + j);  // bounded: kM rows
  }

  // Tangent basis at the landing point: u horizontal (e_z x n), v = n x u.
  const Vec3 w = mean.point - surface.centre;
  const Vec3 n = w * (1.0 / detail::norm3(w));
  Vec3 u(-n.y(), n.x(), 0.0);
  if (detail::norm3(u) < kVerticalNormalTolerance) u = detail::cross3(Vec3::UnitX(), n);
  u = u * (1.0 / detail::norm3(u));
  const Vec3 v = detail::cross3(n, u);
  out->tangent_u = u;
  out->tangent_v = v;
  const Vec3 cu = detail::mul(out->point_covariance, u);
  const Vec3 cv = detail::mul(out->point_covariance, v);
  out->tangent_covariance(0, 0) = detail::dot3(u, cu);
  out->tangent_covariance(1, 1) = detail::dot3(v, cv);
  out->tangent_covariance(0, 1) = detail::dot3(u, cv);
  out->tangent_covariance(1, 0) = out->tangent_covariance(0, 1);
  out->has_covariance = true;
  return out->status;
}

}  // namespace pavise
