// The allocation counter the real-time tests rely on (tests/support/allocation_counter.hpp)
// sees every way a heap allocation can happen: the C allocator's entry points, every form
// of operator new, and Eigen's own heap allocations (reported at their source by Eigen's
// no-malloc check, active here in every build type).
#include "allocation_counter.hpp"  // first: it switches Eigen's no-malloc check on

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include <Eigen/Core>

namespace hexplorer::test {
namespace {

// Stores each pointer where the optimizer must assume it is read, so no allocation is elided.
void* volatile g_sink = nullptr;

template <typename F>
long count(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

struct alignas(64) Wide {
  double v[8];
};

TEST(AllocationCounter, CountsTheCAllocator) {
  EXPECT_EQ(count([] { g_sink = std::malloc(24); std::free(g_sink); }), 1);
  EXPECT_EQ(count([] { g_sink = std::calloc(3, 8); std::free(g_sink); }), 1);
  void* p = std::malloc(8);
  EXPECT_EQ(count([&] { p = std::realloc(p, 4096); g_sink = p; }), 1);
  std::free(p);
  EXPECT_EQ(count([] { g_sink = std::aligned_alloc(64, 128); std::free(g_sink); }), 1);
  EXPECT_EQ(count([] {
              void* q = nullptr;
              if (posix_memalign(&q, 64, 128) == 0) g_sink = q;
              std::free(q);
            }),
            1);
}

TEST(AllocationCounter, CountsEveryFormOfOperatorNew) {
  EXPECT_EQ(count([] { auto* x = new int(1); g_sink = x; delete x; }), 1);
  EXPECT_EQ(count([] { auto* x = new int[16]; g_sink = x; delete[] x; }), 1);
  EXPECT_EQ(count([] { auto* x = new (std::nothrow) int(2); g_sink = x; delete x; }), 1);
  EXPECT_EQ(count([] { auto* x = new Wide{}; g_sink = x; delete x; }), 1);          // aligned new
  EXPECT_EQ(count([] { auto* x = new Wide[3]; g_sink = x; delete[] x; }), 1);       // aligned new[]
  EXPECT_EQ(count([] { auto x = std::make_unique<Wide>(); g_sink = x.get(); }), 1);
  EXPECT_EQ(count([] { std::vector<double> v(100); g_sink = v.data(); }), 1);
}

TEST(AllocationCounter, ReportsEigenHeapAllocationsAtTheirSource) {
  // A dynamic-size Eigen matrix allocates through Eigen's aligned_malloc, which Eigen's
  // no-malloc check catches before the C allocator sees it: both count.
  const long n = count([] {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(6, 6);
    g_sink = m.data();
  });
  EXPECT_GE(n, 2);
  // Fixed-size matrices never touch the heap.
  EXPECT_EQ(count([] {
              Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity();
              g_sink = m.data();
            }),
            0);
}

TEST(AllocationCounter, CountsNothingWhenOff) {
  g_counting = false;
  g_allocations = 0;
  g_sink = std::malloc(8);
  std::free(g_sink);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace hexplorer::test
