// Consumer of an installed pavise: links pavise::runtime, calls the public API, checks that the headers and the
// library agree on the version. Exit status 0 only if everything matches.
#include <pavise/pavise.hpp>

#include <cstdio>
#include <cstring>

int main() {
  int failures = 0;
  if (std::strcmp(pavise::kVersion, PAVISE_FOUND_VERSION) != 0) {
    std::printf("version mismatch: headers %s, package %s\n", pavise::kVersion, PAVISE_FOUND_VERSION);
    ++failures;
  }
  if (std::strcmp(pavise::status_name(pavise::Status::kMissesSphere), "misses_sphere") != 0) {
    std::printf("status table: unexpected name %s\n", pavise::status_name(pavise::Status::kMissesSphere));
    ++failures;
  }
  std::printf("pavise %s consumer: status ok = \"%s\"%s\n", pavise::kVersion, pavise::to_string(pavise::Status::kOk),
              failures == 0 ? "" : " (FAILED)");
  return failures == 0 ? 0 : 1;
}
