// Binary min-heap over dense integer ids whose positions live in a caller-visible flat array, so a search can
// decrease a key, test membership or remove an element in O(log n) without any per-element allocation. Equal
// keys are ordered by a second value (`tie`, smaller first; 0 when not given).
#ifndef SGPLAN_CORE_SEARCH_INTRUSIVE_HEAP_H_
#define SGPLAN_CORE_SEARCH_INTRUSIVE_HEAP_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace sgplan::search {

class IntrusiveHeap {
 public:
  static constexpr uint32_t kAbsent = std::numeric_limits<uint32_t>::max();

  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  // Smallest key, +inf when empty.
  double MinKey() const { return entries_.empty() ? std::numeric_limits<double>::infinity() : entries_[0].key; }
  uint32_t Top() const { return entries_[0].id; }
  bool Contains(uint32_t id) const { return id < pos_.size() && pos_[id] != kAbsent; }

  // Inserts id, or moves it to `key` (up or down) when present.
  void Push(uint32_t id, double key, double tie = 0.0) {
    if (id >= pos_.size()) pos_.resize(static_cast<size_t>(id) + 1 + pos_.size() / 2, kAbsent);
    uint32_t p = pos_[id];
    if (p == kAbsent) {
      p = static_cast<uint32_t>(entries_.size());
      entries_.push_back({key, tie, id});
      pos_[id] = p;
      SiftUp(p);
      return;
    }
    const Entry old = entries_[p];
    entries_[p].key = key;
    entries_[p].tie = tie;
    if (Less(entries_[p], old)) {
      SiftUp(p);
    } else {
      SiftDown(p);
    }
  }

  uint32_t Pop() {
    const uint32_t id = entries_[0].id;
    RemoveAt(0);
    return id;
  }

  void Remove(uint32_t id) {
    if (Contains(id)) RemoveAt(pos_[id]);
  }

  // Recomputes every key with `key_of(id)` and restores the heap in O(n) (Floyd); ids whose key is +inf drop out.
  template <typename KeyOf>
  void Rekey(KeyOf key_of) {
    RekeyWithTie([&](uint32_t id) { return std::pair<double, double>(key_of(id), 0.0); });
  }
  // The same with (key, tie) pairs.
  template <typename KeyTieOf>
  void RekeyWithTie(KeyTieOf key_tie_of) {
    size_t kept = 0;
    for (size_t i = 0; i < entries_.size(); ++i) {
      const auto [key, tie] = key_tie_of(entries_[i].id);
      const Entry e{key, tie, entries_[i].id};
      if (e.key == std::numeric_limits<double>::infinity()) {
        pos_[e.id] = kAbsent;
        continue;
      }
      entries_[kept++] = e;
    }
    entries_.resize(kept);
    for (size_t i = 0; i < kept; ++i) pos_[entries_[i].id] = static_cast<uint32_t>(i);
    for (size_t i = kept / 2; i-- > 0;) SiftDown(static_cast<uint32_t>(i));
  }

  template <typename Fn>
  void ForEach(Fn fn) const {
    for (const Entry& e : entries_) fn(e.id);
  }

  void Clear() {
    for (const Entry& e : entries_) pos_[e.id] = kAbsent;
    entries_.clear();
  }

  size_t MemoryBytes() const { return entries_.capacity() * sizeof(Entry) + pos_.capacity() * sizeof(uint32_t); }

 private:
  struct Entry {
    double key;
    double tie;
    uint32_t id;
  };
  static bool Less(const Entry& a, const Entry& b) { return a.key < b.key || (a.key == b.key && a.tie < b.tie); }

  void RemoveAt(uint32_t p) {
    pos_[entries_[p].id] = kAbsent;
    const Entry last = entries_.back();
    entries_.pop_back();
    if (p == entries_.size()) return;
    const Entry old = entries_[p];
    entries_[p] = last;
    pos_[last.id] = p;
    if (Less(last, old)) {
      SiftUp(p);
    } else {
      SiftDown(p);
    }
  }

  void SiftUp(uint32_t p) {
    const Entry e = entries_[p];
    while (p > 0) {
      const uint32_t parent = (p - 1) / 2;
      if (!Less(e, entries_[parent])) break;
      entries_[p] = entries_[parent];
      pos_[entries_[p].id] = p;
      p = parent;
    }
    entries_[p] = e;
    pos_[e.id] = p;
  }

  void SiftDown(uint32_t p) {
    const Entry e = entries_[p];
    const uint32_t n = static_cast<uint32_t>(entries_.size());
    while (true) {
      uint32_t child = 2 * p + 1;
      if (child >= n) break;
      if (child + 1 < n && Less(entries_[child + 1], entries_[child])) ++child;
      if (!Less(entries_[child], e)) break;
      entries_[p] = entries_[child];
      pos_[entries_[p].id] = p;
      p = child;
    }
    entries_[p] = e;
    pos_[e.id] = p;
  }

  std::vector<Entry> entries_;
  std::vector<uint32_t> pos_;  // id -> index in entries_, kAbsent when not queued
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_INTRUSIVE_HEAP_H_
