#pragma once
//! @file alloc_trap.hpp
//! Test-only heap trap. While a NoHeapScope is alive, global operator new (every overload), malloc, calloc,
//! realloc, aligned_alloc and posix_memalign print a message and abort, and Eigen's own allocation check is armed
//! (EIGEN_RUNTIME_NO_MALLOC). Wrap every public runtime call under test in one:
//!
//!   { pavise_test::NoHeapScope no_heap; status = pavise::predict_landing(...); }

#include <cstddef>

namespace pavise_test {

class NoHeapScope {
 public:
  NoHeapScope() noexcept;
  ~NoHeapScope();
  NoHeapScope(const NoHeapScope&) = delete;
  NoHeapScope& operator=(const NoHeapScope&) = delete;
};

//! Number of heap allocations seen (trapped or not) since the process started.
std::size_t allocation_count() noexcept;

}  // namespace pavise_test
