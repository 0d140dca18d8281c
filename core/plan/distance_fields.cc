#include "core/plan/distance_fields.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

#include "core/plan/radix_heap.h"

namespace sgplan::plan {

// Per-thread work arrays of one Dijkstra, reused across fields.
struct DijkstraScratch {
  RadixHeap heap;
  std::vector<uint32_t> order;  // nodes in settling order
};

DistanceFields::DistanceFields(const ProductGraph& graph) : graph_(graph) {}
DistanceFields::~DistanceFields() = default;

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
  rev_cost_.resize(graph_.edge_targets.size());
  std::vector<uint64_t> fill(rev_offsets_.begin(), rev_offsets_.end() - 1);
  for (uint32_t u = 0; u < n; ++u) {
    for (uint64_t e = graph_.edge_offsets[u]; e < graph_.edge_offsets[u + 1]; ++e) {
      const uint64_t slot = fill[graph_.edge_targets[e]]++;
      rev_from_[slot] = u;
      rev_edge_[slot] = static_cast<uint32_t>(e);
      rev_cost_[slot] = graph_.edge_costs[e];
    }
  }
}

std::unique_ptr<DistanceField> DistanceFields::Compute(int id, DijkstraScratch& scratch, const Interrupt* stop) const {
  if (stop != nullptr && stop->Stopped()) return nullptr;  // before allocating anything
  const size_t n = graph_.num_nodes();
  auto field = std::make_unique<DistanceField>();
  field->dist.assign(n, std::numeric_limits<double>::infinity());
  field->next_edge.assign(n, kNoEdge);
  double* d = field->dist.data();
  uint32_t* next = field->next_edge.data();
  RadixHeap& heap = scratch.heap;
  heap.Clear();
  scratch.order.clear();
  scratch.order.reserve(n);
  for (uint32_t s : sources_[id]) {
    d[s] = 0.0;
    heap.Push(0.0, s);
  }
  const uint64_t* roff = rev_offsets_.data();
  const uint32_t* rfrom = rev_from_.data();
  const uint32_t* redge = rev_edge_.data();
  const double* rcost = rev_cost_.data();
  uint32_t polls = 0;
  while (!heap.empty()) {
    if (stop != nullptr && stop->Poll(polls)) return nullptr;
    const RadixHeap::Item item = heap.Pop();
    const uint32_t v = item.id;
    const double dv = RadixHeap::DoubleOf(item.key);
    if (dv > d[v]) continue;  // stale: v settled earlier at a smaller distance
    scratch.order.push_back(v);
    for (uint64_t r = roff[v]; r < roff[v + 1]; ++r) {
      const uint32_t u = rfrom[r];
      const double du = dv + rcost[r];
      if (du < d[u]) {
        d[u] = du;
        next[u] = redge[r];
        heap.Push(du, u);
      }
    }
  }
  // Stretches of equal labels, in settling order (a node's successor settles before it).
  field->run_end.assign(n, kNoEdge);
  uint32_t* run = field->run_end.data();
  for (uint32_t v : scratch.order) {
    if (next[v] == kNoEdge) continue;
    const uint32_t w = graph_.edge_targets[next[v]];
    if (next[w] == kNoEdge) {
      run[v] = w;
      continue;
    }
    const uint32_t x = graph_.edge_targets[next[w]];
    run[v] = graph_.node_label[x] == graph_.node_label[w] ? run[w] : w;
  }
  return field;
}

bool DistanceFields::SeededDistances(std::span<const uint32_t> nodes, std::span<const double> values, double* d,
                                     const Interrupt* stop) {
  if (rev_offsets_.empty()) BuildReverse();
  const size_t n = graph_.num_nodes();
  std::fill(d, d + n, std::numeric_limits<double>::infinity());
  RadixHeap heap;
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (values[i] < d[nodes[i]]) {
      d[nodes[i]] = values[i];
      heap.Push(values[i], nodes[i]);
    }
  }
  const uint64_t* roff = rev_offsets_.data();
  const uint32_t* rfrom = rev_from_.data();
  const double* rcost = rev_cost_.data();
  uint32_t polls = 0;
  while (!heap.empty()) {
    if (stop != nullptr && stop->Poll(polls)) return false;
    const RadixHeap::Item item = heap.Pop();
    const uint32_t v = item.id;
    const double dv = RadixHeap::DoubleOf(item.key);
    if (dv > d[v]) continue;
    for (uint64_t r = roff[v]; r < roff[v + 1]; ++r) {
      const uint32_t u = rfrom[r];
      const double du = dv + rcost[r];
      if (du < d[u]) {
        d[u] = du;
        heap.Push(du, u);
      }
    }
  }
  return true;
}

const DistanceField& DistanceFields::Get(int id) { return *TryGet(id, nullptr); }

const DistanceField* DistanceFields::TryGet(int id, const Interrupt* stop) {
  if (fields_[id] != nullptr) return fields_[id].get();
  const auto t0 = std::chrono::steady_clock::now();
  if (rev_offsets_.empty()) BuildReverse();
  DijkstraScratch scratch;
  fields_[id] = Compute(id, scratch, stop);
  if (fields_[id] != nullptr) ++computed_;
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return fields_[id].get();
}

bool DistanceFields::ComputeAll(int threads, const Interrupt* stop) {
  std::vector<int> todo;
  for (size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i] == nullptr) todo.push_back(static_cast<int>(i));
  }
  if (todo.empty()) return true;
  const auto t0 = std::chrono::steady_clock::now();
  if (rev_offsets_.empty()) BuildReverse();
  std::atomic<size_t> next{0};
  std::atomic<size_t> done{0};
  auto work = [&] {
    DijkstraScratch scratch;
    for (size_t k; (k = next.fetch_add(1)) < todo.size();) {
      if (stop != nullptr && stop->Stopped()) return;
      fields_[todo[k]] = Compute(todo[k], scratch, stop);
      if (fields_[todo[k]] == nullptr) return;
      done.fetch_add(1, std::memory_order_relaxed);
    }
  };
  const int extra = std::max(0, std::min<int>(threads, static_cast<int>(todo.size())) - 1);
  std::vector<std::thread> pool;
  for (int i = 0; i < extra; ++i) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  computed_ += done.load();
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return done.load() == todo.size();
}

size_t DistanceFields::MemoryBytes() const {
  size_t bytes =
      (rev_offsets_.capacity() + rev_cost_.capacity()) * 8 + (rev_from_.capacity() + rev_edge_.capacity()) * 4;
  for (const auto& s : sources_) bytes += s.capacity() * 4;
  for (const auto& f : fields_) {
    if (f != nullptr) bytes += f->dist.capacity() * 8 + (f->next_edge.capacity() + f->run_end.capacity()) * 4;
  }
  return bytes;
}

}  // namespace sgplan::plan
