// Quartic solve and full landing prediction vs Eigen's unsupported PolynomialSolver, on the same pre-generated
// inputs (4096 landing quartics from the paper's §IV throw distribution + 4096 well-conditioned quartics from
// chosen roots, cycled). Prints CPU ns per solve (median of the repetitions), the ratio, and the max forward error
// of both on the chosen-root set. The machine is shared: quote CPU-time medians, and the load-independent
// instruction counts of one pass per solver (callgrind):
//   build/<dir>/host_tools/bench/bench_quartic --benchmark_repetitions=5
//   valgrind --tool=callgrind --callgrind-out-file=cg.out build/<dir>/host_tools/bench/bench_quartic --instructions
//   callgrind_annotate --inclusive=yes cg.out | grep pass_      (inclusive Ir of each pass / 4096 = per solve)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <pavise/landing.hpp>
#include <pavise/quartic.hpp>
#include <random>
#include <string>
#include <unsupported/Eigen/Polynomials>
#include <vector>

namespace {

constexpr std::size_t kInputs = 4096;
using Coeffs = std::array<double, 5>;  // ascending

struct Inputs {
  std::vector<pavise::ObjectState> throws;
  std::vector<Coeffs> landing;                   // quartics of `throws`
  std::vector<Coeffs> chosen;                    // from chosen roots
  std::vector<std::vector<double>> chosen_real;  // their real roots, ascending
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs r;
    std::mt19937_64 rng(20261213);
    auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const pavise::SphericalCap surf = pavise::default_surface();
    while (r.throws.size() < kInputs) {
      // §IV: start on an 8 m arc, 3-8 m/s horizontal toward the robot, pitch -50..50 deg at a cap point.
      const double polar = U(0, surf.half_angle), az = U(-M_PI, M_PI);
      const pavise::Vec3 dir(std::cos(polar), std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az));
      const pavise::Vec3 aim = surf.centre + surf.radius * dir;
      const double speed = U(3, 8), heading = std::atan2(aim.y(), aim.x()) + U(-0.3, 0.3);
      const double pitch = U(-50, 50) * M_PI / 180;
      const pavise::Vec3 v_aim(-speed * std::cos(heading), -speed * std::sin(heading), speed * std::tan(pitch));
      const double T = 8.0 / speed;
      pavise::ObjectState s;
      s.velocity = v_aim + pavise::Vec3(0, 0, pavise::kGravity * T);
      s.position = aim - v_aim * T - pavise::Vec3(0, 0, 0.5 * pavise::kGravity * T * T);
      r.throws.push_back(s);
      r.landing.push_back(pavise::landing_quartic(s, surf));
    }
    while (r.chosen.size() < kInputs) {
      // Well-conditioned: 4 real roots in [-10, 10] separated by >= 0.5, or 2 real + a pair with |Im| >= 0.5.
      std::vector<double> real;
      const bool pair = U(0, 1) < 0.5;
      while (real.size() < (pair ? 2u : 4u)) {
        const double x = U(-10, 10);
        bool ok = true;
        for (double y : real) ok = ok && std::fabs(x - y) >= 0.5;
        if (ok) real.push_back(x);
      }
      std::vector<double> c{1.0};
      auto mul = [&](std::vector<double> f) {
        std::vector<double> o(c.size() + f.size() - 1, 0.0);
        for (std::size_t i = 0; i < c.size(); ++i)
          for (std::size_t j = 0; j < f.size(); ++j) o[i + j] += c[i] * f[j];
        c = o;
      };
      for (double x : real) mul({-x, 1.0});
      if (pair) {
        const double re = U(-10, 10), im = U(0.5, 5);
        mul({re * re + im * im, -2 * re, 1.0});
      }
      std::sort(real.begin(), real.end());
      r.chosen.push_back({c[0], c[1], c[2], c[3], c[4]});
      r.chosen_real.push_back(real);
    }
    return r;
  }();
  return in;
}

// The same loop for either input set: pavise's solver, and Eigen's companion-matrix solver.
template <typename Inputs>
void run_pavise(benchmark::State& state, const Inputs& in) {
  std::size_t i = 0;
  for (auto _ : state) {
    const Coeffs& c = in[i++ & (kInputs - 1)];
    benchmark::DoNotOptimize(pavise::solve_quartic(c[4], c[3], c[2], c[1], c[0]));
  }
}
template <typename Inputs>
void run_eigen(benchmark::State& state, const Inputs& in) {
  Eigen::PolynomialSolver<double, 4> solver;
  std::vector<double> real;
  real.reserve(4);
  std::size_t i = 0;
  for (auto _ : state) {
    const Coeffs& c = in[i++ & (kInputs - 1)];
    solver.compute(Eigen::Matrix<double, 5, 1>(c[0], c[1], c[2], c[3], c[4]));
    real.clear();
    solver.realRoots(real);
    benchmark::DoNotOptimize(real.data());
  }
}
void BM_Pavise_LandingQuartic(benchmark::State& state) { run_pavise(state, inputs().landing); }
void BM_Eigen_LandingQuartic(benchmark::State& state) { run_eigen(state, inputs().landing); }
void BM_Pavise_ChosenQuartic(benchmark::State& state) { run_pavise(state, inputs().chosen); }
void BM_Eigen_ChosenQuartic(benchmark::State& state) { run_eigen(state, inputs().chosen); }
void BM_Pavise_PredictLanding(benchmark::State& state) {
  const auto& in = inputs().throws;
  const pavise::SphericalCap surf = pavise::default_surface();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pavise::predict_landing(in[i++ & (kInputs - 1)], surf));
}

