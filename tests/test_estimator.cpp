// Ballistic filter and landing uncertainty against true parabolas (docs/estimation.md).
//
// References, none sharing code with src/ballistic_filter.cpp:
// - consistency: seeded true throws seen through a stereo-like noise model (range-squared depth noise, linear
//   lateral noise, the covariance passed with each measurement); the mean NEES over N tracks must lie in the
//   two-sided 99.9 % interval of chi2(6 N) / N (Wilson-Hilferty quantiles), at several times along the track;
// - exactness: without process noise the filter's posterior is the weighted least-squares fit of a parabola with
//   known gravity to all measurements, computed here in batch form (normal equations, Eigen LDLT);
// - the landing: the normalised landing-time error and the tangent-plane NEES of the landing point over the same
//   tracks against chi2 bounds, the truth being predict_landing on the true state.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstring>
#include <limits>
#include <pavise/estimator.hpp>
#include <pavise/landing.hpp>
#include <random>
#include <vector>

#include "alloc_trap.hpp"
#include "cases.hpp"

namespace {

using pavise::BallisticFilter;
using pavise::EstimatorOptions;
using pavise::LandingEstimate;
using pavise::Mat3;
using pavise::Mat6;
using pavise::Measurement;
using pavise::ObjectState;
using pavise::Status;
using pavise::TrackPhase;
using pavise::Vec3;
using pavise::Vec6;

constexpr double kDt = 0.01;                         // 100 Hz
const Vec3 kCamera(0.02413, 0.0, 1.436625);          // head_plate_frame at the default torso height
constexpr double kDepthGain = 0.2 / (600.0 * 0.09);  // sigma_r = kDepthGain r^2 (sigma_d / (f b))
constexpr double kLateralGain = 0.5 / 600.0;         // sigma_l = kLateralGain r (sigma_px / f)

// Wilson-Hilferty approximation of the chi-square quantile with n degrees of freedom at standard-normal z.
double chi2_quantile(double n, double z) {
  const double a = 2.0 / (9.0 * n);
  const double c = 1.0 - a + z * std::sqrt(a);
  return n * c * c * c;
}
// Two-sided 99.9 % bounds: a run makes about twenty of these checks on seeded draws, and the draws differ between
// targets (Eigen's NEON products fuse multiply-adds in the test's own noise generation, so one rejection-sampling
// decision can shift every later draw): at 95 % a correct filter would fail somewhere about a third of the time.
constexpr double kZBound = 3.290526731491926;  // the 0.9995 standard-normal quantile

Vec3 truth_position(const ObjectState& s0, double t) {
  Vec3 p = s0.position + s0.velocity * t;
  p.z() -= 0.5 * pavise::kGravity * t * t;
  return p;
}
Vec3 truth_velocity(const ObjectState& s0, double t) {
  Vec3 v = s0.velocity;
  v.z() -= pavise::kGravity * t;
  return v;
}

Mat3 stereo_covariance(const Vec3& p) {
  const Vec3 d = p - kCamera;
  const double r = d.norm();
  const Vec3 u = d / r;
  const double sr = kDepthGain * r * r, sl = kLateralGain * r;
  return sr * sr * (u * u.transpose()) + sl * sl * (Mat3::Identity() - u * u.transpose());
}

struct Rng {
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(gen); }
  Vec3 normal3(const Mat3& cov) {
    const Mat3 l = Eigen::LLT<Mat3>(cov).matrixL();
    return l * Vec3(normal(), normal(), normal());
  }
  std::mt19937_64 gen;
};

// A throw from about 6 m in front of the robot aimed at the protective cap, and its flight until it enters the
// sphere (true landing time from predict_landing on the true initial state).
struct Throw {
  ObjectState s0;
  pavise::LandingPrediction landing;
};

Throw random_throw(Rng& rng) {
  for (;;) {
    Throw th;
    th.s0.position = Vec3(rng.uniform(5.5, 6.0), rng.uniform(-1.0, 1.0), rng.uniform(0.8, 1.6));
    const Vec3 aim(0.8, rng.uniform(-0.4, 0.4), rng.uniform(0.6, 1.3));
    const double flight = rng.uniform(0.8, 1.2);
    th.s0.velocity = (aim - th.s0.position) / flight;
    th.s0.velocity.z() += 0.5 * pavise::kGravity * flight;
    {
      pavise_test::NoHeapScope no_heap;
      th.landing = pavise::predict_landing(th.s0);
    }
    if (th.landing.has_landing && th.landing.time > 0.6) return th;
  }
}

