#pragma once
// The host's one SplitMix64 and one FNV-1a 64. Header-only and dependency-free, so the constants emitter
// (host_tools/robot, which does not link pavise_host) uses the same code. Both are fully specified integer
// arithmetic: every platform and standard library produces the same stream and the same hash, which is what makes
// the seeded throws, the derived allowed-collision list and the tables' inputs hashes reproducible.
#include <cstddef>
#include <cstdint>
#include <string>

namespace pavise_host {

//! FNV-1a 64 offset basis and prime (Fowler, Noll, Vo).
inline constexpr std::uint64_t kFnv1aOffset = 0xcbf29ce484222325ULL;
inline constexpr std::uint64_t kFnv1aPrime = 0x100000001b3ULL;

//! FNV-1a 64 of `n` bytes, continuing from `h` (start with kFnv1aOffset).
inline std::uint64_t fnv1a64(std::uint64_t h, const void* data, std::size_t n) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= kFnv1aPrime;
  }
  return h;
}

//! FNV-1a 64 of a byte string, continuing from `h`.
inline std::uint64_t fnv1a64(std::uint64_t h, const std::string& bytes) noexcept {
  return fnv1a64(h, bytes.data(), bytes.size());
}

//! FNV-1a 64 of a byte string.
inline std::uint64_t fnv1a64(const std::string& bytes) noexcept { return fnv1a64(kFnv1aOffset, bytes); }

//! FNV-1a 64 over the 8 bytes of `v`, least significant first (the same on every host, whatever its byte order).
inline std::uint64_t fnv1a64_le(std::uint64_t h, std::uint64_t v) noexcept {
  for (int b = 0; b < 8; ++b) {
    h ^= (v >> (8 * b)) & 0xffu;
    h *= kFnv1aPrime;
  }
  return h;
}

//! SplitMix64 (Steele, Lea, Flood 2014): advances `state` and returns the next 64 random bits.
inline std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

//! Uniform in [0, 1) from the next SplitMix64 draw: 53 random bits times 2^-53, exact in binary64.
inline double splitmix64_unit(std::uint64_t& state) noexcept {
  return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
}

}  // namespace pavise_host
