#pragma once
// An allocator for the batch analyses' large arrays (a position per sample,
// a slot per cell: megabytes to hundreds of megabytes) that asks Linux for
// transparent huge pages. Fresh memory is mapped page by page as it is first
// touched, and in a virtual machine each 4 KiB page costs 5 to 10 us: 20 ms
// for 8 MB, as long as binning a million samples takes, and serial work that
// no thread count divides. In 2 MiB pages the same 8 MB take about 1 ms.
// Arrays under 512 KiB, and other systems, get ordinary memory; larger ones
// are rounded up to whole 2 MiB pages.
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace modyn::detail {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kLargeArray = kHugePage / 4;

template <class T>
struct LargePageAllocator {
  using value_type = T;

  LargePageAllocator() = default;
  template <class U>
  explicit LargePageAllocator(const LargePageAllocator<U>& /*other*/) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargeArray)
      return static_cast<T*>(::operator new (bytes, std::align_val_t{alignof(T)}));
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    // Advice only: where huge pages are off it changes nothing.
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kLargeArray)
      ::operator delete (p, std::align_val_t{alignof(T)});
    else
      std::free(p);  // NOLINT(cppcoreguidelines-no-malloc): from aligned_alloc above
  }

  friend bool operator==(const LargePageAllocator& /*a*/, const LargePageAllocator& /*b*/) {
    return true;
  }
};

template <class T>
using LargeVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace modyn::detail