Measurement measure(const Throw& th, double t, Rng& rng) {
  Measurement m;
  m.time = t;
  const Vec3 p = truth_position(th.s0, t);
  m.covariance = stereo_covariance(p);
  m.position = p + rng.normal3(m.covariance);
  return m;
}

Vec6 truth6(const Throw& th, double t) {
  Vec6 x;
  x << truth_position(th.s0, t), truth_velocity(th.s0, t);
  return x;
}

double nees(const Vec6& err, const Mat6& p) { return err.dot(p.ldlt().solve(err)); }

Status feed(BallisticFilter& f, const Measurement& m) {
  pavise_test::NoHeapScope no_heap;
  return f.update(m);
}

// The filter's observable state, bit for bit.
struct Snapshot {
  Vec6 x;
  Mat6 p;
  double last_time;
  TrackPhase phase;
  std::uint32_t length, tracks;
};
Snapshot snapshot(const BallisticFilter& f) {
  return {f.mean(), f.covariance(), f.last_time(), f.phase(), f.track_length(), f.tracks_started()};
}
bool same_bits(const Snapshot& a, const Snapshot& b) {
  return std::memcmp(a.x.data(), b.x.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.p.data(), b.p.data(), sizeof(double) * 36) == 0 &&
         std::memcmp(&a.last_time, &b.last_time, sizeof(double)) == 0 && a.phase == b.phase && a.length == b.length &&
         a.tracks == b.tracks;
}

// A filter that has tracked `n` measurements of a random throw.
BallisticFilter tracked(const Throw& th, Rng& rng, int n) {
  BallisticFilter f;
  for (int k = 0; k < n; ++k) {
    const Status s = feed(f, measure(th, k * kDt, rng));  // a correct measurement fails the gate 1 time in 1000
    EXPECT_TRUE(s == Status::kOk || s == Status::kRejectedByGate) << pavise::status_name(s);
  }
  return f;
}

// ---- consistency ------------------------------------------------------------------------------------------------

