#pragma once
// The benchmarks' own flags, in both spellings the docs use: `--throws N` and `--throws=N`. Flags a harness does not
// know are either handed on (to Google Benchmark) or refused with a message, never silently ignored.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace pavise_bench {

//! If argv[i] is `name` or `name=VALUE`: stores the value (the next argument for the first form; i advances past
//! it) and returns true. Exits with status 2 and a message when the value is missing.
inline bool flag_value(int argc, char** argv, int& i, const char* name, std::string* value) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(argv[i], name, n) != 0) return false;
  if (argv[i][n] == '=') {
    *value = argv[i] + n + 1;
    return true;
  }
  if (argv[i][n] != '\0') return false;  // a longer flag that starts with the same letters
  if (i + 1 >= argc) {
    std::fprintf(stderr, "%s: %s needs a value\n", argv[0], name);
    std::exit(2);
  }
  *value = argv[++i];
  return true;
}

//! A whole non-negative decimal number, or exit 2 with a message naming the flag.
inline std::uint64_t parse_count(const char* prog, const char* name, const std::string& text) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || end == nullptr || *end != '\0') {
    std::fprintf(stderr, "%s: %s wants a non-negative integer, got '%s'\n", prog, name, text.c_str());
    std::exit(2);
  }
  return static_cast<std::uint64_t>(v);
}

}  // namespace pavise_bench
