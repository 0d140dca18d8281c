// HugePageAllocator<T, Source> / HugeVector<T> / DenseHugeVector<T>: the allocator, and the std::vectors over it,
// for the project's large flat arrays — the scene's per-node and per-edge arrays, the planner's distance fields,
// h_LTL tables and search tables.
//
// Why: these arrays are megabytes to gigabytes, filled once and then read at random. On 4 KiB pages, the page
// faults of their first touch dominated scene import and plan preprocessing on virtual machines (where a fault
// costs the most), and the planners' random access to them missed the TLB. So large blocks are 2 MiB-aligned whole
// huge pages marked for transparent huge pages (madvise(MADV_HUGEPAGE), advisory: without THP it has no effect).
// Smaller blocks, and systems without MADV_HUGEPAGE, use operator new.
//
// Where the large blocks come from (BlockSource), because the two kinds of array want opposite things:
// - kFreshMapping (HugeVector): an anonymous mmap per block of 2 MiB or more, unmapped when freed. The kernel hands it
// out zeroed
//   and a page costs nothing until touched — right for search and heuristic tables, of which a search touches a
//   small part.
// - kHeap (DenseHugeVector): glibc's heap (aligned_alloc from 4 MiB on), elements value-initialised as by
//   std::allocator. Freed blocks are kept by the heap and reused without a page fault — right for arrays written
//   whole and built again and again (the scene's: every import and every scene version), where fresh mappings made
//   repeated imports slower (Allensville 48 → 86 ms, Benevolence 195 → 240 ms) and aligning the 2–4 MiB blocks
//   too cost the heap its reuse (Allensville 99 ms).
//
// Fresh mappings' zeroed blocks: every block comes zeroed (small ones are cleared), and construct() without
// arguments default-initialises instead of value-initialising, so a zero-filled array costs no pass of its own —
// resize(n) on a fresh vector leaves n zeros without writing them. That is only right for types whose all-zero
// bytes are their value-initialised value: arithmetic types, PODs of them, Eigen fixed-size vectors (whose default
// constructor leaves the zero bytes alone). Caveat: capacity a vector reuses is not zeroed again — resize() after a
// shrink (or after clear()) leaves the old values in the reused elements, not zeros; pass a value (resize(n, T{}),
// assign(n, T{})) where that matters.
//
// Stateless; any two instances of one source are equal.
#ifndef SGPLAN_CORE_COMMON_HUGE_PAGE_ALLOCATOR_H_
#define SGPLAN_CORE_COMMON_HUGE_PAGE_ALLOCATOR_H_

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace sgplan::common {

namespace huge_pages {
inline constexpr size_t kHugePage = size_t{2} << 20;

// Heap blocks from this size on are huge-page aligned: below it, aligning them costs the heap more than it gains.
inline constexpr size_t kHugeHeapBlock = size_t{4} << 20;

inline size_t WholeHugePages(size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

// A fresh anonymous mapping of whole huge pages, 2 MiB aligned: over-map by one huge page and trim.
inline void* MapFresh(size_t bytes) {
  const size_t len = WholeHugePages(bytes);
  void* raw = mmap(nullptr, len + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > start) munmap(raw, aligned - start);
  const uintptr_t end = start + len + kHugePage;
  if (end > aligned + len) munmap(reinterpret_cast<void*>(aligned + len), end - (aligned + len));
  return reinterpret_cast<void*>(aligned);
}

inline void* FromHeap(size_t bytes, size_t alignment, bool cleared) {
  void* p = alignment > 0 ? std::aligned_alloc(alignment, WholeHugePages(bytes)) : ::operator new(bytes);
  if (p == nullptr) throw std::bad_alloc();
  if (cleared) std::memset(p, 0, bytes);
  return p;
}

// Fresh mappings come zeroed; heap blocks are not cleared (their elements are value-initialised when constructed).
inline void* Allocate(size_t bytes, bool fresh_mapping) {
#ifdef MADV_HUGEPAGE
  if (bytes >= (fresh_mapping ? kHugePage : kHugeHeapBlock)) {
    void* p = fresh_mapping ? MapFresh(bytes) : FromHeap(bytes, kHugePage, false);
    madvise(p, WholeHugePages(bytes), MADV_HUGEPAGE);
    return p;
  }
#endif
  return FromHeap(bytes, 0, fresh_mapping);
}

inline void Free(void* p, size_t bytes, bool fresh_mapping) {
#ifdef MADV_HUGEPAGE
  if (bytes >= (fresh_mapping ? kHugePage : kHugeHeapBlock)) {
    if (fresh_mapping) {
      munmap(p, WholeHugePages(bytes));
    } else {
      std::free(p);
    }
    return;
  }
#endif
  ::operator delete(p);
}
}  // namespace huge_pages

enum class BlockSource { kFreshMapping, kHeap };

template <typename T, BlockSource kSource = BlockSource::kFreshMapping>
struct HugePageAllocator {
  // What the zeroed blocks need: nothing to run at destruction. That the zero bytes are the value-initialised
  // value is the caller's part (see above).
  static_assert(std::is_trivially_destructible_v<T>, "zeroed blocks stand for trivially destructible elements only");
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = HugePageAllocator<U, kSource>;
  };
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U, kSource>&) {}  // NOLINT: allocator rebinding
  T* allocate(size_t n) { return static_cast<T*>(huge_pages::Allocate(n * sizeof(T), kFresh)); }
  void deallocate(T* p, size_t n) { huge_pages::Free(p, n * sizeof(T), kFresh); }
  // Fresh mappings: default-initialisation, as the zeroed block already holds the value-initialised elements
  // (see above). Heap blocks: value-initialisation, as std::allocator does.
  template <typename U>
  void construct(U* p) noexcept {
    if constexpr (kFresh) {
      ::new (static_cast<void*>(p)) U;
    } else {
      ::new (static_cast<void*>(p)) U();
    }
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U, kSource>&) const {
    return true;
  }

 private:
  static constexpr bool kFresh = kSource == BlockSource::kFreshMapping;
};

// A vector whose large buffers are fresh zeroed huge-page mappings: for tables touched sparsely.
template <typename T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

// A vector whose large buffers are huge-page-aligned heap blocks: for arrays written whole and rebuilt often.
template <typename T>
using DenseHugeVector = std::vector<T, HugePageAllocator<T, BlockSource::kHeap>>;

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_HUGE_PAGE_ALLOCATOR_H_
