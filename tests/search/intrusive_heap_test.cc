// The intrusive heap agrees with a sorted reference under random pushes, key changes, removals and rekeys.
#include "core/search/intrusive_heap.h"

#include <map>
#include <random>

#include <gtest/gtest.h>

namespace sgplan::search {
namespace {

TEST(IntrusiveHeapTest, MatchesReferenceUnderRandomOperations) {
  std::mt19937 rng(7);
  IntrusiveHeap heap;
  std::map<uint32_t, double> ref;  // id -> key
  for (int step = 0; step < 20000; ++step) {
    const int op = static_cast<int>(rng() % 10);
    const uint32_t id = rng() % 500;
    if (op < 6) {
      const double key = static_cast<double>(rng() % 1000);
      heap.Push(id, key);
      ref[id] = key;
    } else if (op < 8) {
      heap.Remove(id);
      ref.erase(id);
    } else if (!ref.empty()) {
      double min_key = 1e300;
      for (const auto& [i, k] : ref) min_key = std::min(min_key, k);
      ASSERT_EQ(heap.MinKey(), min_key);
      const uint32_t top = heap.Pop();
      ASSERT_EQ(ref.at(top), min_key);
      ref.erase(top);
    }
    ASSERT_EQ(heap.size(), ref.size());
    ASSERT_EQ(heap.Contains(id), ref.count(id) == 1);
  }
  // Rekey by negating (ids with key 13 drop out as +inf) and drain in order.
  heap.Rekey([&](uint32_t id) { return ref.at(id) == 13 ? std::numeric_limits<double>::infinity() : -ref.at(id); });
  std::erase_if(ref, [](const auto& kv) { return kv.second == 13; });
  double last = -1e300;
  size_t drained = 0;
  while (!heap.empty()) {
    const double k = heap.MinKey();
    EXPECT_GE(k, last);
    last = k;
    EXPECT_EQ(-ref.at(heap.Pop()), k);
    ++drained;
  }
  EXPECT_EQ(drained, ref.size());
}

}  // namespace
}  // namespace sgplan::search
