#pragma once
// Counts heap allocations while armed. tests/support/allocation_counter.cpp interposes the C
// allocator (malloc, calloc, realloc, aligned_alloc, posix_memalign) in the test program, so
// it sees both operator new (libstdc++ calls malloc) and Eigen's aligned_malloc, which does
// not go through operator new. Used to enforce that real-time steps allocate nothing.
// Under AddressSanitizer it counts through ASan's allocation hooks instead (same coverage).

#include <cstddef>

namespace safetwist::testing {

/// Allocations made since the last armAllocationCounter().
std::size_t allocationCount() noexcept;
void armAllocationCounter() noexcept;
void disarmAllocationCounter() noexcept;

/// RAII: counts the allocations made in its scope.
class AllocationScope {
 public:
  AllocationScope() noexcept { armAllocationCounter(); }
  ~AllocationScope() { disarmAllocationCounter(); }
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  std::size_t count() const noexcept { return allocationCount(); }
};

}  // namespace safetwist::testing
