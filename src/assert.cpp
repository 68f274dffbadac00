#include <pavise/assert.hpp>

// Weak so that an application (or firmware) can provide its own handler without patching the library.
extern "C" __attribute__((weak, noreturn)) void pavise_assert_failed(const char*, const char*, int) {
  __builtin_trap();
}
