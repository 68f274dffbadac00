// Planning latency of plan_block on the default table: p50 / p99 / max over seeded §IV throws, the paper's
// first-candidate choice side by side with pavise's earliest-arrival choice on the same throws, in one run, with the
// planner's default options (both arms where the table serves them), its direct goal states and their shield-centre
// offsets; the same without offsets, and on the table's own window, for comparison. --arc full draws the throws' start
// azimuth on the whole arc [-alpha, alpha] (landings on both halves of the cap) instead of the paper's right half.
// Usage: bench_plan [--throws N] [--seed S] [--table NAME] [--arc right|full] (each also as --flag=VALUE)
#include <pavise/planner.hpp>
#include <pavise/tables.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "latency_stats.hpp"
#include "limit_profile.hpp"
#include "throws.hpp"

int main(int argc, char** argv) {
  std::size_t n = 20000;
  std::uint64_t seed = 1;
  std::string table_name;
  bool full_arc = false;
  for (int i = 1; i < argc; ++i) {
    std::string v;
    if (pavise_bench::flag_value(argc, argv, i, "--throws", &v)) {
      n = pavise_bench::parse_count(argv[0], "--throws", v);
    } else if (pavise_bench::flag_value(argc, argv, i, "--seed", &v)) {
      seed = pavise_bench::parse_count(argv[0], "--seed", v);
    } else if (pavise_bench::flag_value(argc, argv, i, "--table", &v)) {
      table_name = v;
    } else if (pavise_bench::flag_value(argc, argv, i, "--arc", &v) && (v == "right" || v == "full")) {
      full_arc = v == "full";
    } else {
      std::fprintf(stderr,
                   "%s: unknown argument '%s' (usage: bench_plan [--throws N] [--seed S] [--table NAME] [--arc "
                   "right|full])\n",
                   argv[0], argv[i]);
      return 2;
    }
  }
  if (n == 0) {
    std::fprintf(stderr, "%s: --throws must be at least 1\n", argv[0]);
    return 2;
  }
  const pavise::Table* t = table_name.empty() ? &pavise::default_table() : pavise::find_table(table_name.c_str());
  if (t == nullptr) {
    std::fprintf(stderr, "%s: no table named '%s'\n", argv[0], table_name.c_str());
    return 2;
  }
  pavise_host::ThrowDistribution dist;
  if (full_arc) dist.azimuth_max = -dist.azimuth_min;  // [-alpha, alpha]
  pavise_host::ThrowSampler sampler(seed, dist);
  const std::vector<pavise_host::Throw> throws = sampler.take(n);
  static pavise::Plan plan;
  // pavise's product options (earliest arrival, both arms, the table's direct goal states if it has any), the same
  // on the table's own window only, and the paper's choice.
  pavise::PlanOptions earliest, centred, window, first;
  earliest.direct_goals = pavise::find_direct_goals(*t);
  centred = earliest;  // the same goal set without shield-centre offsets
  const bool offsets = pavise_host::apply_shield_offset(pavise::kMaxShieldOffset, &earliest);
  first.choice = pavise::Choice::kFirstCandidate;
  std::vector<double> ta, tb, tw, tc, ta_planned;
  std::uint64_t work_sum[6] = {}, work_max[6] = {};  // pavise's calls: see PlanWork
  std::size_t planned = 0, left = 0;
  // A real-time host prefaults what the planner reads (as firmware has it in flash): touch every page of the
  // table once, so first-touch page faults are not counted as planning time. Then warm up caches and branch
  // predictors on the same inputs, and interleave the two choices per throw so both see the same machine state.
  {
    volatile std::uint32_t sink = 0;
    for (std::uint32_t k = 0; k < t->state_count; k += 512) sink = sink + t->position_code[k] + t->state_region[k];
    for (std::uint32_t k = 0; k <= t->cell_count; k += 256) sink = sink + t->cell_begin[k];
    for (std::uint32_t k = 0; k < t->region_count; k += 64)
      sink = sink + static_cast<std::uint32_t>(t->regions[k].attractor);
    if (const pavise::DirectGoals* d = earliest.direct_goals) {
      for (std::uint32_t k = 0; k < d->bit_bytes; k += 512) sink = sink + d->bits[k];
      for (std::uint32_t k = 0; k < d->position_count; k += 256) sink = sink + d->position_code[k];
    }
    (void)sink;
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(n, 500); ++i)
    pavise::plan_block(*t, throws[i].start, earliest, &plan);
  for (const pavise_host::Throw& th : throws) {
    auto t0 = std::chrono::steady_clock::now();
    pavise::plan_block(*t, th.start, earliest, &plan);
    auto t1 = std::chrono::steady_clock::now();
    const bool ok = plan.has_plan;
    work_sum[0] += plan.work.candidates;
    work_sum[1] += plan.work.covered;
    work_sum[2] += plan.work.arm_screens;
    work_sum[3] += plan.work.ik_calls;
    work_sum[4] += plan.work.offset_poses;
    work_sum[5] += plan.work.offset_expansions;
    for (int k = 2; k < 6; ++k) {
      const std::uint32_t v[6] = {
          0, 0, plan.work.arm_screens, plan.work.ik_calls, plan.work.offset_poses, plan.work.offset_expansions};
      work_max[k] = std::max<std::uint64_t>(work_max[k], v[k]);
    }
    left += ok && plan.arm == pavise::Arm::kLeft;
    pavise::plan_block(*t, th.start, first, &plan);
    auto t2 = std::chrono::steady_clock::now();
    pavise::plan_block(*t, th.start, window, &plan);
    auto t3 = std::chrono::steady_clock::now();
    pavise::plan_block(*t, th.start, centred, &plan);
    auto t4 = std::chrono::steady_clock::now();
    tc.push_back(std::chrono::duration<double, std::micro>(t4 - t3).count());
    ta.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    tb.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
    tw.push_back(std::chrono::duration<double, std::micro>(t3 - t2).count());
    if (ok) {
      ++planned;
      ta_planned.push_back(ta.back());
    }
  }
  const pavise_bench::LatencyStats a = pavise_bench::summarise(ta), b = pavise_bench::summarise(tb),
                                   c = pavise_bench::summarise(ta_planned), w = pavise_bench::summarise(tw),
                                   z = pavise_bench::summarise(tc);
  std::printf("table %s, %zu throws of the §IV protocol (seed %llu, %s arc), %zu with a plan, %zu by the left arm\n",
              t->name, n, static_cast<unsigned long long>(seed), full_arc ? "full" : "right-half", planned, left);
  if (earliest.direct_goals != nullptr) {
    std::printf("direct goal states: free-angle indices %d .. %d (the table's window %d .. %d)\n",
                earliest.direct_goals->free_min, earliest.direct_goals->free_max, t->goal.free_min, t->goal.free_max);
  }
  std::printf("shield-centre offsets: %s\n",
              offsets ? "up to 0.04 m (PlanOptions::shield_offset)" : "none (no offset bounds for this table)");
  std::printf("%-34s %10s %10s %10s %10s\n", "plan_block latency [us]", "p50", "p99", "max", "mean");
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "earliest arrival (pavise), all", a.p50, a.p99, a.max, a.mean);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "earliest arrival, throws planned", c.p50, c.p99, c.max, c.mean);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "earliest, centred goals only", z.p50, z.p99, z.max, z.mean);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "earliest, the table's window only", w.p50, w.p99, w.max, w.mean);
  std::printf("%-34s %10.2f %10.2f %10.2f %10.2f\n", "first candidate (paper), all", b.p50, b.p99, b.max, b.mean);
  const double dn = static_cast<double>(n);
  std::printf(
      "pavise's work per call, mean (max): candidates %.1f, covered %.1f, arm screens %.1f (%llu), goal IK %.1f "
      "(%llu), offset poses %.1f (%llu), offset poses examined %.2f (%llu)\n",
      static_cast<double>(work_sum[0]) / dn, static_cast<double>(work_sum[1]) / dn,
      static_cast<double>(work_sum[2]) / dn, static_cast<unsigned long long>(work_max[2]),
      static_cast<double>(work_sum[3]) / dn, static_cast<unsigned long long>(work_max[3]),
      static_cast<double>(work_sum[4]) / dn, static_cast<unsigned long long>(work_max[4]),
      static_cast<double>(work_sum[5]) / dn, static_cast<unsigned long long>(work_max[5]));
  std::printf(
      "ratio earliest / first: p50 %.2f, max %.2f; earliest / centred only: p50 %.2f, p99 %.2f; earliest / window "
      "only: p50 %.2f, p99 %.2f\n",
      a.p50 / b.p50, a.max / b.max, a.p50 / z.p50, a.p99 / z.p99, a.p50 / w.p50, a.p99 / w.p99);
  return 0;
}