BENCHMARK(BM_Pavise_LandingQuartic)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Eigen_LandingQuartic)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pavise_ChosenQuartic)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Eigen_ChosenQuartic)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pavise_PredictLanding)->Unit(benchmark::kNanosecond);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      // CPU time per solve: the median over --benchmark_repetitions when given, else the single run.
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        ns[r.run_name.function_name] = r.GetAdjustedCPUTime();
      } else if (r.run_type == Run::RT_Iteration && r.repetitions <= 1) {
        ns[r.run_name.function_name] = r.GetAdjustedCPUTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> ns;
};

// Max relative forward error of the real roots on the chosen-root set, and how often the root count was wrong.
void accuracy() {
  const Inputs& in = inputs();
  double ours = 0, eig = 0;
  int ours_bad = 0, eig_bad = 0;
  Eigen::PolynomialSolver<double, 4> solver;
  for (std::size_t k = 0; k < kInputs; ++k) {
    const Coeffs& c = in.chosen[k];
    const auto& want = in.chosen_real[k];
    const pavise::PolynomialRoots r = pavise::solve_quartic(c[4], c[3], c[2], c[1], c[0]);
    std::vector<double> a(r.roots.begin(), r.roots.end());
    solver.compute(Eigen::Matrix<double, 5, 1>(c[0], c[1], c[2], c[3], c[4]));
    std::vector<double> b;
    solver.realRoots(b);
    std::sort(b.begin(), b.end());
    auto err = [&](const std::vector<double>& got, double& mx, int& bad) {
      if (got.size() != want.size()) {
        ++bad;
        return;
      }
      for (std::size_t i = 0; i < want.size(); ++i) mx = std::max(mx, std::fabs(got[i] - want[i]) / std::fabs(want[i]));
    };
    err(a, ours, ours_bad);
    err(b, eig, eig_bad);
  }
  std::printf(
      "accuracy on %zu chosen-root quartics: pavise max rel. error %.3g (%d wrong counts), "
      "Eigen %.3g (%d wrong counts)\n",
      kInputs, ours, ours_bad, eig, eig_bad);
}

// One pass over a fixed input set per solver, in functions of their own: under
//   valgrind --tool=callgrind bench_quartic --instructions
// the inclusive instruction count of each pass divided by kInputs is the load-independent cost per solve.
__attribute__((noipa)) double pass_pavise(const std::vector<Coeffs>& in) {
  double sink = 0.0;
  for (const Coeffs& c : in) {
    const pavise::PolynomialRoots r = pavise::solve_quartic(c[4], c[3], c[2], c[1], c[0]);
    sink += r.roots.empty() ? 0.0 : r.roots[0];
  }
  return sink;
}
__attribute__((noipa)) double pass_eigen(const std::vector<Coeffs>& in) {
  Eigen::PolynomialSolver<double, 4> solver;
  std::vector<double> real;
  real.reserve(4);
  double sink = 0.0;
  for (const Coeffs& c : in) {
    solver.compute(Eigen::Matrix<double, 5, 1>(c[0], c[1], c[2], c[3], c[4]));
    real.clear();
    solver.realRoots(real);
    sink += real.empty() ? 0.0 : real[0];
  }
  return sink;
}
__attribute__((noipa)) double pass_pavise_landing(const std::vector<Coeffs>& in) { return pass_pavise(in); }
__attribute__((noipa)) double pass_eigen_landing(const std::vector<Coeffs>& in) { return pass_eigen(in); }
__attribute__((noipa)) double pass_pavise_chosen(const std::vector<Coeffs>& in) { return pass_pavise(in); }
__attribute__((noipa)) double pass_eigen_chosen(const std::vector<Coeffs>& in) { return pass_eigen(in); }

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--instructions") {
      const Inputs& in = inputs();
      const double s = pass_pavise_landing(in.landing) + pass_eigen_landing(in.landing) +
                       pass_pavise_chosen(in.chosen) + pass_eigen_chosen(in.chosen);
      std::printf("one pass of %zu solves per solver and input set done (checksum %.17g)\n", kInputs, s);
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  inputs();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  auto ratio = [&](const char* eig, const char* ours) {
    if (reporter.ns.count(eig) && reporter.ns.count(ours) && reporter.ns[ours] > 0) {
      std::printf("%-28s %8.1f ns   %-26s %8.1f ns   ratio %.1fx\n", ours, reporter.ns[ours], eig, reporter.ns[eig],
                  reporter.ns[eig] / reporter.ns[ours]);
    }
  };
  ratio("BM_Eigen_LandingQuartic", "BM_Pavise_LandingQuartic");
  ratio("BM_Eigen_ChosenQuartic", "BM_Pavise_ChosenQuartic");
  if (reporter.ns.count("BM_Pavise_PredictLanding"))
    std::printf("%-28s %8.1f ns\n", "BM_Pavise_PredictLanding", reporter.ns["BM_Pavise_PredictLanding"]);
  accuracy();
  benchmark::Shutdown();
  return 0;
}
