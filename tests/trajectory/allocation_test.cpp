// Real-time discipline, enforced: Trajectory::sample() must not allocate.
//
// Two counters, armed only around the measured calls (all test files of the area form one
// binary, and gtest itself allocates):
//   - this file replaces the global operator new (every form) with a counting version;
//   - tests/support/allocation_counter (linked into every test program) interposes the C
//     allocator. That one is needed as well because Eigen allocates its dynamic matrices with
//     std::malloc, not with operator new: counting operator new alone would miss an Eigen
//     temporary.
// The sanity tests show that each counter does catch the allocations it is meant for.

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/trajectory/paper_trajectory.hpp"
#include "safetwist/trajectory/tabulated_trajectory.hpp"

#include "support/allocation_counter.hpp"

namespace {

std::atomic<bool> g_armed{false};
std::atomic<long> g_operator_new_count{0};

void* volatile g_sink = nullptr;  // keeps allocations in the sanity checks from being elided
volatile double g_value_sink = 0.0;

// Replaced operator new: counts while armed, then allocates with the C allocator (which the
// support counter counts too). operator delete frees with free().
void* countedNew(std::size_t size, std::size_t alignment) {
  if (g_armed.load(std::memory_order_relaxed)) g_operator_new_count.fetch_add(1);
  if (size == 0) size = 1;
  if (alignment > alignof(std::max_align_t)) {
    return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
  }
  return std::malloc(size);
}

}  // namespace

void* operator new(std::size_t size) {
  void* pointer = countedNew(size, 0);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return countedNew(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return countedNew(size, 0);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  void* pointer = countedNew(size, static_cast<std::size_t>(alignment));
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return ::operator new(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return countedNew(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return countedNew(size, static_cast<std::size_t>(alignment));
}
void operator delete(void* pointer) noexcept { std::free(pointer); }
void operator delete[](void* pointer) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, const std::nothrow_t&) noexcept { std::free(pointer); }
void operator delete[](void* pointer, const std::nothrow_t&) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::size_t, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::size_t, std::align_val_t) noexcept {
  std::free(pointer);
}

namespace safetwist::trajectory {
namespace {

struct AllocationCount {
  long operator_new = 0;  // this file's replaced operator new
  long heap = 0;          // tests/support: malloc, calloc, realloc, aligned allocations
};

// Runs body with both counters armed and returns what was counted.
template <typename Body>
AllocationCount countAllocations(Body&& body) {
  const long new_before = g_operator_new_count.load();
  long heap = 0;
  {
    safetwist::testing::AllocationScope scope;
    g_armed.store(true);
    body();
    g_armed.store(false);
    heap = static_cast<long>(scope.count());
  }
  return {g_operator_new_count.load() - new_before, heap};
}

TEST(AllocationCounter, CatchesOperatorNew) {
  const AllocationCount count = countAllocations([] { g_sink = new int(42); });
  delete static_cast<int*>(g_sink);
  EXPECT_EQ(count.operator_new, 1);
  EXPECT_GE(count.heap, 1);
  const AllocationCount vector_count = countAllocations([] {
    std::vector<double> values(100, 1.0);
    g_value_sink = values[99];
  });
  EXPECT_GE(vector_count.operator_new, 1);
}

TEST(AllocationCounter, CatchesEigenHeapAllocation) {
  const AllocationCount count = countAllocations([] {
    Vector values = Vector::Constant(100, 2.0);  // Eigen: aligned_malloc -> std::malloc
    g_value_sink = values.sum();
  });
  EXPECT_GE(count.heap, 1);
  EXPECT_EQ(count.operator_new, 0);  // Eigen does not use operator new: why both counters
  const AllocationCount raw = countAllocations([] { g_sink = std::malloc(64); });
  std::free(g_sink);
  EXPECT_EQ(raw.heap, 1);
}

// Samples trajectory through the base interface over and beyond its time range, including
// the defensive paths (NaN time, wrong output size).
void expectSampleDoesNotAllocate(const Trajectory& trajectory, double begin, double end) {
  const int n = trajectory.dof();
  Vector q(n), v(n), a(n), wrong(n + 1);
  const AllocationCount count = countAllocations([&] {
    double checksum = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      const double t = begin - 5.0 + (end - begin + 10.0) * i / 20000.0;
      trajectory.sample(t, q, v, a);
      checksum += q[0] + v[n - 1] + a[0];
    }
    trajectory.sample(std::nan(""), q, v, a);
    trajectory.sample(begin, wrong, v, a);
    g_value_sink = checksum;
  });
  EXPECT_EQ(count.operator_new, 0);
  EXPECT_EQ(count.heap, 0);
}

TEST(TrajectoryAllocation, PaperTrajectorySampleDoesNotAllocate) {
  const PaperTrajectory trajectory((Vector(3) << 1.5, 0.6, 0.9).finished());
  expectSampleDoesNotAllocate(trajectory, 0.0, 70.0);
}

TEST(TrajectoryAllocation, TabulatedTrajectorySampleDoesNotAllocate) {
  const int count = 200;
  Vector times(count);
  Matrix positions(count, 3), velocities(count, 3), accelerations(count, 3);
  for (int k = 0; k < count; ++k) {
    times[k] = 0.05 * k + 0.001 * (k % 3);
    for (int j = 0; j < 3; ++j) {
      positions(k, j) = std::sin(times[k] * (j + 1));
      velocities(k, j) = (j + 1) * std::cos(times[k] * (j + 1));
      accelerations(k, j) = -(j + 1) * (j + 1) * positions(k, j);
    }
  }
  const TabulatedTrajectory spline(times, positions);
  const TabulatedTrajectory cubic(times, positions, velocities);
  const TabulatedTrajectory quintic(times, positions, velocities, accelerations);
  for (const TabulatedTrajectory* trajectory : {&spline, &cubic, &quintic}) {
    SCOPED_TRACE(toString(trajectory->interpolation()));
    expectSampleDoesNotAllocate(*trajectory, trajectory->startTime(), trajectory->endTime());
  }
  // A clone samples allocation-free too (it owns its own copies of the tables).
  const std::unique_ptr<Trajectory> copy = quintic.clone();
  expectSampleDoesNotAllocate(*copy, quintic.startTime(), quintic.endTime());
}

}  // namespace
}  // namespace safetwist::trajectory
