// BallisticFilter::update and the landing estimate on decoded measurement streams: up to kMaxMeasurements points
// of a decoded parabola (fuzz_input.hpp) with decoded noise and time steps, mixed with raw-double measurements
// (any time, position and covariance bit pattern). Stops the fuzzer on a crash, a sanitizer report, or a break of
// estimator.hpp's contract: a measurement it does not use (invalid_input, out_of_order, rejected_by_gate) leaves the
// state unchanged bit for bit, a tracked state and covariance stay finite and symmetric, and the landing estimate
// makes at most kLandingCallsPerEstimate predict_landing calls and has finite fields when it says it has them.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <pavise/estimator.hpp>
#include <pavise/landing.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

constexpr int kMaxMeasurements = 64;

bool same_bits(const pavise::BallisticFilter& a, const pavise::Vec6& x, const pavise::Mat6& p, double t) {
  return std::memcmp(a.mean().data(), x.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.covariance().data(), p.data(), sizeof(double) * 36) == 0 && a.last_time() == t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pavise_fuzz::Reader in(data, size);
  pavise::BallisticFilter filter;
  const pavise::ObjectState truth = pavise_fuzz::read_object(in);
  const double sigma = in.uniform(1e-4, 0.3), step = in.uniform(0.001, 0.05);
  const int n = 2 + static_cast<int>(in.byte() % (kMaxMeasurements - 1));
  double t = 0.0;
  for (int i = 0; i < n; ++i) {  // bounded: kMaxMeasurements
    const std::uint8_t kind = in.byte();
    pavise::Measurement m;
    if (kind % 8u == 7u) {  // raw doubles: edge values
      m.time = in.raw();
      for (int k = 0; k < 3; ++k) m.position[k] = in.raw();
      for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c) m.covariance(r, c) = m.covariance(c, r) = in.raw();
    } else {
      t += kind % 8u == 6u ? -step : step;  // now and then a step back in time
      m.time = t;
      m.position = truth.position + truth.velocity * t;
      m.position.z() -= 0.5 * pavise::kGravity * t * t;
      const double jump = kind % 8u == 5u ? 1.0 : 0.0;  // now and then an outlier
      m.position += sigma * pavise::Vec3(in.uniform(-2.0, 2.0), in.uniform(-2.0, 2.0), in.uniform(-2.0, 2.0)) +
                    jump * in.direction();
      m.covariance = pavise::Mat3::Identity() * (sigma * sigma);
    }
    const pavise::Vec6 x0 = filter.mean();
    const pavise::Mat6 p0 = filter.covariance();
    const double t0 = filter.last_time();
    const pavise::TrackPhase phase0 = filter.phase();
    const Status st = filter.update(m);
    require(st == Status::kOk || st == Status::kInvalidInput || st == Status::kOutOfOrder ||
            st == Status::kRejectedByGate || st == Status::kTrackLost);
    if (st == Status::kInvalidInput || st == Status::kOutOfOrder ||
        (st == Status::kRejectedByGate && phase0 == pavise::TrackPhase::kTracking)) {
      require(filter.phase() == phase0);
      require(same_bits(filter, x0, p0, t0));
    }
    if (filter.phase() == pavise::TrackPhase::kTracking) {
      require(filter.mean().allFinite() && filter.covariance().allFinite());
      require(filter.covariance() == filter.covariance().transpose());
      pavise::LandingEstimate l;
      pavise::predict_landing(filter, pavise::default_surface(), &l);
      require(l.landing_calls <= pavise::kLandingCallsPerEstimate);
      if (l.has_landing) require(std::isfinite(l.time) && l.point.allFinite());
      if (l.has_covariance) {
        require(std::isfinite(l.time_std) && l.time_std >= 0.0 && l.point_covariance.allFinite());
        require(l.tangent_covariance.allFinite());
      }
    }
  }
  return 0;
}
