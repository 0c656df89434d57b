#include "support/alloc_counter.hpp"

#include "support/sanitizers.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> g_allocations{0};
}

// Eigen's dynamic matrices take their memory from std::malloc, not operator
// new, so a counter of operator new alone would miss a temporary VectorX in an
// algorithm. Without a sanitizer (which owns malloc itself), the executable's
// malloc counts every call and forwards to glibc's. Under a sanitizer, only
// operator new is counted.
#define MODYN_COUNT_MALLOC (!MODYN_TEST_SANITIZED)

#if MODYN_COUNT_MALLOC
extern "C" void* __libc_malloc(std::size_t n);  // NOLINT(bugprone-reserved-identifier): glibc's own
extern "C" void* malloc(std::size_t n) noexcept {
  ++g_allocations;
  return __libc_malloc(n);
}
#endif

namespace modyn::test {
std::size_t allocationCount() {
  return g_allocations.load();
}
bool countsMalloc() {
  return MODYN_COUNT_MALLOC != 0;
}
}  // namespace modyn::test

// Replacements of the global allocation functions (counting, then malloc).
void* operator new(std::size_t n) {
  if (!MODYN_COUNT_MALLOC) ++g_allocations;  // else counted by malloc
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
// The nothrow forms too (std::stable_sort's temporary buffer uses them): left
// to the runtime, their memory would come from its allocator and go back
// through the delete below, to free() (a mismatch under AddressSanitizer).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (!MODYN_COUNT_MALLOC) ++g_allocations;  // else counted by malloc
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void* operator new(std::size_t n, std::align_val_t al) {
  ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) {
  return operator new(n, al);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
