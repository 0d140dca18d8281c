#include "core/plan/distance_fields.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <utility>

namespace sgplan::plan {
DistanceFields::DistanceFields(const ProductGraph& graph) : graph_(graph) {}

int DistanceFields::AddSource(std::vector<uint32_t> nodes) {
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  for (size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i] == nodes) return static_cast<int>(i);
  }
  sources_.push_back(std::move(nodes));
  fields_.push_back(nullptr);
  return static_cast<int>(sources_.size() - 1);
}

void DistanceFields::BuildReverse() {
  const size_t n = graph_.num_nodes();
  rev_offsets_.assign(n + 1, 0);
  for (uint32_t t : graph_.edge_targets) ++rev_offsets_[t + 1];
  for (size_t v = 0; v < n; ++v) rev_offsets_[v + 1] += rev_offsets_[v];
  rev_from_.resize(graph_.edge_targets.size());
  rev_edge_.resize(graph_.edge_targets.size());
  std::vector<uint64_t> fill(rev_offsets_.begin(), rev_offsets_.end() - 1);
  for (uint32_t u = 0; u < n; ++u) {
    for (uint64_t e = graph_.edge_offsets[u]; e < graph_.edge_offsets[u + 1]; ++e) {
      const uint64_t slot = fill[graph_.edge_targets[e]]++;
      rev_from_[slot] = u;
      rev_edge_[slot] = static_cast<uint32_t>(e);
    }
  }
}

const DistanceField& DistanceFields::Get(int id) {
  if (fields_[id] != nullptr) return *fields_[id];
  const auto t0 = std::chrono::steady_clock::now();
  if (rev_offsets_.empty()) BuildReverse();
  const size_t n = graph_.num_nodes();
  auto field = std::make_unique<DistanceField>();
  field->dist.assign(n, std::numeric_limits<double>::infinity());
  std::vector<double>& d = field->dist;
  field->next_edge.assign(n, kNoEdge);
  using Item = std::pair<double, uint32_t>;
  std::vector<Item> storage;
  storage.reserve(n);
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap(std::greater<Item>(), std::move(storage));
  for (uint32_t s : sources_[id]) {
    d[s] = 0.0;
    heap.push({0.0, s});
  }
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[v]) continue;
    for (uint64_t r = rev_offsets_[v]; r < rev_offsets_[v + 1]; ++r) {
      const uint32_t u = rev_from_[r];
      const double du = dv + graph_.edge_costs[rev_edge_[r]];
      if (du < d[u]) {
        d[u] = du;
        field->next_edge[u] = rev_edge_[r];
        heap.push({du, u});
      }
    }
  }
  fields_[id] = std::move(field);
  ++computed_;
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return *fields_[id];
}

size_t DistanceFields::MemoryBytes() const {
  size_t bytes = (rev_offsets_.capacity() * 8) + (rev_from_.capacity() + rev_edge_.capacity()) * 4;
  for (const auto& s : sources_) bytes += s.capacity() * 4;
  for (const auto& f : fields_) {
    if (f != nullptr) bytes += f->dist.capacity() * 8 + f->next_edge.capacity() * 4;
  }
  return bytes;
}

}  // namespace sgplan::plan
