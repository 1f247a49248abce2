#pragma once
// An allocator that puts large arrays on transparent huge pages (2 MiB) where the kernel
// offers them on request (Linux, transparent_hugepage = madvise).
//
// Why: the event-driven engine reads its per-particle records in the order of events,
// which is random in space. At 10^5 particles they span 16 MB, 4,000 pages of 4 KiB,
// beyond what the TLB holds, so most reads also wait for a page walk. On 2 MiB pages the
// same records are eight pages (docs/performance.md,
// "Huge pages, and what did not move").
//
// An array of 512 KiB or more is rounded up to whole 2 MiB pages, aligned to them and
// advised before anything touches it (the kernel decides at the first touch which pages
// back it); smaller ones, and systems without madvise, get ordinary memory. Where the
// kernel declines, the memory is ordinary too: only the speed differs, never the contents.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace riser {

namespace huge_pages {
inline constexpr std::size_t kPageBytes = std::size_t{2} << 20;
// Whether an array of this many bytes goes on huge pages (the same answer for its
// allocation and its release). From a quarter of a huge page: the queue's entries and
// the cell heads (1-2 MB at 10^5 particles) are read at random as much as the records,
// and a few such arrays waste at most a page each.
inline constexpr std::size_t kSmallestBytes = kPageBytes / 4;
constexpr bool worth_it(std::size_t bytes) { return bytes >= kSmallestBytes; }
constexpr std::size_t rounded_up(std::size_t bytes) {
  return (bytes + kPageBytes - 1) / kPageBytes * kPageBytes;
}
}  // namespace huge_pages

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  constexpr HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (!huge_pages::worth_it(bytes))
      return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T)}));
    void* p = std::aligned_alloc(huge_pages::kPageBytes, huge_pages::rounded_up(bytes));
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Advice only: a kernel without transparent huge pages refuses it, and the memory
    // stays usable as it is.
    (void)madvise(p, huge_pages::rounded_up(bytes), MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (!huge_pages::worth_it(n * sizeof(T))) {
      ::operator delete(p, std::align_val_t{alignof(T)});
      return;
    }
    std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

// A vector whose storage goes on huge pages once it is large (see above).
template <class T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace riser
