#include "core/plan/scene_field_cache.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace sgplan::plan {

absl::Status SceneFieldCache::Bind(const ProductGraph& graph) {
  std::lock_guard<std::mutex> lock(mu_);
  const void* key = graph.edge_targets.data();
  if (graph_key_ == nullptr) {
    graph_key_ = key;
    graph_nodes_ = graph.num_nodes();
    graph_edges_ = graph.edge_targets.size();
    return absl::OkStatus();
  }
  if (key != graph_key_ || graph.num_nodes() != graph_nodes_ || graph.edge_targets.size() != graph_edges_) {
    return absl::FailedPreconditionError(
        absl::StrCat("scene_cache serves another scene graph (", graph_nodes_, " nodes); use one cache per scene"));
  }
  return absl::OkStatus();
}

std::shared_ptr<const SceneFieldCache::Entry> SceneFieldCache::Find(const std::vector<uint32_t>& nodes) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = slots_.find(nodes);
  if (it == slots_.end()) {
    ++misses_;
    return nullptr;
  }
  ++hits_;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.entry;
}

void SceneFieldCache::Insert(const std::vector<uint32_t>& nodes, std::shared_ptr<const Entry> entry) {
  const size_t bytes = entry->MemoryBytes() + nodes.size() * 4;
  std::lock_guard<std::mutex> lock(mu_);
  if (bytes > max_bytes_ || slots_.count(nodes) != 0) return;
  while (bytes_ + bytes > max_bytes_ && !lru_.empty()) {
    auto victim = slots_.find(lru_.back());
    bytes_ -= victim->second.entry->MemoryBytes() + victim->first.size() * 4;
    slots_.erase(victim);
    lru_.pop_back();
  }
  lru_.push_front(nodes);
  slots_.emplace(nodes, Slot{std::move(entry), lru_.begin()});
  bytes_ += bytes;
}

size_t SceneFieldCache::hits() const {
  std::lock_guard<std::mutex> lock(mu_);
  return hits_;
}
size_t SceneFieldCache::misses() const {
  std::lock_guard<std::mutex> lock(mu_);
  return misses_;
}
size_t SceneFieldCache::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return slots_.size();
}
size_t SceneFieldCache::MemoryBytes() const {
  std::lock_guard<std::mutex> lock(mu_);
  return bytes_;
}

}  // namespace sgplan::plan
