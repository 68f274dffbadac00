// The streaming blocker on the default table over decoded measurement streams: points of a decoded throw
// (fuzz_input.hpp) with decoded noise, rate and latency, now and then a deflection, a step back in time, an outlier
// or a raw-double measurement and processing time. Also the CRC-32 of the input bytes against a bitwise reference.
// Stops the fuzzer on a crash, a sanitizer report, or a break of blocker.hpp's contract: every update's work within
// its bound (one filter update, kLandingCallsPerEstimate landing calls, one plan or replan), plan_changed exactly for
// a start or a replan, a rejected update changing nothing, and the commanded state finite wherever it is defined.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <pavise/blocker.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>

#include "fuzz_input.hpp"

namespace {

using pavise::Status;
using pavise_fuzz::require;

constexpr int kMaxMeasurements = 96;

pavise::Planner g_planner;
pavise::Blocker g_blocker;
pavise::BlockerUpdate g_update;

std::uint32_t bitwise_crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!g_planner.ready()) {
    require(pavise::check_table_integrity(pavise::default_table()) == Status::kOk);
    require(g_planner.setup(pavise::default_table()) == Status::kOk);
    require(g_blocker.setup(&g_planner) == Status::kOk);
  }
  std::uint32_t crc = 0;
  require(pavise::crc32(data, size, &crc) == Status::kOk && crc == bitwise_crc32(data, size));

  pavise_fuzz::Reader in(data, size);
  g_blocker.reset();
  pavise::ObjectState truth = pavise_fuzz::read_object(in);
  const double sigma = in.uniform(1e-4, 0.3), step = in.uniform(0.002, 0.05), latency = in.uniform(0.0, 0.05);
  const int n = 2 + static_cast<int>(in.byte() % (kMaxMeasurements - 1));
  double t = 0.0, last_now = 0.0;
  for (int i = 0; i < n; ++i) {  // bounded: kMaxMeasurements
    const std::uint8_t kind = in.byte();
    pavise::Measurement m;
    double now = 0.0;
    if (kind % 16u == 15u) {  // raw doubles: edge values
      m.time = in.raw();
      for (int k = 0; k < 3; ++k) m.position[k] = in.raw();
      for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c) m.covariance(r, c) = m.covariance(c, r) = in.raw();
      now = in.raw();
    } else {
      if (kind % 16u == 14u) truth.velocity += pavise::Vec3(in.uniform(-2, 2), in.uniform(-2, 2), in.uniform(-2, 2));
      t += kind % 16u == 13u ? -step : step;
      m.time = t;
      m.position = truth.position + truth.velocity * t;
      m.position.z() -= 0.5 * pavise::kGravity * t * t;
      m.position += sigma * pavise::Vec3(in.uniform(-2.0, 2.0), in.uniform(-2.0, 2.0), in.uniform(-2.0, 2.0));
      if (kind % 16u == 12u) m.position += in.direction();  // an outlier
      m.covariance = pavise::Mat3::Identity() * (sigma * sigma);
      now = t + latency;
    }
    const pavise::BlockerPhase phase0 = g_blocker.phase();
    const std::uint32_t replans0 = g_blocker.replans();
    const Status st = g_blocker.update(m, now, &g_update);
    require(st == g_update.status);
    const pavise::BlockerWork& w = g_update.work;
    require(w.filter_updates <= 1 && w.landing_calls <= pavise::kLandingCallsPerEstimate);
    require(w.plans + w.replans <= 1);
    require(g_update.plan_changed == (g_update.action == pavise::BlockerAction::kStarted ||
                                      g_update.action == pavise::BlockerAction::kReplanned));
    require(g_blocker.replans() == replans0 + (g_update.action == pavise::BlockerAction::kReplanned ? 1u : 0u));
    if (st == Status::kInvalidInput || st == Status::kOutOfOrder) {
      require(!g_update.plan_changed && g_blocker.phase() == phase0);
    } else {
      last_now = now;
    }
    if (g_update.plan_changed) require(std::isfinite(g_blocker.execution_time()));
  }
  // The commanded state from the current motion's start on (and at home before any motion).
  const pavise::BlockerMotion cur = g_blocker.current();
  for (int k = 0; k < 8; ++k) {  // bounded: 8 samples
    const double ts = (cur.motion.path == nullptr && cur.motion.transition == nullptr ? last_now : cur.start) +
                      0.1 * static_cast<double>(k);
    pavise::TrajectorySample s;
    if (g_blocker.sample(ts, &s) == Status::kOk) require(s.position.allFinite() && s.velocity.allFinite());
  }
  return 0;
}
