// Exact monotone bucket queue for Dijkstra when every edge costs at least some c_min > 0 (Dinitz's refinement of
// Dial's algorithm): keys fall into buckets of width w slightly below c_min, so no node can improve another of
// its own bucket (that would take an edge shorter than w) and a whole bucket settles in any order — here its
// insertion order, which follows the wavefront and keeps memory access local. Buckets live in a ring of
// ceil(c_max / w) + 2 slots: every live key lies within c_max of the current bucket. Ids only (4 bytes an
// entry); the caller keeps the distances and drops entries of nodes already settled.
#ifndef SGPLAN_CORE_SEARCH_BUCKET_QUEUE_H_
#define SGPLAN_CORE_SEARCH_BUCKET_QUEUE_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sgplan::search {

class BucketQueue {
 public:
  // Largest c_max / c_min handled (the ring's size); beyond it callers use a comparison-based queue.
  static constexpr double kMaxCostRatio = double{1 << 20};

  // False (queue unusable) when the costs do not suit a bucket queue.
  static bool Suits(double min_cost, double max_cost) {
    return min_cost > 0.0 && std::isfinite(max_cost) && max_cost / min_cost <= kMaxCostRatio;
  }

  // Keys from `base` upwards; edge costs within [min_cost, max_cost] (Suits() must hold).
  void Reset(double base, double min_cost, double max_cost) {
    // The shrink keeps "no improvement inside a bucket" true under the rounding of the index computation.
    const double width = min_cost * (1.0 - 1e-6);
    inv_width_ = 1.0 / width;
    base_ = base;
    const size_t ring = static_cast<size_t>(max_cost / width) + 2;
    if (ring_.size() < ring) ring_.resize(ring);
    ring_size_ = ring;
    for (size_t i = 0; i < ring_size_; ++i) ring_[i].clear();
    current_ = 0;
    size_ = 0;
  }

  // Bucket number of a key (>= the current one for every key Dijkstra pushes).
  uint64_t BucketOf(double key) const { return static_cast<uint64_t>((key - base_) * inv_width_); }
  uint64_t current() const { return current_; }
  bool empty() const { return size_ == 0; }

  void Push(double key, uint32_t id) {
    uint64_t b = BucketOf(key);
    if (b < current_) b = current_;  // cannot happen for Dijkstra's keys; kept safe under rounding
    ring_[b % ring_size_].push_back(id);
    ++size_;
  }

  // The current bucket (entries may be appended while it is walked, so index it, don't iterate).
  std::vector<uint32_t>& CurrentBucket() { return ring_[current_ % ring_size_]; }
  // Drops the current bucket (fully walked) and moves to the next one.
  void Advance() {
    std::vector<uint32_t>& b = CurrentBucket();
    size_ -= b.size();
    b.clear();
    ++current_;
  }
  // Jumps to bucket `b` (> current) when the queue is empty.
  void JumpTo(uint64_t b) {
    if (b > current_) current_ = b;
  }

  size_t MemoryBytes() const {
    size_t bytes = 0;
    for (const auto& b : ring_) bytes += b.capacity() * sizeof(uint32_t);
    return bytes;
  }

 private:
  std::vector<std::vector<uint32_t>> ring_;
  size_t ring_size_ = 1;
  double base_ = 0.0, inv_width_ = 1.0;
  uint64_t current_ = 0;
  size_t size_ = 0;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_BUCKET_QUEUE_H_
