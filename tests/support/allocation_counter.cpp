#include "support/allocation_counter.hpp"

#include <atomic>
#include <cstdlib>

// Under AddressSanitizer (`make sanitize`) and ThreadSanitizer (`make tsan`) the sanitizer
// owns malloc and friends: interposing them here would hand it glibc blocks it did not
// allocate (under TSan the interposed malloc, itself instrumented, even runs before TSan has
// started, and crashes). There the counter uses the sanitizer's allocation hooks instead,
// which see every allocation (malloc, calloc, realloc, aligned_alloc, posix_memalign,
// operator new), so the no-allocation tests still run.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SAFETWIST_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SAFETWIST_TEST_ASAN 1
#endif
#endif

#ifdef SAFETWIST_TEST_ASAN
#if __has_include(<sanitizer/allocator_interface.h>)
#include <sanitizer/allocator_interface.h>
#else
// GCC ships no allocator_interface.h; its libasan and libtsan export the same function as
// clang's.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif
#else
// glibc's own entry points, which the interposed functions forward to.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}
#endif

namespace {
std::atomic<bool> armed{false};
std::atomic<std::size_t> allocations{0};
inline void record() noexcept {
  if (armed.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifdef SAFETWIST_TEST_ASAN
namespace {
void onAllocation(const volatile void*, std::size_t) { record(); }
void onFree(const volatile void*) {}
// Installed during static initialisation, before any test arms the counter.
const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(onAllocation, onFree);
}  // namespace
#else
extern "C" {
void* malloc(std::size_t size) {
  record();
  return __libc_malloc(size);
}
// The parameters are named as in glibc's <stdlib.h> (less its underscores).
void* calloc(std::size_t nmemb, std::size_t size) {
  record();
  return __libc_calloc(nmemb, size);
}
void* realloc(void* ptr, std::size_t size) {
  record();
  return __libc_realloc(ptr, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  record();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** memptr, std::size_t alignment, std::size_t size) {
  record();
  void* p = __libc_memalign(alignment, size);
  if (!p) return 12;  // ENOMEM
  *memptr = p;
  return 0;
}
}
#endif

namespace safetwist::testing {
std::size_t allocationCount() noexcept { return allocations.load(); }
void armAllocationCounter() noexcept {
  allocations.store(0);
  armed.store(true);
}
void disarmAllocationCounter() noexcept { armed.store(false); }
}  // namespace safetwist::testing
