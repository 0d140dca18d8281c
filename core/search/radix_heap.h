// Monotone radix heap for Dijkstra over non-negative double keys: keys are ordered by their IEEE bit patterns
// (monotone for non-negative doubles), items sit in 65 buckets by the highest bit in which they differ from the
// last popped key, and a pop redistributes at most one bucket. Every key pushed must be >= the last popped key,
// which Dijkstra with non-negative edge costs guarantees. Lazy deletion: callers skip stale entries.
#ifndef SGPLAN_CORE_SEARCH_RADIX_HEAP_H_
#define SGPLAN_CORE_SEARCH_RADIX_HEAP_H_

#include <bit>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace sgplan::search {

class RadixHeap {
 public:
  struct Item {
    uint64_t key;
    uint32_t id;
  };

  static uint64_t KeyOf(double d) {
    uint64_t k;
    std::memcpy(&k, &d, sizeof k);
    return k;
  }
  static double DoubleOf(uint64_t k) {
    double d;
    std::memcpy(&d, &k, sizeof d);
    return d;
  }

  bool empty() const { return size_ == 0; }
  size_t size() const { return size_; }

  void Push(double key, uint32_t id) {
    const uint64_t k = KeyOf(key);
    buckets_[Bucket(k)].push_back({k, id});
    ++size_;
  }

  // Removes and returns an item of the smallest key. Not for an empty heap.
  Item Pop() {
    if (buckets_[0].empty()) {
      int i = 1;
      while (buckets_[i].empty()) ++i;
      uint64_t min = buckets_[i][0].key;
      for (const Item& it : buckets_[i]) min = it.key < min ? it.key : min;
      last_ = min;
      for (const Item& it : buckets_[i]) buckets_[Bucket(it.key)].push_back(it);
      buckets_[i].clear();
    }
    const Item it = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    return it;
  }

  void Clear() {
    for (auto& b : buckets_) b.clear();
    size_ = 0;
    last_ = 0;
  }

  size_t MemoryBytes() const {
    size_t bytes = 0;
    for (const auto& b : buckets_) bytes += b.capacity() * sizeof(Item);
    return bytes;
  }

 private:
  int Bucket(uint64_t k) const { return k == last_ ? 0 : 64 - std::countl_zero(k ^ last_); }

  std::vector<Item> buckets_[65];
  uint64_t last_ = 0;
  size_t size_ = 0;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_RADIX_HEAP_H_
