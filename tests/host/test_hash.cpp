// The host's SplitMix64 and FNV-1a 64 (host_tools/lib/hash.hpp) against their published reference values: seeded
// throws, the derived allowed-collision list and every table's inputs hash depend on these exact streams.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "hash.hpp"

namespace {

TEST(Hash, SplitMix64MatchesTheReferenceStream) {
  // Vigna's splitmix64.c from state 0.
  std::uint64_t s = 0;
  EXPECT_EQ(pavise_host::splitmix64(s), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(pavise_host::splitmix64(s), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(pavise_host::splitmix64(s), 0x06c45d188009454fULL);
  EXPECT_EQ(s, 3 * 0x9E3779B97F4A7C15ULL);
}

TEST(Hash, UnitDrawsAreExactIn01) {
  std::uint64_t a = 7, b = 7;
  for (int k = 0; k < 1000; ++k) {
    const double u = pavise_host::splitmix64_unit(a);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_EQ(u, static_cast<double>(pavise_host::splitmix64(b) >> 11) / 9007199254740992.0);  // 2^53
  }
}

TEST(Hash, Fnv1a64MatchesTheReferenceValues) {
  // The FNV authors' test vectors for FNV-1a 64.
  EXPECT_EQ(pavise_host::fnv1a64(std::string()), 0xcbf29ce484222325ULL);
  EXPECT_EQ(pavise_host::fnv1a64(std::string("a")), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(pavise_host::fnv1a64(std::string("foobar")), 0x85944171f73967e8ULL);
  // Continuing a hash is hashing the concatenation.
  EXPECT_EQ(pavise_host::fnv1a64(pavise_host::fnv1a64(std::string("foo")), std::string("bar")),
            pavise_host::fnv1a64(std::string("foobar")));
}

TEST(Hash, LittleEndianWordsHashTheirBytesLowFirst) {
  const std::uint64_t v = 0x0102030405060708ULL;
  const unsigned char bytes[8] = {8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_EQ(pavise_host::fnv1a64_le(pavise_host::kFnv1aOffset, v),
            pavise_host::fnv1a64(pavise_host::kFnv1aOffset, bytes, sizeof bytes));
}

}  // namespace
