#include "alloc_trap.hpp"

#include <unistd.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

// The C allocation functions are intercepted with the linker's --wrap (see tests/CMakeLists.txt): every call
// to malloc from an object in the test executable, the runtime library included, lands in __wrap_malloc.
extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __real_aligned_alloc(std::size_t, std::size_t);
int __real_posix_memalign(void**, std::size_t, std::size_t);
}

namespace {
std::atomic<int> g_armed{0};
std::atomic<std::size_t> g_count{0};

void check(const char* what) noexcept {
  g_count.fetch_add(1, std::memory_order_relaxed);
  if (g_armed.load(std::memory_order_relaxed) > 0) {
    // No stdio here: it may allocate. write(2) is async-signal-safe and never allocates.
    static const char kPrefix[] = "pavise alloc trap: heap allocation inside NoHeapScope via ";
    ssize_t ignored = write(2, kPrefix, sizeof(kPrefix) - 1);
    std::size_t n = 0;
    while (what[n] != '\0' && n < 64) ++n;
    ignored = write(2, what, n);
    ignored = write(2, "\n", 1);
    (void)ignored;
    std::abort();
  }
}
}  // namespace

extern "C" {
void* __wrap_malloc(std::size_t n) {
  check("malloc");
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {
  check("calloc");
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {
  check("realloc");
  return __real_realloc(p, n);
}
void* __wrap_aligned_alloc(std::size_t a, std::size_t n) {
  check("aligned_alloc");
  return __real_aligned_alloc(a, n);
}
int __wrap_posix_memalign(void** p, std::size_t a, std::size_t n) {
  check("posix_memalign");
  return __real_posix_memalign(p, a, n);
}
}

namespace {
void* checked_new(std::size_t n, const char* what) {
  check(what);
  if (n == 0) n = 1;
  void* p = __real_malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
void* checked_new_aligned(std::size_t n, std::size_t align, const char* what) {
  check(what);
  void* p = nullptr;
  if (align < sizeof(void*)) align = sizeof(void*);
  if (__real_posix_memalign(&p, align, n == 0 ? 1 : n) != 0) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return checked_new(n, "operator new"); }
void* operator new[](std::size_t n) { return checked_new(n, "operator new[]"); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  check("operator new(nothrow)");
  return __real_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  check("operator new[](nothrow)");
  return __real_malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return checked_new_aligned(n, static_cast<std::size_t>(a), "operator new(align)");
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return checked_new_aligned(n, static_cast<std::size_t>(a), "operator new[](align)");
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace pavise_test {

NoHeapScope::NoHeapScope() noexcept {
  g_armed.fetch_add(1);
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(false);
#endif
}

NoHeapScope::~NoHeapScope() {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  g_armed.fetch_sub(1);
}

std::size_t allocation_count() noexcept { return g_count.load(); }

}  // namespace pavise_test
