#pragma once
// Counts heap allocations in a test binary (the way Drake's LimitMalloc and Pinocchio's
// malloc checks prove real-time code allocation-free): every form of operator new (plain,
// array, aligned, nothrow) and the C allocator (malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign), whoever calls it: our code, the standard library, Eigen,
// Bullet.  Include it FIRST, in exactly ONE translation unit of a test binary: the
// replacement functions are defined here, once per program, and Eigen's own no-malloc check
// (EIGEN_RUNTIME_NO_MALLOC) is switched on here for every build type, Release included,
// which only works before Eigen's headers are seen.
//
//   g_counting = true; g_allocations = 0;  … code under test …;  g_counting = false;
//   EXPECT_EQ(g_allocations.load(), 0);
//
// While counting, Eigen's heap allocations are also forbidden at their source: one reports
// the Eigen assertion's place on stderr and counts as an allocation.
//
// Under AddressSanitizer the C allocator belongs to the sanitizer: it is counted through the
// sanitizer's allocation hook instead of being replaced.
#if defined(EIGEN_CORE_H) || defined(EIGEN_CORE_MODULE_H)
#error "include allocation_counter.hpp before any Eigen header (it switches Eigen's no-malloc check on)"
#endif

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

namespace hexplorer::test {
void eigen_assertion_failed(const char* what, const char* file, int line);
}  // namespace hexplorer::test

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::hexplorer::test::eigen_assertion_failed(#x, __FILE__, __LINE__))
#include <Eigen/Core>

namespace hexplorer::test {

/// Whether allocations count.  Switching it also forbids (on) or allows (off) Eigen's heap
/// allocations, so Eigen reports an allocation at its source.
class CountingFlag {
 public:
  CountingFlag& operator=(bool on) noexcept {
    on_.store(on, std::memory_order_relaxed);
    Eigen::internal::set_is_malloc_allowed(!on);
    return *this;
  }
  bool load(std::memory_order order = std::memory_order_seq_cst) const noexcept { return on_.load(order); }
  operator bool() const noexcept { return load(); }

 private:
  std::atomic<bool> on_{true};
};

inline std::atomic<long> g_allocations{0};  ///< allocations counted so far
inline CountingFlag g_counting;             ///< whether allocations count

inline void count_allocation() noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

/// Eigen's assertion, active in every build type in this binary: a failed assertion while
/// counting (Eigen's "heap allocation is forbidden") is reported and counted; any other
/// failed assertion aborts, as eigen_assert does in a debug build.
inline void eigen_assertion_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: Eigen assertion failed: %s\n", file, line, what);
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::abort();
}

}  // namespace hexplorer::test

#if defined(__SANITIZE_ADDRESS__)
#define HEXPLORER_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HEXPLORER_TEST_ASAN 1
#endif
#endif

#if defined(HEXPLORER_TEST_ASAN)
// The sanitizer runtime's hook (sanitizer/allocator_interface.h, which GCC 12 does not ship).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace hexplorer::test {
inline void on_sanitizer_malloc(const volatile void*, std::size_t) { count_allocation(); }
inline void on_sanitizer_free(const volatile void*) {}
// The runtime installs a hook only as a pair (one of up to five).
inline const int kHookInstalled = __sanitizer_install_malloc_and_free_hooks(&on_sanitizer_malloc, &on_sanitizer_free);
}  // namespace hexplorer::test
#else
// glibc's allocator under its internal names: the replacements below count, then call it.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  hexplorer::test::count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  hexplorer::test::count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  hexplorer::test::count_allocation();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  hexplorer::test::count_allocation();
  return __libc_memalign(alignment, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  hexplorer::test::count_allocation();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  hexplorer::test::count_allocation();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}
#endif

// Every operator new goes through the C allocator above (counted there, once).
void* operator new(std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
void* operator new(std::size_t n, std::align_val_t al) {
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return ::operator new(n, al); }
void* operator new(std::size_t n, std::align_val_t al, const std::nothrow_t&) noexcept {
  const std::size_t a = static_cast<std::size_t>(al);
  return std::aligned_alloc(a, (n + a - 1) / a * a);
}
void* operator new[](std::size_t n, std::align_val_t al, const std::nothrow_t& t) noexcept {
  return ::operator new(n, al, t);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
