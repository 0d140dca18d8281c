// Distance fields that depend on the scene alone, shared by the planners of every mission on one scene: a node
// set's distances, first edges and settling order do not depend on the mission (its labels only shape the
// per-mission run_end stretches, rebuilt from the cached order). A mission's rooms, floors and reach targets
// recur across missions, so the second mission on a scene pays only for what is new. Bounded by a memory budget
// (least recently used fields go first); thread-safe; bound to the first graph it serves (by its arrays' identity),
// so it must be destroyed with its scene (a new scene at the same address would be taken for the old one).
#ifndef SGPLAN_CORE_PLAN_SCENE_FIELD_CACHE_H_
#define SGPLAN_CORE_PLAN_SCENE_FIELD_CACHE_H_

#include <cstddef>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "core/common/huge_page_allocator.h"
#include "core/plan/product_graph.h"

namespace sgplan::plan {

// The scene-only part of a distance field (see distance_fields.h), immutable once built and shared.
struct SceneField {
  common::HugeVector<double> dist;
  common::HugeVector<uint32_t> next_edge;
  common::HugeVector<uint32_t> order;  // nodes in settling order (successors before the nodes whose path they continue)
  size_t MemoryBytes() const { return dist.capacity() * 8 + (next_edge.capacity() + order.capacity()) * 4; }
};

class SceneFieldCache {
 public:
  using Entry = SceneField;

  explicit SceneFieldCache(size_t max_bytes = size_t{128} << 20) : max_bytes_(max_bytes) {}

  // FailedPrecondition when the cache already serves another graph (a cache is for one scene).
  absl::Status Bind(const ProductGraph& graph);
  // The field of exactly `nodes` (sorted, distinct), or null.
  std::shared_ptr<const Entry> Find(const std::vector<uint32_t>& nodes);
  void Insert(const std::vector<uint32_t>& nodes, std::shared_ptr<const Entry> entry);

  size_t hits() const;
  size_t misses() const;
  size_t size() const;
  size_t MemoryBytes() const;

 private:
  using Lru = std::list<std::vector<uint32_t>>;
  struct Slot {
    std::shared_ptr<const Entry> entry;
    Lru::iterator lru;
  };
  mutable std::mutex mu_;
  const size_t max_bytes_;
  const void* graph_key_ = nullptr;
  size_t graph_nodes_ = 0, graph_edges_ = 0;
  std::map<std::vector<uint32_t>, Slot> slots_;
  Lru lru_;  // most recent first
  size_t bytes_ = 0, hits_ = 0, misses_ = 0;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_SCENE_FIELD_CACHE_H_
