#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>

// glibc's own entry points, which the interposed functions forward to.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

namespace {
std::atomic<bool> armed{false};
std::atomic<std::size_t> allocations{0};
inline void record() noexcept {
  if (armed.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  record();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  record();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  record();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  record();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  record();
  void* p = __libc_memalign(alignment, size);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}

namespace safetwist::testing {
std::size_t allocationCount() noexcept { return allocations.load(); }
void armAllocationCounter() noexcept {
  allocations.store(0);
  armed.store(true);
}
void disarmAllocationCounter() noexcept { armed.store(false); }
}  // namespace safetwist::testing
