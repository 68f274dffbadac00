// The runtime motion check against FCL on the same inputs: one configuration (the tables' collision world with its
// exact capsule prefilter, and FCL's narrow phase on every pair), straight joint-space segments (the tables' 1 cm
// segment check) and planned trajectories (FCL every 2 ms, as the plan verifier samples them).
//   build/<dir>/host_tools/bench/bench_motion_check
#include <benchmark/benchmark.h>

#include <pavise/motion_check.hpp>
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>
#include <vector>

#include "collision_world.hpp"
#include "throws.hpp"

namespace {

using pavise_host::ArmConfig;
using pavise_host::CollisionWorld;

const CollisionWorld& world() {
  static const CollisionWorld w{};
  return w;
}

const CollisionWorld& raw_world() {  // every pair to FCL's narrow phase
  static const CollisionWorld w{[] {
    pavise_host::CollisionWorldOptions o;
    o.prefilter = false;
    return o;
  }()};
  return w;
}

constexpr std::size_t kPool = 4096;

// The same seeded pool as bench_collision: uniform in the soft limits, 63 % free.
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

const std::vector<ArmConfig>& free_pool() {
  static const std::vector<ArmConfig> qs = [] {
    std::vector<ArmConfig> v;
    for (const auto& q : pool())
      if (world().is_valid(q) && pavise::check_configuration(q) == pavise::Status::kOk) v.push_back(q);
    return v;
  }();
  return qs;
}

void BM_RuntimeConfig(benchmark::State& state) {
  const auto& qs = pool();
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const bool ok = pavise::check_configuration(qs[i++ % kPool]) == pavise::Status::kOk;
    free += ok;
    benchmark::DoNotOptimize(ok);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RuntimeConfig);

void BM_FclConfig(benchmark::State& state) {
  const auto& qs = pool();
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const bool ok = world().is_valid(qs[i++ % kPool]);
    free += ok;
    benchmark::DoNotOptimize(ok);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FclConfig);

void BM_FclNarrowPhaseConfig(benchmark::State& state) {
  const auto& qs = pool();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(raw_world().is_valid(qs[i++ % kPool]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FclNarrowPhaseConfig);

// The worst case of both: a free configuration examines every pair.
void BM_RuntimeConfigFree(benchmark::State& state) {
  const auto& qs = free_pool();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pavise::check_configuration(qs[i++ % qs.size()]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_RuntimeConfigFree);

void BM_FclConfigFree(benchmark::State& state) {
  const auto& qs = free_pool();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(world().is_valid(qs[i++ % qs.size()]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FclConfigFree);

// Segments: a pool start and an end displaced by up to +-span rad per joint (as bench_collision).
struct Segment {
  pavise::JointVector a, b;
};
pavise::Status segment_sampler(const void* context, double t, pavise::JointVector* q) {
  const auto* s = static_cast<const Segment*>(context);
  *q = s->a + t * (s->b - s->a);
  return pavise::Status::kOk;
}

std::vector<Segment> segments(double span) {
  std::vector<Segment> v;
  std::uint64_t st = 7u;
  const ArmConfig lo = ArmConfig::Constant(-span), hi = ArmConfig::Constant(span);
  for (std::size_t i = 0; i < 1024; ++i) {
    const ArmConfig a = pool()[i];
    v.push_back({a, a + pavise_host::sample_config(st, lo, hi)});
  }
  return v;
}

void BM_RuntimeSegment(benchmark::State& state) {
  const auto segs = segments(static_cast<double>(state.range(0)) / 1000.0);
  std::size_t i = 0, free = 0, samples = 0;
  for (auto _ : state) {
    const Segment& s = segs[i++ % segs.size()];
    pavise::MotionCheckResult r;
    pavise::check_motion(&segment_sampler, &s, 1.0, (s.b - s.a).cwiseAbs(), pavise::MotionCheckOptions{}, &r);
    free += r.status == pavise::Status::kOk;
    samples += r.work.samples;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(state.iterations());
  state.counters["samples_per_segment"] = static_cast<double>(samples) / static_cast<double>(state.iterations());
}
// Span per joint in mrad: 44 ~ a 2.5 deg lattice step, 175 ~ 10 deg, 1000 ~ a long home path.
BENCHMARK(BM_RuntimeSegment)->Arg(44)->Arg(175)->Arg(1000);

void BM_FclSegment(benchmark::State& state) {
  const auto segs = segments(static_cast<double>(state.range(0)) / 1000.0);
  std::size_t i = 0, free = 0, states = 0;
  for (auto _ : state) {
    const Segment& s = segs[i++ % segs.size()];
    const auto r = world().check_segment(s.a, s.b);
    free += r.valid;
    states += static_cast<std::size_t>(r.states_checked);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(state.iterations());
  state.counters["states_per_segment"] = static_cast<double>(states) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FclSegment)->Arg(44)->Arg(175)->Arg(1000);

// Planned trajectories of the default table (seeded throws of the paper's protocol).
const std::vector<pavise::Trajectory>& plans() {
  static const std::vector<pavise::Trajectory> v = [] {
    std::vector<pavise::Trajectory> out;
    pavise_host::ThrowSampler sampler(1);
    static pavise::Plan plan;
    while (out.size() < 64) {
      pavise::plan_block(pavise::default_table(), sampler.next().start, pavise::PlanOptions{}, &plan);
      if (plan.has_plan) out.push_back(plan.trajectory);
    }
    return out;
  }();
  return v;
}

void BM_RuntimeTrajectory(benchmark::State& state) {
  const auto& tr = plans();
  std::size_t i = 0, samples = 0;
  for (auto _ : state) {
    pavise::MotionCheckResult r;
    pavise::check_trajectory(tr[i++ % tr.size()], pavise::MotionCheckOptions{}, &r);
    samples += r.work.samples;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["samples_per_trajectory"] = static_cast<double>(samples) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RuntimeTrajectory);

void BM_FclTrajectory2ms(benchmark::State& state) {
  const auto& tr = plans();
  std::size_t i = 0;
  for (auto _ : state) {
    const pavise::Trajectory& t = tr[i++ % tr.size()];
    bool ok = true;
    for (double time = 0.0; time <= t.duration && ok; time += 0.002) {
      pavise::TrajectorySample s;
      pavise::sample(t, time, &s);
      ok = world().is_valid(s.position);
    }
    benchmark::DoNotOptimize(ok);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FclTrajectory2ms);

}  // namespace

BENCHMARK_MAIN();