// Truth: the ballistic parabola, plus (process_noise q > 0) the exact discrete white-acceleration process the
// filter models: per axis and step, (dp, dv) ~ N(0, q [[dt^3/3, dt^2/2], [dt^2/2, dt]]).
void nees_run(double q, std::uint64_t stream) {
  const std::size_t n_tracks = pavise_test::cases(1000);
  constexpr int kCheck[] = {2, 5, 20, 50, 70};  // measurements used (2 = just initialised)
  constexpr int kChecks = sizeof(kCheck) / sizeof(kCheck[0]);
  // The two-point initialisation is exact without process noise only (with it, Q(dt) is added as an approximation).
  const int first_check = q > 0.0 ? 2 : 0;
  EstimatorOptions options;
  options.process_noise = q;
  double sum[kChecks] = {}, sum_pred = 0.0;
  std::size_t used[kChecks] = {}, used_pred = 0;
  std::size_t gated = 0, lost = 0;
  Rng rng(pavise_test::seed() ^ stream);
  const Eigen::Matrix2d q_axis =
      q * (Eigen::Matrix2d() << kDt * kDt * kDt / 3.0, kDt * kDt / 2.0, kDt * kDt / 2.0, kDt).finished();
  const Eigen::Matrix2d q_chol = q > 0.0 ? Eigen::Matrix2d(q_axis.llt().matrixL()) : Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < n_tracks; ++i) {
    const Throw th = random_throw(rng);
    BallisticFilter f;
    ASSERT_EQ(f.configure(options), Status::kOk);
    Vec6 x = truth6(th, 0.0);
    int next = 0;
    for (int k = 0; k < kCheck[kChecks - 1]; ++k) {
      if (k > 0) {  // advance the truth by one step
        for (int a = 0; a < 3; ++a) {
          const Eigen::Vector2d w = q_chol * Eigen::Vector2d(rng.normal(), rng.normal());
          x(a) += x(a + 3) * kDt + w(0);
          x(a + 3) += w(1);
        }
        x(2) -= 0.5 * pavise::kGravity * kDt * kDt;
        x(5) -= pavise::kGravity * kDt;
      }
      Measurement m;
      m.time = k * kDt;
      m.covariance = stereo_covariance(x.head<3>());
      m.position = x.head<3>() + rng.normal3(m.covariance);
      const Status s = feed(f, m);
      if (s == Status::kRejectedByGate) ++gated;
      // A false loss: early in a track the state error dominates the innovation, so one unlucky rejection is
      // followed by correlated ones; the filter then restarts (exactly initialised again) and stays consistent.
      if (s == Status::kTrackLost) ++lost;
      ASSERT_TRUE(s == Status::kOk || s == Status::kRejectedByGate || s == Status::kTrackLost)
          << pavise::status_name(s);
      if (k + 1 == kCheck[next]) {
        if (f.phase() == TrackPhase::kTracking) {
          // At the measurement's time: after a rejection the filter's own state is one step older.
          ObjectState e;
          Mat6 p;
          {
            pavise_test::NoHeapScope no_heap;
            ASSERT_EQ(f.state(m.time, &e, &p), Status::kOk);
          }
          Vec6 xe;
          xe << e.position, e.velocity;
          sum[next] += nees(xe - x, p);
          ++used[next];
        }
        ++next;
      }
    }
    if (f.phase() != TrackPhase::kTracking || q == 0.0) continue;  // without process noise: NEES invariant
    // A prediction 10 steps past the last measurement.
    for (int k = 0; k < 10; ++k) {
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector2d w = q_chol * Eigen::Vector2d(rng.normal(), rng.normal());
        x(a) += x(a + 3) * kDt + w(0);
        x(a + 3) += w(1);
      }
      x(2) -= 0.5 * pavise::kGravity * kDt * kDt;
      x(5) -= pavise::kGravity * kDt;
    }
    ObjectState m;
    Mat6 p;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(f.state(f.last_time() + 10 * kDt, &m, &p), Status::kOk);
    }
    Vec6 xp;
    xp << m.position, m.velocity;
    sum_pred += nees(xp - x, p);
    ++used_pred;
  }
  auto check = [](const char* what, double total, std::size_t count) {
    const double n = static_cast<double>(count);
    const double lo = chi2_quantile(6.0 * n, -kZBound) / n, hi = chi2_quantile(6.0 * n, kZBound) / n;
    const double mean = total / n;
    std::printf("NEES %s: mean %.4f over %zu tracks (99.9 %% bounds [%.4f, %.4f])\n", what, mean, count, lo, hi);
    EXPECT_GT(mean, lo) << what;
    EXPECT_LT(mean, hi) << what;
  };
  std::printf("process noise %g m^2/s^3:\n", q);
  for (int c = first_check; c < kChecks; ++c) {
    char what[64];
    std::snprintf(what, sizeof what, "after %2d measurements", kCheck[c]);
    EXPECT_GE(used[c], n_tracks - lost);
    check(what, sum[c], used[c]);
  }
  if (used_pred > 0) check("predicted 0.1 s past the last", sum_pred, used_pred);
  std::printf("gated correct measurements: %zu of %zu; tracks lost (and restarted): %zu\n", gated,
              n_tracks * static_cast<std::size_t>(kCheck[kChecks - 1]), lost);
  EXPECT_LE(lost, n_tracks / 1000 + 1);
}

TEST(BallisticFilter, NeesWithinChiSquareBoundsAlongTheTrack) { nees_run(0.0, 0x4E454553ull); }

TEST(BallisticFilter, NeesWithProcessNoise) { nees_run(1.0, 0x4E455351ull); }

