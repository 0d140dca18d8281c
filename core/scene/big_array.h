// BigVector<T>: std::vector whose large buffers (>= 4 MiB) are 2 MiB-aligned and marked for transparent huge
// pages. Scene arrays are written once and then read by every plan; first-touch page faults dominated import
// time on 4 KiB pages, and huge pages also cut TLB misses in the planners' random access to them.
#ifndef SGPLAN_CORE_SCENE_BIG_ARRAY_H_
#define SGPLAN_CORE_SCENE_BIG_ARRAY_H_

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace sgplan::scene {

template <typename T>
class HugePageAllocator {
 public:
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugeThreshold) return static_cast<T*>(::operator new(bytes));
    const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (p == nullptr) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advisory: without THP it simply has no effect
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) noexcept {
    if (n * sizeof(T) < kHugeThreshold) {
      ::operator delete(p);
    } else {
      std::free(p);
    }
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }

 private:
  static constexpr size_t kHugePage = size_t{2} << 20;
  static constexpr size_t kHugeThreshold = size_t{4} << 20;
};

template <typename T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_BIG_ARRAY_H_
