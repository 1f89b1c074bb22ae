#pragma once
// Counts heap allocations in a test binary by replacing the global operator new and
// delete (the way Drake's LimitMalloc and Pinocchio's malloc checks prove real-time code
// allocation-free).  Include it in exactly ONE translation unit of a test binary: the
// replacement functions are defined here, once per program, and cannot be inline.
//
//   g_counting = true; g_allocations = 0;  … code under test …;  g_counting = false;
//   EXPECT_EQ(g_allocations.load(), 0);
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace hexplorer::test {
inline std::atomic<long> g_allocations{0};  ///< allocations counted so far
inline std::atomic<bool> g_counting{true};  ///< whether operator new counts
}  // namespace hexplorer::test

void* operator new(std::size_t n) {
  if (hexplorer::test::g_counting.load(std::memory_order_relaxed))
    hexplorer::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
