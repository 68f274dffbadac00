// Self-test for check_image.py: an image that uses operator new on purpose. The check must reject it (the ctest
// entry expects failure); if it ever passes, the forbidden-symbol check has gone blind.
#include <cstdint>

namespace {
volatile std::uintptr_t g_sink;
}

extern "C" void pavise_planted_allocation() {
  int* volatile p = new int(42);
  g_sink = reinterpret_cast<std::uintptr_t>(p);
  delete p;
}
