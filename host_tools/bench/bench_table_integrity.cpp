// The start-up table-integrity check (check_table_integrity: validate_table, then the CRC-32 of every byte of the
// table's constant data) on each linked table, and the runtime's CRC over a plain buffer of the default table's
// serialised size. CPU time per call and bytes per second; quote CPU-time medians (the machine is shared):
//   build/<dir>/host_tools/bench/bench_table_integrity --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>
#include <vector>

#include "table_serialise.hpp"

namespace {

void BM_CheckTableIntegrity(benchmark::State& state) {
  const pavise::Table& t = *pavise::table_at(static_cast<std::size_t>(state.range(0)));
  const std::size_t bytes = pavise_host::serialise_table_data(t).size();
  for (auto _ : state) {
    std::uint32_t crc = 0;
    const pavise::Status st = pavise::check_table_integrity(t, &crc);
    if (st != pavise::Status::kOk) state.SkipWithError("table fails its integrity check");
    benchmark::DoNotOptimize(crc);
  }
  state.SetLabel(t.name);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

void BM_Crc32Buffer(benchmark::State& state) {
  const std::vector<std::uint8_t> bytes = pavise_host::serialise_table_data(pavise::default_table());
  for (auto _ : state) {
    std::uint32_t crc = 0;
    benchmark::DoNotOptimize(pavise::crc32(bytes.data(), bytes.size(), &crc));
    benchmark::DoNotOptimize(crc);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}

}  // namespace

BENCHMARK(BM_CheckTableIntegrity)
    ->DenseRange(0, static_cast<int>(pavise::table_count()) - 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Crc32Buffer)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