// Without process noise the posterior is the batch weighted least-squares fit (state at the last time t_n):
// z_k = p + (t_k - t_n) v - g/2 (t_k - t_n)^2 e_z + n_k.
TEST(BallisticFilter, EqualsBatchWeightedLeastSquares) {
  Rng rng(pavise_test::seed() ^ 0x574C53ull);
  for (int trial = 0; trial < 20; ++trial) {
    const Throw th = random_throw(rng);
    BallisticFilter f;
    std::vector<Measurement> ms;
    const int n = 2 + trial * 3;
    for (int k = 0; k < n; ++k) {
      ms.push_back(measure(th, 0.3 + k * kDt, rng));
      ASSERT_EQ(feed(f, ms.back()), Status::kOk);
    }
    const double tn = ms.back().time;
    Eigen::Matrix<long double, 6, 6> info = Eigen::Matrix<long double, 6, 6>::Zero();
    Eigen::Matrix<long double, 6, 1> rhs = Eigen::Matrix<long double, 6, 1>::Zero();
    for (const Measurement& m : ms) {
      const long double tau = static_cast<long double>(m.time) - static_cast<long double>(tn);
      Eigen::Matrix<long double, 3, 6> h;
      h << Eigen::Matrix<long double, 3, 3>::Identity(), tau * Eigen::Matrix<long double, 3, 3>::Identity();
      const Eigen::Matrix<long double, 3, 3> w = m.covariance.cast<long double>().inverse();
      Eigen::Matrix<long double, 3, 1> z = m.position.cast<long double>();
      z.z() += 0.5L * static_cast<long double>(pavise::kGravity) * tau * tau;
      info += h.transpose() * w * h;
      rhs += h.transpose() * w * z;
    }
    const Eigen::Matrix<long double, 6, 6> cov = info.inverse();
    const Eigen::Matrix<long double, 6, 1> mean = cov * rhs;
    for (int i = 0; i < 6; ++i) {
      const double sd = std::sqrt(static_cast<double>(cov(i, i)));
      EXPECT_NEAR(f.mean()(i), static_cast<double>(mean(i)), 1e-6 * sd) << "n " << n << " component " << i;
      for (int j = 0; j < 6; ++j) {
        const double scale = std::sqrt(static_cast<double>(cov(i, i) * cov(j, j)));
        EXPECT_NEAR(f.covariance()(i, j), static_cast<double>(cov(i, j)), 1e-6 * scale) << "n " << n;
      }
    }
  }
}

TEST(BallisticFilter, LandingUncertaintyIsConsistent) {
  const std::size_t n_tracks = pavise_test::cases(1000);
  constexpr int kCheck[] = {20, 40, 60};
  constexpr int kChecks = sizeof(kCheck) / sizeof(kCheck[0]);
  // After 0.2 s (the object ~4.5 m away) sigma_t is ~60 ms and the landing is visibly non-linear in the state over
  // one sigma: the linearised sigma overstates the spread by ~7 %, the mean error is -0.2 sigma, and ~7 % of the
  // means miss the sphere (printed, not asserted). From 0.4 s on (sigma_t ~10 ms) first order holds: asserted. The
  // mean normalised error is printed only: its second-order bias (~ -0.03 sigma) is resolved by 5000 tracks.
  constexpr int kFirstAsserted = 1;
  double sz[kChecks] = {}, sz2[kChecks] = {}, st[kChecks] = {}, sigma[kChecks] = {};
  std::size_t used[kChecks] = {};
  Rng rng(pavise_test::seed() ^ 0x4C414E44ull);
  const pavise::SphericalCap cap = pavise::default_surface();
  for (std::size_t i = 0; i < n_tracks; ++i) {
    const Throw th = random_throw(rng);
    BallisticFilter f;
    int next = 0;
    for (int k = 0; k < kCheck[kChecks - 1]; ++k) {
      const Status s = feed(f, measure(th, k * kDt, rng));
      ASSERT_TRUE(s == Status::kOk || s == Status::kRejectedByGate || s == Status::kTrackLost);
      if (k + 1 != kCheck[next]) continue;
      LandingEstimate le;
      Status ls;
      {
        pavise_test::NoHeapScope no_heap;
        ls = pavise::predict_landing(f, cap, &le);
      }
      EXPECT_LE(le.landing_calls, pavise::kLandingCallsPerEstimate);
      if (le.has_covariance) {
        EXPECT_EQ(le.landing_calls, pavise::kLandingCallsPerEstimate);
        EXPECT_TRUE(ls == Status::kOk || ls == Status::kOutsideCap);
        const double z = (le.time - th.landing.time) / le.time_std;
        sz[next] += z;
        sz2[next] += z * z;
        sigma[next] += le.time_std;
        const Vec3 e = le.point - th.landing.point;
        const Eigen::Vector2d e2(e.dot(le.tangent_u), e.dot(le.tangent_v));
        st[next] += e2.dot(le.tangent_covariance.ldlt().solve(e2));
        ++used[next];
      }
      ++next;
    }
  }
  for (int c = 0; c < kChecks; ++c) {
    const double n = static_cast<double>(used[c]);
    if (c >= kFirstAsserted) {
      ASSERT_GT(n, 0.99 * static_cast<double>(n_tracks));
    }
    const double mean = sz[c] / n;
    const double var = (sz2[c] - n * mean * mean) / (n - 1.0);
    const double vlo = chi2_quantile(n - 1.0, -kZBound) / (n - 1.0), vhi = chi2_quantile(n - 1.0, kZBound) / (n - 1.0);
    const double tlo = chi2_quantile(2.0 * n, -kZBound) / n, thi = chi2_quantile(2.0 * n, kZBound) / n;
    std::printf(
        "landing after %2d measurements (%zu tracks, mean sigma_t %.2f ms): time error / sigma: mean %+.4f, variance "
        "%.4f (99.9 %% bounds [%.4f, %.4f]); tangent-plane NEES %.4f (bounds [%.4f, %.4f])\n",
        kCheck[c], used[c], 1e3 * sigma[c] / n, mean, var, vlo, vhi, st[c] / n, tlo, thi);
    if (c < kFirstAsserted) continue;  // reported only: see kFirstAsserted
    EXPECT_GT(var, vlo) << kCheck[c];
    EXPECT_LT(var, vhi) << kCheck[c];
    EXPECT_GT(st[c] / n, tlo) << kCheck[c];
    EXPECT_LT(st[c] / n, thi) << kCheck[c];
  }
}

