// The x86-64 side of the emulated-firmware test (host_tools/firmware/run_qemu_batch.py): runs the batch compiled
// into it (batch_data.cpp, the same file the Cortex-M7 image compiles) through the runtime built for this machine
// and prints the digest the image's must equal bit for bit.
//   pavise_fw_reference [--dump=SECTION] [--only=SECTION] [--perturb]
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "batch.hpp"

namespace {
void print_line(const char* line) { std::printf("%s\n", line); }
}  // namespace

int main(int argc, char** argv) {
  pavise_fw::RunOptions options;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--dump=", 7) == 0) {
      options.dump = argv[i] + 7;
    } else if (std::strncmp(argv[i], "--only=", 7) == 0) {
      options.only = argv[i] + 7;
    } else if (std::strcmp(argv[i], "--perturb") == 0) {
      options.perturb = true;
    } else {
      std::fprintf(stderr, "usage: pavise_fw_reference [--dump=SECTION] [--only=SECTION] [--perturb]\n");
      return 2;
    }
  }
  pavise_fw::SectionDigest d[pavise_fw::kSections];
  const std::size_t n = pavise_fw::run_batch(pavise_fw::kBatch, pavise_fw::Meter{}, print_line, options, d);
  pavise_fw::print_digest(d, n, print_line);
  std::uint64_t nans = 0;
  for (std::size_t i = 0; i < n; ++i) nans += d[i].nans;
  return nans == 0 ? 0 : 1;  // NaN out of the runtime is a bug whatever the target says
}
