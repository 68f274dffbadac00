#include <pavise/version.hpp>

namespace pavise_host {
const char* version() { return pavise::kVersion; }
}  // namespace pavise_host
