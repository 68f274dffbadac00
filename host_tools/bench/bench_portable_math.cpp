// The runtime's portable elementary functions (pavise::pm) next to the host libm (std::), on the argument ranges the
// runtime uses: sin, cos and sincos on [-4 pi, 4 pi], atan2 on the unit square (all four quadrants), asin and acos on
// [-1, 1]. 4096 pre-generated seeded arguments per set, cycled. Prints CPU ns per call (the median over
// --benchmark_repetitions when given) and the ratio pm / std. The machine is shared: quote CPU-time medians, and the
// load-independent instruction counts of one pass per function (callgrind):
//   build/<dir>/host_tools/bench/bench_portable_math --benchmark_repetitions=5
//   valgrind --tool=callgrind --callgrind-out-file=cg.out build/<dir>/host_tools/bench/bench_portable_math
//   --instructions callgrind_annotate --inclusive=yes cg.out | grep pass_      (inclusive Ir of each pass / 4096 = per
//   call)
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <pavise/portable_math.hpp>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr std::size_t kInputs = 4096;  // a power of two: the index wraps with a mask

struct Inputs {
  std::array<double, kInputs> angle;  // [-4 pi, 4 pi]
  std::array<double, kInputs> y, x;   // [-1, 1]^2
  std::array<double, kInputs> unit;   // [-1, 1]
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs r{};
    std::mt19937_64 rng(20261213);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < kInputs; ++i) {
      r.angle[i] = 4.0 * M_PI * u(rng);
      r.y[i] = u(rng);
      r.x[i] = u(rng);
      r.unit[i] = u(rng);
    }
    return r;
  }();
  return in;
}

template <typename F>
void unary(benchmark::State& state, const std::array<double, kInputs>& in, F f) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f(in[i++ & (kInputs - 1)]));
}

void BM_Pm_Sin(benchmark::State& s) {
  unary(s, inputs().angle, [](double v) { return pavise::pm::sin(v); });
}
void BM_Std_Sin(benchmark::State& s) {
  unary(s, inputs().angle, [](double v) { return std::sin(v); });
}
void BM_Pm_Cos(benchmark::State& s) {
  unary(s, inputs().angle, [](double v) { return pavise::pm::cos(v); });
}
void BM_Std_Cos(benchmark::State& s) {
  unary(s, inputs().angle, [](double v) { return std::cos(v); });
}
void BM_Pm_Sincos(benchmark::State& s) {
  unary(s, inputs().angle, [](double v) {
    double sv = 0.0, cv = 0.0;
    pavise::pm::sincos(v, &sv, &cv);
    return sv + cv;
  });
}
void BM_Std_Sincos(benchmark::State& s) {  // std::sin + std::cos (GCC may fuse the pair into one sincos call)
  unary(s, inputs().angle, [](double v) { return std::sin(v) + std::cos(v); });
}
void BM_Pm_Asin(benchmark::State& s) {
  unary(s, inputs().unit, [](double v) { return pavise::pm::asin(v); });
}
void BM_Std_Asin(benchmark::State& s) {
  unary(s, inputs().unit, [](double v) { return std::asin(v); });
}
void BM_Pm_Acos(benchmark::State& s) {
  unary(s, inputs().unit, [](double v) { return pavise::pm::acos(v); });
}
void BM_Std_Acos(benchmark::State& s) {
  unary(s, inputs().unit, [](double v) { return std::acos(v); });
}

template <typename F>
void binary(benchmark::State& state, F f) {
  const Inputs& in = inputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kInputs - 1);
    benchmark::DoNotOptimize(f(in.y[k], in.x[k]));
  }
}
void BM_Pm_Atan2(benchmark::State& s) {
  binary(s, [](double y, double x) { return pavise::pm::atan2(y, x); });
}
void BM_Std_Atan2(benchmark::State& s) {
  binary(s, [](double y, double x) { return std::atan2(y, x); });
}

BENCHMARK(BM_Pm_Sin)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Std_Sin)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pm_Cos)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Std_Cos)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pm_Sincos)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Std_Sincos)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pm_Atan2)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Std_Atan2)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pm_Asin)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Std_Asin)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Pm_Acos)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Std_Acos)->Unit(benchmark::kNanosecond);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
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

// One pass over the 4096 arguments per function, in functions of their own: under
//   valgrind --tool=callgrind bench_portable_math --instructions
// the inclusive instruction count of each pass / 4096 is the load-independent cost per call.
template <typename F>
double pass(const std::array<double, kInputs>& in, F f) {
  double sink = 0.0;
  for (double v : in) sink += f(v);
  return sink;
}
__attribute__((noipa)) double pass_pm_sin() {
  return pass(inputs().angle, [](double v) { return pavise::pm::sin(v); });
}
__attribute__((noipa)) double pass_std_sin() {
  return pass(inputs().angle, [](double v) { return std::sin(v); });
}
__attribute__((noipa)) double pass_pm_cos() {
  return pass(inputs().angle, [](double v) { return pavise::pm::cos(v); });
}
__attribute__((noipa)) double pass_std_cos() {
  return pass(inputs().angle, [](double v) { return std::cos(v); });
}
__attribute__((noipa)) double pass_pm_asin() {
  return pass(inputs().unit, [](double v) { return pavise::pm::asin(v); });
}
__attribute__((noipa)) double pass_std_asin() {
  return pass(inputs().unit, [](double v) { return std::asin(v); });
}
__attribute__((noipa)) double pass_pm_acos() {
  return pass(inputs().unit, [](double v) { return pavise::pm::acos(v); });
}
__attribute__((noipa)) double pass_std_acos() {
  return pass(inputs().unit, [](double v) { return std::acos(v); });
}
__attribute__((noipa)) double pass_pm_atan2() {
  double sink = 0.0;
  for (std::size_t k = 0; k < kInputs; ++k) sink += pavise::pm::atan2(inputs().y[k], inputs().x[k]);
  return sink;
}
__attribute__((noipa)) double pass_std_atan2() {
  double sink = 0.0;
  for (std::size_t k = 0; k < kInputs; ++k) sink += std::atan2(inputs().y[k], inputs().x[k]);
  return sink;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--instructions") {
      inputs();
      const double s = pass_pm_sin() + pass_std_sin() + pass_pm_cos() + pass_std_cos() + pass_pm_atan2() +
                       pass_std_atan2() + pass_pm_asin() + pass_std_asin() + pass_pm_acos() + pass_std_acos();
      std::printf("one pass of %zu calls per function done (checksum %.17g)\n", kInputs, s);
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  inputs();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const char* f : {"Sin", "Cos", "Sincos", "Atan2", "Asin", "Acos"}) {
    const std::string pm = std::string("BM_Pm_") + f, sd = std::string("BM_Std_") + f;
    if (reporter.ns.count(pm) && reporter.ns.count(sd) && reporter.ns[sd] > 0) {
      std::printf("%-7s pm %6.1f ns   std %6.1f ns   ratio pm/std %.2f\n", f, reporter.ns[pm], reporter.ns[sd],
                  reporter.ns[pm] / reporter.ns[sd]);
    }
  }
  benchmark::Shutdown();
  return 0;
}
