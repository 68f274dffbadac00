// gtest main that also takes the suite-size flags of cases.hpp.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "cases.hpp"

namespace {
std::size_t g_cases_override = 0;
double g_scale = 1.0;
std::uint64_t g_seed = 20261213u;
}  // namespace

namespace pavise_test {
std::size_t cases(std::size_t ci_default) noexcept {
  if (g_cases_override > 0) return g_cases_override;
  const double n = static_cast<double>(ci_default) * g_scale;
  return n < 1.0 ? 1u : static_cast<std::size_t>(n);
}
std::uint64_t seed() noexcept { return g_seed; }
}  // namespace pavise_test

// The death-test style: "threadsafe" re-executes the test binary, which qemu-user cannot do (the kernel refuses to
// exec a foreign ELF without binfmt_misc), so emulated builds define PAVISE_DEATH_TEST_STYLE="fast" (fork only; the
// test executables are single-threaded, so fork without exec is safe). Set before InitGoogleTest so that
// --gtest_death_test_style still overrides it.
#ifndef PAVISE_DEATH_TEST_STYLE
#define PAVISE_DEATH_TEST_STYLE "threadsafe"
#endif

int main(int argc, char** argv) {
  GTEST_FLAG_SET(death_test_style, PAVISE_DEATH_TEST_STYLE);
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--cases=", 8) == 0)
      g_cases_override = std::strtoull(argv[i] + 8, nullptr, 10);
    else if (std::strncmp(argv[i], "--scale=", 8) == 0)
      g_scale = std::strtod(argv[i] + 8, nullptr);
    else if (std::strncmp(argv[i], "--seed=", 7) == 0)
      g_seed = std::strtoull(argv[i] + 7, nullptr, 10);
  }
  return RUN_ALL_TESTS();
}
