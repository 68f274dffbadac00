#pragma once
//! @file assert.hpp
//! The one assertion hook of the runtime. Assertions guard internal invariants only; caller mistakes are reported
//! as a Status, never asserted. Firmware redirects failures by defining pavise_assert_failed (a weak symbol), e.g.
//! to log to flash and reset through the watchdog.

extern "C" {
//! Called when an internal invariant fails. The default traps. Must not return.
[[noreturn]] void pavise_assert_failed(const char* expr, const char* file, int line);
}

#if defined(PAVISE_DISABLE_ASSERT)
#define PAVISE_ASSERT(cond) static_cast<void>(0)
#else
#define PAVISE_ASSERT(cond) \
  (static_cast<bool>(cond) ? static_cast<void>(0) : ::pavise_assert_failed(#cond, __FILE__, __LINE__))
#endif
