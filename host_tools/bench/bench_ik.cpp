// Analytic IK vs KDL's ChainIkSolverPos_NR_JL, side by side in one run, measured the way the TRAC-IK authors did:
// N (default 10,000) random reachable poses from random configurations inside the (soft) joint limits, full 6-D pose
// at 1e-5, 5 ms timeout, KDL seeded at mid-limits, failures counted at their full time. The analytic solver gets the
// sampled configuration's upper-arm roll as its free angle. Then Google Benchmarks of the analytic solve alone.
//
//   bench_ik [--poses N] [--seed S] [google benchmark flags] (own flags also as --poses=N, --seed=S)
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/robot.hpp>

#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include "bench_args.hpp"
#include "kdl_ik.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

namespace {

// Thread CPU time (pavise_host::thread_cpu_seconds): the machine is shared, and wall time would charge other
// processes' load to whichever solver happens to run (and make KDL's 5 ms budget hold fewer iterations).
using pavise::JointVector;
using pavise::Pose;
using pavise_host::thread_cpu_seconds;

constexpr double kEps = 1e-5;      // full-pose tolerance (KDL twist components) [m], [rad]
constexpr double kTimeout = 5e-3;  // [s]
std::size_t g_poses = 10000;
std::uint64_t g_seed = 20261213;

const std::string kUrdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";

KDL::Chain arm_chain() {
  KDL::Tree tree;
  KDL::Chain chain;
  if (!kdl_parser::treeFromFile(kUrdf, tree) || !tree.getChain("torso_lift_link", "shield_link", chain)) {
    std::fprintf(stderr, "cannot build the KDL chain from %s\n", kUrdf.c_str());
    std::exit(1);
  }
  return chain;
}

KDL::JntArray to_kdl(const JointVector& q) {
  KDL::JntArray j(pavise::kArmJoints);
  for (int i = 0; i < pavise::kArmJoints; ++i) j(static_cast<unsigned>(i)) = q(i);
  return j;
}

// Shield pose in base_footprint from a KDL frame in torso_lift_link (the torso frame is a pure translation).
Pose to_footprint(const KDL::Frame& f) {
  Pose p;
  p.position = pavise::Vec3(f.p.x(), f.p.y(), f.p.z()) + pavise::torso_pose().position;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.rotation(r, c) = f.M(r, c);
  return p;
}

struct Sample {
  JointVector q;
  KDL::Frame frame;  // in torso_lift_link
  Pose pose;         // in base_footprint
};

std::vector<Sample> make_samples(std::size_t n, std::uint64_t seed) {
  KDL::Chain chain = arm_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::mt19937_64 rng(seed);
  std::vector<Sample> out(n);
  for (Sample& s : out) {
    for (int i = 0; i < pavise::kArmJoints; ++i) {
      std::uniform_real_distribution<double> u(pavise::pr2::kSoftLower[i], pavise::pr2::kSoftUpper[i]);
      s.q(i) = u(rng);
    }
    fk.JntToCart(to_kdl(s.q), s.frame);
    s.pose = to_footprint(s.frame);
  }
  return out;
}

bool reaches(KDL::ChainFkSolverPos_recursive& fk, const JointVector& q, const KDL::Frame& target) {
  KDL::Frame f;
  fk.JntToCart(to_kdl(q), f);
  return KDL::Equal(KDL::diff(f, target), KDL::Twist::Zero(), kEps);
}

void trac_ik_style_comparison() {
  const std::vector<Sample> samples = make_samples(g_poses, g_seed);
  KDL::Chain chain = arm_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);