// ---- gate, loss and recovery ------------------------------------------------------------------------------------

TEST(BallisticFilter, OutliersAreRejectedAndLeaveTheStateUnchanged) {
  Rng rng(pavise_test::seed() ^ 0x4F55544Cull);
  for (int trial = 0; trial < 50; ++trial) {
    const Throw th = random_throw(rng);
    BallisticFilter f = tracked(th, rng, 30);
    const Snapshot before = snapshot(f);
    Measurement bad = measure(th, 30 * kDt, rng);
    const Vec3 dir = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    bad.position += 1.0 * dir;  // a 1 m jump
    EXPECT_EQ(feed(f, bad), Status::kRejectedByGate);
    EXPECT_TRUE(same_bits(before, snapshot(f)));
    EXPECT_EQ(f.consecutive_rejections(), 1u);
    EXPECT_EQ(feed(f, measure(th, 31 * kDt, rng)), Status::kOk);
    EXPECT_EQ(f.consecutive_rejections(), 0u);
  }
}

TEST(BallisticFilter, LostTrackRecoversFromTheNextMeasurements) {
  Rng rng(pavise_test::seed() ^ 0x4C4F5354ull);
  const Throw a = random_throw(rng);
  Throw b = a;
  b.s0.position += Vec3(0.0, 1.0, 0.0);  // another object 1 m to the side
  BallisticFilter f = tracked(a, rng, 30);
  const std::uint32_t k = f.options().max_consecutive_rejections;
  for (std::uint32_t i = 1; i < k; ++i) EXPECT_EQ(feed(f, measure(b, (29 + i) * kDt, rng)), Status::kRejectedByGate);
  EXPECT_EQ(feed(f, measure(b, (29 + k) * kDt, rng)), Status::kTrackLost);
  EXPECT_EQ(f.phase(), TrackPhase::kInitialising);
  EXPECT_EQ(f.tracks_started(), 2u);
  for (int i = 1; i <= 40; ++i) EXPECT_EQ(feed(f, measure(b, (29 + k + i) * kDt, rng)), Status::kOk);
  const Vec6 err = f.mean() - truth6(b, f.last_time());
  EXPECT_LT(nees(err, f.covariance()), 22.46);  // chi2(6) at 99.9 %
}

