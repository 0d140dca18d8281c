// HugePageAllocator<T> / HugeVector<T>: the allocator, and the std::vector over it, for the project's large flat
// arrays — the scene's per-node and per-edge arrays, the planner's distance fields, h_LTL tables and search tables.
//
// Why: these arrays are megabytes to gigabytes, filled once and then read at random. On 4 KiB pages, the page
// faults of their first touch dominated scene import and plan preprocessing on virtual machines (where a fault
// costs the most), and the planners' random access to them missed the TLB. So blocks of at least 2 MiB are
// mapped directly (anonymous mmap), trimmed to a 2 MiB-aligned range of whole huge pages and marked for
// transparent huge pages (madvise(MADV_HUGEPAGE), advisory: without THP it has no effect): filling a fresh array
// of a few MiB takes a handful of page faults instead of one per 4 KiB page. Smaller blocks, and systems without
// MADV_HUGEPAGE, use operator new.
//
// Zeroed blocks: every block comes zeroed (fresh mappings are; small blocks are cleared), and construct() without
// arguments default-initialises instead of value-initialising, so a zero-filled array costs no pass of its own —
// resize(n) on a fresh vector leaves n zeros without writing them. That is only right for types whose all-zero
// bytes are their value-initialised value: arithmetic types, PODs of them, Eigen fixed-size vectors (whose default
// constructor leaves the zero bytes alone). Caveat: capacity a vector reuses is not zeroed again — resize() after
// a shrink (or after clear()) leaves the old values in the reused elements, not zeros; pass a value
// (resize(n, T{}), assign(n, T{})) where that matters.
//
// Stateless; any two instances are equal.
#ifndef SGPLAN_CORE_COMMON_HUGE_PAGE_ALLOCATOR_H_
#define SGPLAN_CORE_COMMON_HUGE_PAGE_ALLOCATOR_H_

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace sgplan::common {

namespace huge_pages {
inline constexpr size_t kHugePage = size_t{2} << 20;

inline void* Allocate(size_t bytes) {
#ifdef MADV_HUGEPAGE
  if (bytes >= kHugePage) {
    // Over-map by one huge page and trim to a 2 MiB aligned range of whole huge pages.
    const size_t len = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* raw = mmap(nullptr, len + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
    const uintptr_t aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
    if (aligned > start) munmap(raw, aligned - start);
    const uintptr_t end = start + len + kHugePage;
    if (end > aligned + len) munmap(reinterpret_cast<void*>(aligned + len), end - (aligned + len));
    madvise(reinterpret_cast<void*>(aligned), len, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(aligned);
  }
#endif
  void* p = ::operator new(bytes);
  std::memset(p, 0, bytes);
  return p;
}

inline void Free(void* p, size_t bytes) {
#ifdef MADV_HUGEPAGE
  if (bytes >= kHugePage) {
    munmap(p, (bytes + kHugePage - 1) / kHugePage * kHugePage);
    return;
  }
#endif
  ::operator delete(p);
}
}  // namespace huge_pages

template <typename T>
struct HugePageAllocator {
  // What the zeroed blocks need: nothing to run at destruction. That the zero bytes are the value-initialised
  // value is the caller's part (see above).
  static_assert(std::is_trivially_destructible_v<T>, "zeroed blocks stand for trivially destructible elements only");
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: allocator rebinding
  T* allocate(size_t n) { return static_cast<T*>(huge_pages::Allocate(n * sizeof(T))); }
  void deallocate(T* p, size_t n) { huge_pages::Free(p, n * sizeof(T)); }
  // Default-initialisation: the zeroed block already holds the value-initialised elements (see above).
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

// A vector whose large buffers live on huge pages.
template <typename T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_HUGE_PAGE_ALLOCATOR_H_