  // ---- analytic: each solve timed in a tight batch (per-call clock reads would dominate a sub-microsecond solve)
  std::vector<pavise::IkSolutions> results(samples.size());
  constexpr int kPasses = 20;
  const double t0 = thread_cpu_seconds();
  for (int pass = 0; pass < kPasses; ++pass)
    for (std::size_t i = 0; i < samples.size(); ++i) pavise::solve_ik(samples[i].pose, samples[i].q(2), &results[i]);
  const double analytic_total = thread_cpu_seconds() - t0;
  const double analytic_mean = analytic_total / (kPasses * static_cast<double>(samples.size()));
  std::size_t analytic_ok = 0;
  std::size_t solutions = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const pavise::IkSolutions& r = results[i];
    if (r.status != pavise::Status::kOk) continue;
    solutions += r.solutions.size();
    if (reaches(fk, r.solutions[r.selected], samples[i].frame)) ++analytic_ok;
  }

  // ---- KDL NR_JL (host_tools/lib/kdl_ik.hpp): one Newton iteration per call, restarted from its own result until it
  // converges or 5 ms pass.
  const pavise_host::KdlIk kdl;
  const JointVector seed = pavise_host::KdlIk::mid_limits();
  std::size_t kdl_ok = 0;
  double kdl_total = 0.0;
  for (const Sample& s : samples) {
    const pavise_host::KdlIk::Result r = kdl.solve(s.pose, seed, kEps, kTimeout);
    kdl_ok += r.solved;
    kdl_total += r.solved ? r.cpu_us * 1e-6 : std::max(r.cpu_us * 1e-6, kTimeout);  // failures at their full time
  }
  const double kdl_mean = kdl_total / static_cast<double>(samples.size());
  const double n = static_cast<double>(samples.size());
  std::printf(
      "TRAC-IK-style comparison: %zu random reachable poses (seed %llu), full pose at %.0e, timeout %.0f ms (thread "
      "CPU time)\n",
      samples.size(), static_cast<unsigned long long>(g_seed), kEps, kTimeout * 1e3);
  std::printf("  analytic (pavise, free angle = sampled q3): solved %6.2f %%  mean %8.3f us  (%.4f solutions/pose)\n",
              100.0 * static_cast<double>(analytic_ok) / n, analytic_mean * 1e6, static_cast<double>(solutions) / n);
  std::printf("  KDL ChainIkSolverPos_NR_JL (mid-limit seed):  solved %6.2f %%  mean %8.3f us\n",
              100.0 * static_cast<double>(kdl_ok) / n, kdl_mean * 1e6);
  std::printf("  ratio KDL / analytic mean time: %.0fx\n", kdl_mean / analytic_mean);
  std::fflush(stdout);
}

// ---- Google Benchmark: the analytic solve alone ---------------------------------------------------------------
const std::vector<Sample>& bench_samples() {
  static const std::vector<Sample> s = make_samples(4096, g_seed ^ 0x9e3779b97f4a7c15ULL);
  return s;
}

void BM_AnalyticIk(benchmark::State& state) {
  const auto& s = bench_samples();
  pavise::IkSolutions out;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pavise::solve_ik(s[i].pose, s[i].q(2), &out));
    benchmark::ClobberMemory();
    i = (i + 1) % s.size();
  }
}
BENCHMARK(BM_AnalyticIk);

void BM_AnalyticIkSelected(benchmark::State& state) {
  const auto& s = bench_samples();
  JointVector q;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pavise::ik_selected(s[i].pose, s[i].q(2), &q));
    benchmark::DoNotOptimize(q);
    i = (i + 1) % s.size();
  }
}
BENCHMARK(BM_AnalyticIkSelected);

void BM_ShieldFk(benchmark::State& state) {
  const auto& s = bench_samples();
  Pose p;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pavise::shield_pose(s[i].q, &p));
    benchmark::DoNotOptimize(p);
    i = (i + 1) % s.size();
  }
}
BENCHMARK(BM_ShieldFk);

void BM_KdlFk(benchmark::State& state) {
  const auto& s = bench_samples();
  KDL::Chain chain = arm_chain();
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::vector<KDL::JntArray> qs;
  for (const Sample& x : s) qs.push_back(to_kdl(x.q));
  KDL::Frame f;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fk.JntToCart(qs[i], f));
    benchmark::DoNotOptimize(f);
    i = (i + 1) % s.size();
  }
}
BENCHMARK(BM_KdlFk);

}  // namespace

int main(int argc, char** argv) {
  // Own flags first; the rest go to Google Benchmark.
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    std::string v;
    if (pavise_bench::flag_value(argc, argv, i, "--poses", &v)) {
      g_poses = pavise_bench::parse_count(argv[0], "--poses", v);
    } else if (pavise_bench::flag_value(argc, argv, i, "--seed", &v)) {
      g_seed = pavise_bench::parse_count(argv[0], "--seed", v);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(rest.size());
  trac_ik_style_comparison();
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
