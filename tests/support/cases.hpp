#pragma once
//! @file cases.hpp
//! Size and seed of the seeded randomized suites. Every property test draws `pavise_test::cases(default)` samples
//! from an RNG seeded with `pavise_test::seed()`. Both come from the command line:
//!   test_quartic --cases=1000000 --seed=7      (huge run on demand)
//! ctest passes the small CI sizes; PAVISE_TEST_SCALE multiplies them at configure time.

#include <cstddef>
#include <cstdint>

namespace pavise_test {

//! Number of random cases for a suite whose CI default is `ci_default`, after --cases / --scale.
std::size_t cases(std::size_t ci_default) noexcept;
//! The base seed (--seed, default 20261213). Suites derive their own streams from it.
std::uint64_t seed() noexcept;

}  // namespace pavise_test
