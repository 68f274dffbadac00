// Replanning latency on the default table: p50 / p99 / max of Planner::replan (the CurrentMotion overload: sample
// the current plan at the splice, landing, candidates, durations, retime + joint range + motion check per examined
// transition) over seeded mid-motion scenarios (host_tools/lib/replan_scenarios.hpp: a §IV throw and its plan, a
// splice during its motion, a second estimate landing up to 0.3 m away), with the outcomes and the largest counted
// work per call next to its bound.
// Usage: bench_replan [--scenarios=N] [--seed=S] [--table=NAME] [--rounds=R] [--cap=METRES]
// (R passes over the scenarios, for profiling: the figures are over every call; --cap overrides the replan's
// clearance cap, for comparisons)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <pavise/planner.hpp>
#include <pavise/status.hpp>
#include <pavise/tables.hpp>
#include <string>
#include <thread>
#include <vector>

#include "latency_stats.hpp"
#include "replan_scenarios.hpp"

namespace {

pavise::Status transition_positions(const void* context, double t, pavise::JointVector* q) noexcept {
  pavise::TrajectorySample s;
  const pavise::Status st = pavise::sample(*static_cast<const pavise::RetimedTrajectory*>(context), t, &s);
  *q = s.position;
  return st;
}

struct Scenario {
  pavise::ObjectState second;
  double elapsed = 0.0;
  pavise::ReplanOptions options;
};

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 20000;
  std::uint64_t seed = 1;
  std::string table_name;
  std::size_t rounds = 1;
  double cap = pavise::ReplanOptions{}.motion.clearance_cap;  // --cap=X overrides kReplanClearanceCap
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--scenarios=", 12) == 0)
      n = std::strtoull(argv[i] + 12, nullptr, 10);
    else if (std::strncmp(argv[i], "--seed=", 7) == 0)
      seed = std::strtoull(argv[i] + 7, nullptr, 10);
    else if (std::strncmp(argv[i], "--table=", 8) == 0)
      table_name = argv[i] + 8;
    else if (std::strncmp(argv[i], "--rounds=", 9) == 0)
      rounds = std::strtoull(argv[i] + 9, nullptr, 10);
    else if (std::strncmp(argv[i], "--cap=", 6) == 0)
      cap = std::strtod(argv[i] + 6, nullptr);
    else {
      std::fprintf(stderr,
                   "usage: bench_replan [--scenarios=N] [--seed=S] [--table=NAME] [--rounds=R] [--cap=METRES]\n");
      return 2;
    }
  }
  const pavise::Table* t = table_name.empty() ? &pavise::default_table() : pavise::find_table(table_name.c_str());
  if (t == nullptr) return 2;
  static pavise::Planner planner;
  if (planner.setup(*t) != pavise::Status::kOk) return 2;

  // The scenarios and their current plans' trajectories, made before any timing (~5 KiB per trajectory).
  std::vector<Scenario> scenarios(n);
  std::vector<pavise::Trajectory> current(n);
  {
    pavise_host::ReplanScenarioSampler sampler(planner, seed);
    static pavise::Plan plan;
    for (std::size_t i = 0; i < n; ++i) {
      const pavise_host::ReplanScenario s = sampler.next(&plan);
      scenarios[i].second = s.second;
      scenarios[i].elapsed = s.elapsed;
      scenarios[i].options.reaction_latency = s.reaction_latency;
      scenarios[i].options.motion.clearance_cap = cap;
      current[i] = plan.trajectory;
    }
  }
  // Prefault the table (as bench_plan does: firmware has it in flash), then warm up on the first scenarios.
  {
    volatile std::uint32_t sink = 0;
    for (std::uint32_t k = 0; k < t->state_count; k += 512) sink = sink + t->position_code[k] + t->state_region[k];
    for (std::uint32_t k = 0; k <= t->cell_count; k += 256) sink = sink + t->cell_begin[k];
    for (std::uint32_t k = 0; k < t->region_count; k += 64)
      sink = sink + static_cast<std::uint32_t>(t->regions[k].attractor);
    (void)sink;
  }
  static pavise::Replan r;
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 500); ++i) {
    planner.replan(scenarios[i].second, pavise::CurrentMotion{&current[i], nullptr}, scenarios[i].elapsed,
                   scenarios[i].options, &r);
  }

  std::vector<double> all, accepted_us, check_us, per_sample_us;
  all.reserve(n * rounds);
  std::map<std::string, std::size_t> outcomes;
  pavise::ReplanWork most;  // the largest value of each counter over all calls
  double sum_samples = 0.0, sum_checks = 0.0, sum_pairs = 0.0, sum_exact = 0.0, sum_pair_tests = 0.0;
  std::size_t limit_rejections = 0, collision_rejections = 0, budget_rejections = 0;
  std::size_t by_checks[pavise::kMaxReplanChecks + 1] = {};
  double worst_us = 0.0;
  std::size_t worst_index = 0;
  // Linux throttles real-time tasks to 95 % of each second by default (sched_rt_runtime_us): under chrt -f a run
  // longer than that would see 50 ms pauses inside timed calls. Pausing 60 ms after every 0.4 s of work avoids it.
  std::this_thread::sleep_for(std::chrono::milliseconds(60));  // after making the scenarios and the warm-up
  auto busy_since = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < n * rounds; ++k) {
    if (std::chrono::steady_clock::now() - busy_since > std::chrono::milliseconds(400)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(60));
      busy_since = std::chrono::steady_clock::now();
    }
    const std::size_t i = k % n;
    const Scenario& s = scenarios[i];
    const pavise::CurrentMotion motion{&current[i], nullptr};
    const auto t0 = std::chrono::steady_clock::now();
    planner.replan(s.second, motion, s.elapsed, s.options, &r);
    const auto t1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    all.push_back(us);
    if (r.has_plan) {
      accepted_us.push_back(us);
      // The chosen transition's motion check again, alone (untimed by the figures above): its share of the call.
      pavise::MotionCheckResult check;
      const auto c0 = std::chrono::steady_clock::now();
      pavise::check_motion(&transition_positions, &r.trajectory, r.trajectory.duration, r.trajectory.peak_speed,
                           s.options.motion, &check);
      const double cus = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count();
      check_us.push_back(cus);
      per_sample_us.push_back(cus / check.work.samples);
    }
    if (us > worst_us) {
      worst_us = us;
      worst_index = i;
    }
    ++outcomes[pavise::status_name(r.status)];
    const pavise::ReplanWork& w = r.work;
    sum_samples += w.motion.samples;
    limit_rejections += w.limit_rejections;
    collision_rejections += w.collision_rejections;
    budget_rejections += w.budget_rejections;
    ++by_checks[std::min<std::uint32_t>(w.motion_checks, pavise::kMaxReplanChecks)];
    sum_checks += w.motion_checks;
    sum_pairs += w.motion.capsule_tests;
    sum_exact += w.motion.exact_tests;
    most.candidates = std::max(most.candidates, w.candidates);
    most.lookups = std::max(most.lookups, w.lookups);
    most.covered = std::max(most.covered, w.covered);
    most.ik_calls = std::max(most.ik_calls, w.ik_calls);
    most.durations = std::max(most.durations, w.durations);
    most.retimes = std::max(most.retimes, w.retimes);
    most.motion_checks = std::max(most.motion_checks, w.motion_checks);
    most.limit_rejections = std::max(most.limit_rejections, w.limit_rejections);
    most.collision_rejections = std::max(most.collision_rejections, w.collision_rejections);
    most.motion.samples = std::max(most.motion.samples, w.motion.samples);
    most.motion.pair_tests = std::max(most.motion.pair_tests, w.motion.pair_tests);
    sum_pair_tests += w.motion.pair_tests;
    most.motion.capsule_tests = std::max(most.motion.capsule_tests, w.motion.capsule_tests);
    most.motion.exact_tests = std::max(most.motion.exact_tests, w.motion.exact_tests);
    most.motion.gjk_iterations = std::max(most.motion.gjk_iterations, w.motion.gjk_iterations);
  }
  const pavise_bench::LatencyStats a = pavise_bench::summarise(all), b = pavise_bench::summarise(accepted_us);
  std::printf("table %s, %zu mid-motion scenarios (seed %llu) x %zu rounds, %.1f %% with a replan\n", t->name, n,
              static_cast<unsigned long long>(seed), rounds,
              100.0 * static_cast<double>(accepted_us.size()) / static_cast<double>(all.size()));
  std::printf("outcomes:");
  for (const auto& [name, count] : outcomes) std::printf(" %s %zu", name.c_str(), count);
  std::printf("\n%-34s %10s %10s %10s %10s\n", "replan latency [us]", "p50", "p99", "max", "mean");
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "all calls", a.p50, a.p99, a.max, a.mean);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "calls with a replan", b.p50, b.p99, b.max, b.mean);
  const pavise_bench::LatencyStats c = pavise_bench::summarise(check_us), d = pavise_bench::summarise(per_sample_us);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "  its chosen transition's check", c.p50, c.p99, c.max, c.mean);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "  that check per sample", d.p50, d.p99, d.max, d.mean);
  std::printf("slowest call: scenario %zu\n", worst_index);
  const double calls = static_cast<double>(all.size());
  std::printf(
      "mean work per call: motion checks %.2f, samples %.1f, pair tests %.1f, capsule tests %.1f, exact tests %.1f\n",
      sum_checks / calls, sum_samples / calls, sum_pair_tests / calls, sum_pairs / calls, sum_exact / calls);
  std::printf("transitions refused: %zu beyond the joint limits, %zu by the motion check, %zu over its sample budget\n",
              limit_rejections, collision_rejections, budget_rejections);
  std::printf("calls by motion checks:");
  for (std::uint32_t k = 0; k <= pavise::kMaxReplanChecks; ++k) std::printf(" %u: %zu", k, by_checks[k]);
  std::printf("\n");
  std::printf(
      "largest work per call (bound): candidates %u (%zu), lookups %u, ik %u, durations %u, retimes %u (%u), "
      "motion checks %u (%u), samples %u (%u), pair tests %u (%llu), capsule tests %u, exact tests %u, "
      "gjk iterations %u\n",
      most.candidates, pavise::kMaxCandidates, most.lookups, most.ik_calls, most.durations, most.retimes,
      pavise::kMaxReplanChecks, most.motion_checks, pavise::kMaxReplanChecks, most.motion.samples,
      pavise::kMaxReplanChecks * pavise::kMaxMotionSamples, most.motion.pair_tests,
      static_cast<unsigned long long>(pavise::kMaxReplanChecks * pavise::kMaxMotionPairTests),
      most.motion.capsule_tests, most.motion.exact_tests, most.motion.gjk_iterations);
  return 0;
}
