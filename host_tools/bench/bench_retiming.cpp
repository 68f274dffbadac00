// Retiming from a moving state: one 7-joint retime() per call (per-joint optima, synchronisation, phases and
// ranges), minimum_retime_duration() alone, and sample(). Inputs: seeded mid-motion states of the PR2 arm under the
// MoveIt limits (positions inside the soft limits, velocities anywhere within the limits, goals inside the soft
// limits, continuous joints unwrapped the short way), cycled; a second pool puts every joint's goal at its braking
// point (the double-double branch, and overshoots). Before the Google Benchmarks, a per-call p50/p99/max pass over
// every state (steady_clock around each call, so the figures include ~20 ns of clock overhead):
//   build/<dir>/host_tools/bench/bench_retiming [--states=4096] [--rounds=50] [Google Benchmark flags]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <pavise/retiming.hpp>
#include <pavise/robot.hpp>
#include <random>
#include <vector>

namespace {

std::size_t g_states = 4096;
std::size_t g_rounds = 50;

struct State {
  pavise::JointVector q0, v0, goal;
};

pavise::JointLimits limits() {
  pavise::JointLimits l;
  l.max_velocity = pavise::robot::moveit_max_velocity();
  l.max_acceleration = pavise::robot::moveit_max_acceleration();
  return l;
}

std::vector<State> make_states(bool at_braking_point) {
  std::mt19937_64 rng(at_braking_point ? 7u : 20261213u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  const pavise::JointLimits l = limits();
  std::vector<State> v(g_states);
  for (State& s : v) {
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      s.q0(j) = lo(j) + (hi(j) - lo(j)) * U(rng);
      s.v0(j) = l.max_velocity(j) * (2.0 * U(rng) - 1.0);
      s.goal(j) = lo(j) + (hi(j) - lo(j)) * U(rng);
      if (at_braking_point) s.goal(j) = s.q0(j) + s.v0(j) * std::fabs(s.v0(j)) / (2.0 * l.max_acceleration(j));
    }
    if (!at_braking_point) s.goal = pavise::robot::unwrap_toward(s.q0, s.goal);
  }
  return v;
}

const std::vector<State>& mid_motion() {
  static const std::vector<State> v = make_states(false);
  return v;
}
const std::vector<State>& braking_point() {
  static const std::vector<State> v = make_states(true);
  return v;
}

void BM_Retime(benchmark::State& st, const std::vector<State>& (*pool)()) {
  const std::vector<State>& v = pool();
  const pavise::JointLimits l = limits();
  static pavise::RetimedTrajectory tr;
  std::size_t i = 0;
  for (auto _ : st) {
    const State& s = v[i];
    i = i + 1 == v.size() ? 0 : i + 1;
    benchmark::DoNotOptimize(pavise::retime(s.q0, s.v0, s.goal, l, &tr));
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(BM_Retime, mid_motion, mid_motion);
BENCHMARK_CAPTURE(BM_Retime, braking_point, braking_point);

void BM_RetimeLater(benchmark::State& st) {
  const std::vector<State>& v = mid_motion();
  const pavise::JointLimits l = limits();
  static pavise::RetimedTrajectory tr;
  std::size_t i = 0;
  for (auto _ : st) {
    const State& s = v[i];
    i = i + 1 == v.size() ? 0 : i + 1;
    benchmark::DoNotOptimize(pavise::retime(s.q0, s.v0, s.goal, l, 6.0, &tr));  // every joint stretched
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RetimeLater);

void BM_MinimumDuration(benchmark::State& st) {
  const std::vector<State>& v = mid_motion();
  const pavise::JointLimits l = limits();
  std::size_t i = 0;
  for (auto _ : st) {
    const State& s = v[i];
    i = i + 1 == v.size() ? 0 : i + 1;
    double T = 0.0;
    benchmark::DoNotOptimize(pavise::minimum_retime_duration(s.q0, s.v0, s.goal, l, &T));
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_MinimumDuration);

void BM_Sample(benchmark::State& st) {
  const State& s = mid_motion()[0];
  static pavise::RetimedTrajectory tr;
  pavise::retime(s.q0, s.v0, s.goal, limits(), &tr);
  pavise::TrajectorySample out;
  double t = 0.0;
  const double dt = tr.duration / 997.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(pavise::sample(tr, t, &out));
    benchmark::ClobberMemory();
    t = t + dt > tr.duration ? 0.0 : t + dt;
  }
}
BENCHMARK(BM_Sample);

// p50 / p99 / max of single retime() calls over every state of a pool, g_rounds times.
void percentiles(const char* name, const std::vector<State>& v) {
  const pavise::JointLimits l = limits();
  static pavise::RetimedTrajectory tr;
  std::vector<double> ns;
  ns.reserve(v.size() * g_rounds);
  for (std::size_t r = 0; r < g_rounds; ++r) {
    for (const State& s : v) {
      const auto t0 = std::chrono::steady_clock::now();
      const pavise::Status status = pavise::retime(s.q0, s.v0, s.goal, l, &tr);
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(status);
      if (status != pavise::Status::kOk) {
        std::fprintf(stderr, "retime failed: %s\n", pavise::to_string(status));
        std::exit(1);
      }
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
  }
  std::sort(ns.begin(), ns.end());
  auto at = [&](double q) { return ns[static_cast<std::size_t>(q * static_cast<double>(ns.size() - 1))]; };
  std::printf("retime %-14s %zu calls: p50 %.0f ns, p99 %.0f ns, max %.0f ns per 7-joint trajectory\n", name, ns.size(),
              at(0.5), at(0.99), ns.back());
}

}  // namespace

int main(int argc, char** argv) {
  // Own flags first; the rest go to Google Benchmark.
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--states=", 9) == 0) {
      g_states = std::max<std::size_t>(1, std::strtoull(argv[i] + 9, nullptr, 10));
    } else if (std::strncmp(argv[i], "--rounds=", 9) == 0) {
      g_rounds = std::max<std::size_t>(1, std::strtoull(argv[i] + 9, nullptr, 10));
    } else {
      rest.push_back(argv[i]);
    }
  }
  percentiles("mid_motion", mid_motion());
  percentiles("braking_point", braking_point());
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