TEST(BallisticFilter, GapStartsANewTrack) {
  Rng rng(pavise_test::seed() ^ 0x474150ull);
  const Throw th = random_throw(rng);
  BallisticFilter f = tracked(th, rng, 10);
  EXPECT_EQ(feed(f, measure(th, 9 * kDt + 0.51, rng)), Status::kTrackLost);
  EXPECT_EQ(f.phase(), TrackPhase::kInitialising);
}

TEST(BallisticFilter, ImplausibleInitialPairIsDropped) {
  BallisticFilter f;
  Measurement m;
  m.position = Vec3(5.0, 0.0, 1.0);
  m.covariance = 1e-4 * Mat3::Identity();
  EXPECT_EQ(feed(f, m), Status::kOk);
  EXPECT_EQ(f.phase(), TrackPhase::kInitialising);
  m.time = 0.01;
  m.position.y() += 1.0;  // 100 m/s sideways
  EXPECT_EQ(feed(f, m), Status::kTrackLost);
  EXPECT_EQ(f.phase(), TrackPhase::kInitialising);
  m.time = 0.02;
  m.position.x() -= 0.06;  // 6 m/s
  EXPECT_EQ(feed(f, m), Status::kOk);
  EXPECT_EQ(f.phase(), TrackPhase::kTracking);
  EXPECT_NEAR(f.mean()(3), -6.0, 1e-9);
}

// ---- misuse -------------------------------------------------------------------------------------------------------

TEST(BallisticFilter, InvalidMeasurementsLeaveTheStateUnchanged) {
  Rng rng(pavise_test::seed() ^ 0x494E56ull);
  const Throw th = random_throw(rng);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (int initialised = 0; initialised < 3; ++initialised) {  // empty, initialising, tracking
    BallisticFilter f = tracked(th, rng, initialised == 2 ? 20 : initialised);
    const Measurement good = measure(th, 20 * kDt, rng);
    std::vector<std::pair<Measurement, Status>> cases;
    auto add = [&](auto edit, Status want) {
      Measurement m = good;
      edit(m);
      cases.emplace_back(m, want);
    };
    for (double bad : {nan, inf, -inf}) {
      add([&](Measurement& m) { m.time = bad; }, Status::kInvalidInput);
      for (int i = 0; i < 3; ++i) add([&](Measurement& m) { m.position(i) = bad; }, Status::kInvalidInput);
      for (int i = 0; i < 9; ++i) add([&](Measurement& m) { m.covariance(i) = bad; }, Status::kInvalidInput);
    }
    add([](Measurement& m) { m.time = 2e6; }, Status::kInvalidInput);
    add([](Measurement& m) { m.position.x() = 2e3; }, Status::kInvalidInput);
    add([](Measurement& m) { m.covariance(0, 1) += 1e-3; }, Status::kInvalidInput);          // not symmetric
    add([](Measurement& m) { m.covariance(2, 2) = -1e-4; }, Status::kInvalidInput);          // negative variance
    add([](Measurement& m) { m.covariance = Mat3::Ones() * 1e-4; }, Status::kInvalidInput);  // singular
    add([](Measurement& m) { m.covariance = Mat3::Zero(); }, Status::kInvalidInput);
    add([](Measurement& m) { m.covariance(1, 1) = 2e6; }, Status::kInvalidInput);  // above kMaxMeasurementVariance
    add(
        [](Measurement& m) {  // symmetric, positive diagonal, indefinite
          m.covariance << 1, 0.9, 0.9, 0.9, 1, -0.9, 0.9, -0.9, 1;
        },
        Status::kInvalidInput);
    if (initialised > 0) {
      add([&](Measurement& m) { m.time = f.last_time(); }, Status::kOutOfOrder);
      add([&](Measurement& m) { m.time = f.last_time() - 0.005; }, Status::kOutOfOrder);
    }
    for (const auto& [m, want] : cases) {
      const Snapshot before = snapshot(f);
      const std::uint32_t rejections = f.consecutive_rejections();
      EXPECT_EQ(feed(f, m), want);
      EXPECT_TRUE(same_bits(before, snapshot(f)));
      EXPECT_EQ(rejections, f.consecutive_rejections());
    }
    if (initialised > 0) {
      EXPECT_EQ(feed(f, good), Status::kOk);  // and the filter still works
    }
  }
}

