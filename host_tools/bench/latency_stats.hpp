#pragma once
// p50 / p99 / max / mean of a harness's per-call latencies (the benchmarks that time every call themselves).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace pavise_bench {

struct LatencyStats {
  double p50 = 0, p99 = 0, max = 0, mean = 0;
  std::size_t n = 0;
};

//! The order statistics of v (any unit; v is taken by value and sorted). All zero for an empty v.
inline LatencyStats summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  LatencyStats s{};
  s.n = v.size();
  if (v.empty()) return s;
  s.p50 = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, (v.size() * 99) / 100)];
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

}  // namespace pavise_bench
