// Update latency of the streaming blocker on the default table: p50 / p99 / max of Blocker::update over the stereo
// measurement streams of seeded §IV throws (host_tools/lib/stereo_sensor.hpp, first detection at --range), split by
// what the update did (filter + landing estimate only, a start, a replan), with the largest counted work per update
// next to its bound. Streams are made before any timing; every update is timed with steady_clock.
// Usage: bench_blocker [--throws=N] [--seed=S] [--range=METRES] [--noise=SCALE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <pavise/blocker.hpp>
#include <pavise/tables.hpp>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "latency_stats.hpp"
#include "stereo_sensor.hpp"
#include "throws.hpp"

int main(int argc, char** argv) {
  std::size_t throws = 500;
  std::uint64_t seed = 1;
  double range = 30.0, noise = 1.0;
  for (int i = 1; i < argc; ++i) {
    std::string v;
    if (pavise_bench::flag_value(argc, argv, i, "--throws", &v)) {
      throws = pavise_bench::parse_count(argv[0], "--throws", v);
    } else if (pavise_bench::flag_value(argc, argv, i, "--seed", &v)) {
      seed = pavise_bench::parse_count(argv[0], "--seed", v);
    } else if (pavise_bench::flag_value(argc, argv, i, "--range", &v)) {
      range = std::strtod(v.c_str(), nullptr);
    } else if (pavise_bench::flag_value(argc, argv, i, "--noise", &v)) {
      noise = std::strtod(v.c_str(), nullptr);
    } else {
      std::fprintf(stderr, "usage: bench_blocker [--throws=N] [--seed=S] [--range=METRES] [--noise=SCALE]\n");
      return 2;
    }
  }
  if (throws == 0 || !(range > 0.5) || !(noise >= 0.0)) {
    std::fprintf(stderr, "bench_blocker: --throws must be >= 1, --range > 0.5 m, --noise >= 0\n");
    return 2;
  }
  static pavise::Planner planner;
  static pavise::Blocker blocker;
  if (planner.setup(pavise::default_table()) != pavise::Status::kOk || blocker.setup(&planner) != pavise::Status::kOk) {
    std::fprintf(stderr, "bench_blocker: setup failed\n");
    return 1;
  }
  pavise_host::ThrowSampler sampler(seed);
  std::vector<std::vector<pavise_host::StereoMeasurement>> streams;
  for (std::size_t i = 0; i < throws; ++i) {
    const pavise_host::Throw t = sampler.next();
    pavise_host::StereoSensorOptions so;
    so.detection_range = range;
    so.noise_scale = noise;
    so.seed = seed * 0x9E3779B97F4A7C15ull + i;
    streams.push_back(pavise_host::stereo_measurements(so, t.start, t.aimed_time));
  }
  std::vector<double> all, idle, starts, replans;
  pavise::BlockerWork most{};
  std::uint32_t most_samples = 0;
  pavise::BlockerUpdate u;
  for (const auto& stream : streams) {
    blocker.reset();
    for (const pavise_host::StereoMeasurement& m : stream) {
      const auto t0 = std::chrono::steady_clock::now();
      blocker.update(m.measurement, m.arrival_time, &u);
      const auto t1 = std::chrono::steady_clock::now();
      const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
      all.push_back(us);
      if (u.work.replans > 0) {
        replans.push_back(us);
      } else if (u.work.plans > 0) {
        starts.push_back(us);
      } else {
        idle.push_back(us);
      }
      most.landing_calls = std::max(most.landing_calls, u.work.landing_calls);
      most.plans = std::max(most.plans, u.work.plans + u.work.replans);
      most.replan.motion_checks = std::max(most.replan.motion_checks, u.work.replan.motion_checks);
      most_samples = std::max(most_samples, u.work.replan.motion.samples);
      most.plan.ik_calls = std::max(most.plan.ik_calls, std::max(u.work.plan.ik_calls, u.work.replan.ik_calls));
    }
  }
  std::printf("table %s, %zu throws (seed %llu), first detection at %.1f m, noise x%.2f: %zu updates\n",
              pavise::default_table().name, throws, static_cast<unsigned long long>(seed), range, noise, all.size());
  std::printf("update latency [us]                p50        p99        max    updates\n");
  const struct {
    const char* name;
    const std::vector<double>* v;
  } rows[] = {{"all updates", &all},
              {"filter + landing only", &idle},
              {"with a start (plan)", &starts},
              {"with a replan", &replans}};
  for (const auto& r : rows) {
    const pavise_bench::LatencyStats s = pavise_bench::summarise(*r.v);
    std::printf("%-28s %10.2f %10.2f %10.2f %10zu\n", r.name, s.p50, s.p99, s.max, s.n);
  }
  std::printf(
      "largest work per update (bound): landing calls %u (%u), plans + replans %u (1), motion checks %u (%u), "
      "motion samples %u (%u), goal IK %u\n",
      most.landing_calls, pavise::kLandingCallsPerEstimate, most.plans, most.replan.motion_checks,
      pavise::kMaxReplanChecks, most_samples, pavise::kMaxMotionSamples, most.plan.ik_calls);
  return 0;
}