TEST(BallisticFilter, StateQueries) {
  ObjectState m;
  Mat6 p;
  BallisticFilter f;
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(f.state(0.0, &m, &p), Status::kNoTrack);
  Measurement a;
  a.position = Vec3(5, 0, 1);
  a.covariance = 1e-4 * Mat3::Identity();
  EXPECT_EQ(f.update(a), Status::kOk);
  EXPECT_EQ(f.state(0.0, &m, &p), Status::kNoTrack);
  a.time = 0.01;
  a.position.x() -= 0.06;
  EXPECT_EQ(f.update(a), Status::kOk);
  EXPECT_EQ(f.state(0.0, &m, &p), Status::kOutOfOrder);
  EXPECT_EQ(f.state(std::numeric_limits<double>::quiet_NaN(), &m, &p), Status::kInvalidInput);
  EXPECT_EQ(f.state(0.01 + pavise::kMaxPredictionHorizon + 0.1, &m, &p), Status::kInvalidInput);
  EXPECT_EQ(f.state(0.02, nullptr, &p), Status::kInvalidInput);
  EXPECT_EQ(f.state(0.02, &m, nullptr), Status::kInvalidInput);
  ASSERT_EQ(f.state(0.01, &m, &p), Status::kOk);  // at the last time: the stored state exactly
  EXPECT_EQ(m.position, f.mean().head<3>());
  EXPECT_EQ(m.velocity, f.mean().tail<3>());
  EXPECT_EQ(p, f.covariance());
  ASSERT_EQ(f.state(0.51, &m, &p), Status::kOk);
  EXPECT_NEAR(m.velocity.z(), f.mean()(5) - pavise::kGravity * 0.5, 1e-12);
  EXPECT_EQ(p, p.transpose());
}

TEST(BallisticFilter, OptionsAreValidated) {
  BallisticFilter f;
  auto with = [](auto edit) {
    EstimatorOptions o;
    edit(o);
    return o;
  };
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(f.configure(EstimatorOptions{}), Status::kOk);
  EXPECT_EQ(f.configure(with([](EstimatorOptions& o) { o.process_noise = -1.0; })), Status::kInvalidInput);
  EXPECT_EQ(f.configure(with([](EstimatorOptions& o) { o.init_velocity_std = 0.0; })), Status::kInvalidInput);
  EXPECT_EQ(f.configure(with([](EstimatorOptions& o) { o.gate_threshold = std::nan(""); })), Status::kInvalidInput);
  EXPECT_EQ(f.configure(with([](EstimatorOptions& o) { o.max_consecutive_rejections = 0; })), Status::kInvalidInput);
  EXPECT_EQ(f.configure(with([](EstimatorOptions& o) { o.max_gap = 0.0; })), Status::kInvalidInput);
  EXPECT_EQ(f.configure(with([](EstimatorOptions& o) { o.process_noise = 0.1; })), Status::kOk);
  EXPECT_EQ(f.options().process_noise, 0.1);
}

TEST(BallisticFilter, LandingStatuses) {
  const pavise::SphericalCap cap = pavise::default_surface();
  BallisticFilter f;
  LandingEstimate le;
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_EQ(pavise::predict_landing(f, cap, &le), Status::kNoTrack);
    EXPECT_EQ(pavise::predict_landing(f, cap, nullptr), Status::kInvalidInput);
  }
  // Moving away from the robot: no landing, one call.
  Measurement m;
  m.position = Vec3(5, 0, 1);
  m.covariance = 1e-4 * Mat3::Identity();
  EXPECT_EQ(feed(f, m), Status::kOk);
  m.time = 0.01;
  m.position.x() += 0.06;
  EXPECT_EQ(feed(f, m), Status::kOk);
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_EQ(pavise::predict_landing(f, cap, &le), Status::kMissesSphere);
  }
  EXPECT_FALSE(le.has_landing);
  EXPECT_EQ(le.landing_calls, 1u);
  pavise::SphericalCap broken = cap;
  broken.radius = -1.0;
  {
    pavise_test::NoHeapScope no_heap;
    EXPECT_EQ(pavise::predict_landing(f, broken, &le), Status::kInvalidSurface);
  }
}

}  // namespace
