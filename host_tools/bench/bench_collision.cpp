// Collision world throughput: configuration checks (boolean fast path, full report) and straight joint-space segment
// checks at the 1 cm resolution bound, on seeded random configurations inside the soft limits.
//   build/<dir>/host_tools/bench/bench_collision
#include <benchmark/benchmark.h>

#include <vector>

#include "collision_world.hpp"

namespace {

using pavise_host::ArmConfig;
using pavise_host::CollisionWorld;

const CollisionWorld& world() {
  static const CollisionWorld w{};
  return w;
}

constexpr std::size_t kPool = 4096;

const std::vector<ArmConfig>& pool() {
  static const std::vector<ArmConfig> qs = [] {
    std::vector<ArmConfig> v;
    std::uint64_t st = 20261213u;
    for (std::size_t i = 0; i < kPool; ++i)
      v.push_back(pavise_host::sample_config(st, world().lower_limits(), world().upper_limits()));
    return v;
  }();
  return qs;
}

// Pairs for segments: a random start and an end displaced by up to +-`span` rad per joint (lattice-neighbour scale
// for small spans, home-path scale for large ones).
std::vector<std::pair<ArmConfig, ArmConfig>> segments(double span) {
  std::vector<std::pair<ArmConfig, ArmConfig>> v;
  std::uint64_t st = 7u;
  const ArmConfig lo = ArmConfig::Constant(-span), hi = ArmConfig::Constant(span);
  for (std::size_t i = 0; i < 1024; ++i) {
    const ArmConfig a = pool()[i];
    v.push_back({a, a + pavise_host::sample_config(st, lo, hi)});
  }
  return v;
}

void BM_ConfigValid(benchmark::State& state) {
  const auto& qs = pool();
  std::size_t i = 0, valid = 0;
  for (auto _ : state) {
    const bool ok = world().is_valid(qs[i++ % kPool]);
    valid += ok;
    benchmark::DoNotOptimize(ok);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ConfigValid);

void BM_ConfigValidFreeOnly(benchmark::State& state) {
  // Worst case of the fast path: a free configuration checks every pair.
  static const std::vector<ArmConfig> free = [] {
    std::vector<ArmConfig> v;
    for (const auto& q : pool())
      if (world().is_valid(q)) v.push_back(q);
    return v;
  }();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world().is_valid(free[i++ % free.size()]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ConfigValidFreeOnly);

void BM_ConfigFullReport(benchmark::State& state) {
  const auto& qs = pool();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world().check(qs[i++ % kPool]).min_distance);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ConfigFullReport);

void BM_ConfigValidNoPrefilter(benchmark::State& state) {
  // Baseline: the same check with every pair sent to FCL's narrow phase.
  static const CollisionWorld raw{[] {
    pavise_host::CollisionWorldOptions o;
    o.prefilter = false;
    return o;
  }()};
  const auto& qs = pool();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(raw.is_valid(qs[i++ % kPool]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ConfigValidNoPrefilter);

void BM_Segment(benchmark::State& state) {
  const double span = static_cast<double>(state.range(0)) / 1000.0;
  const auto segs = segments(span);
  std::size_t i = 0, valid = 0, states = 0;
  for (auto _ : state) {
    const auto& s = segs[i++ % segs.size()];
    const auto r = world().check_segment(s.first, s.second);
    valid += r.valid;
    states += static_cast<std::size_t>(r.states_checked);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  state.counters["states_per_segment"] = static_cast<double>(states) / static_cast<double>(state.iterations());
}
// Span per joint in mrad: 44 ~ a 2.5 deg lattice step, 175 ~ 10 deg, 1000 ~ a long home path.
BENCHMARK(BM_Segment)->Arg(44)->Arg(175)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();
