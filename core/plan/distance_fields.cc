#include "core/plan/distance_fields.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <utility>

#include "core/search/bucket_queue.h"
#include "core/search/radix_heap.h"

namespace sgplan::plan {

// Per-thread work arrays of one Dijkstra, reused across fields.
struct DijkstraScratch {
  search::RadixHeap heap;
  search::BucketQueue buckets;
  std::vector<uint8_t> settled;
  std::vector<uint32_t> order;                     // nodes in settling order
  std::vector<std::pair<double, uint32_t>> seeds;  // (value, node)
  std::vector<std::pair<double, uint32_t>> sorted_seeds;
  std::vector<uint32_t> bucket_counts;
};

DistanceFields::Workspace::Workspace() : scratch_(std::make_unique<DijkstraScratch>()) {}
DistanceFields::Workspace::~Workspace() = default;

DistanceFields::DistanceFields(const ProductGraph& graph) : graph_(graph) {}
DistanceFields::~DistanceFields() { JoinStopped(); }

void DistanceFields::JoinStopped() {
  for (std::thread& t : stopped_threads_) t.join();
  stopped_threads_.clear();
}

namespace {

void SortDistinct(std::vector<uint32_t>& nodes) {
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
}

}  // namespace

int DistanceFields::FindSource(std::span<const uint32_t> nodes) const {
  for (size_t i = 0; i < sources_.size(); ++i) {
    if (std::equal(sources_[i].begin(), sources_[i].end(), nodes.begin(), nodes.end())) return static_cast<int>(i);
  }
  return -1;
}

int DistanceFields::AddSource(std::vector<uint32_t> nodes) {
  JoinStopped();  // they index fields_
  SortDistinct(nodes);
  const int found = FindSource(nodes);
  if (found >= 0) return found;
  sources_.push_back(std::move(nodes));
  fields_.push_back(nullptr);
  return static_cast<int>(sources_.size() - 1);
}

namespace {

constexpr size_t kPrefetchAhead = 6;

// Every edge u -> v of cost c has an edge v -> u of cost c (so the edge set equals its reverse). Rows longer than
// 64 are not searched (false): the check stays linear.
bool IsSymmetric(const ProductGraph& g) {
  const size_t n = g.num_nodes();
  const uint64_t* off = g.edge_offsets.data();
  const uint32_t* to = g.edge_targets.data();
  const double* cost = g.edge_costs.data();
  for (uint32_t u = 0; u < n; ++u) {
    for (uint64_t e = off[u]; e < off[u + 1]; ++e) {
      const uint32_t v = to[e];
      if (off[v + 1] - off[v] > 64) return false;
      bool twin = false;
      for (uint64_t f = off[v]; f < off[v + 1] && !twin; ++f) twin = to[f] == u && cost[f] == cost[e];
      if (!twin) return false;
    }
  }
  return true;
}

// The seeds ordered by their bucket of `q` (the order the scan takes them in; within a bucket any order will do):
// `seeds` itself when already so, else a counting sort by bucket into scratch.sorted_seeds — linear, where a
// comparison sort of the many seeds of a cost-to-go row cost a few percent of it — or, for buckets far more
// numerous than the seeds, a comparison sort.
std::span<const std::pair<double, uint32_t>> SeedsInBucketOrder(std::span<const std::pair<double, uint32_t>> seeds,
                                                                const search::BucketQueue& q,
                                                                DijkstraScratch& scratch) {
  uint64_t last = 0, max_bucket = 0;
  bool ordered = true;
  for (const auto& seed : seeds) {
    const uint64_t b = q.BucketOf(seed.first);
    ordered = ordered && b >= last;
    last = b;
    max_bucket = std::max(max_bucket, b);
  }
  if (ordered) return seeds;
  std::vector<std::pair<double, uint32_t>>& out = scratch.sorted_seeds;
  out.assign(seeds.begin(), seeds.end());
  if (max_bucket > 4 * seeds.size() + 4096) {
    std::sort(out.begin(), out.end());
    return out;
  }
  std::vector<uint32_t>& start = scratch.bucket_counts;
  start.assign(max_bucket + 2, 0);
  for (const auto& seed : seeds) ++start[q.BucketOf(seed.first) + 1];
  for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  for (const auto& seed : seeds) out[start[q.BucketOf(seed.first)]++] = seed;
  return out;
}

// Exact Dijkstra on a bucket queue (see bucket_queue.h): a bucket's nodes are final when it is reached. Costs
// come from `cost(r)` for reversed edge r; `cost_data` (the array cost() reads) is prefetched. Seeds in any order.
struct BucketScan {
  const uint64_t* roff;
  const uint32_t* rfrom;
  size_t num_nodes;
  double min_cost, max_cost;
  const common::Interrupt* stop;

  template <typename CostFn, typename CostData, typename Gate>
  bool Run(std::span<const std::pair<double, uint32_t>> unordered_seeds, double* d, DijkstraScratch& scratch,
           bool record_order, CostFn cost, const CostData* cost_data, Gate gate) const {
    search::BucketQueue& q = scratch.buckets;
    double base = unordered_seeds.front().first;
    for (const auto& seed : unordered_seeds) base = std::min(base, seed.first);
    q.Reset(base, min_cost, max_cost);
    const std::span<const std::pair<double, uint32_t>> seeds = SeedsInBucketOrder(unordered_seeds, q, scratch);
    scratch.settled.assign(num_nodes, 0);
    uint8_t* settled = scratch.settled.data();
    uint32_t polls = 0;
    size_t k = 0;
    while (true) {
      if (q.empty()) {
        if (k == seeds.size()) break;
        q.JumpTo(q.BucketOf(seeds[k].first));
      }
      for (; k < seeds.size() && q.BucketOf(seeds[k].first) <= q.current(); ++k) {
        const auto [value, node] = seeds[k];
        if (value < d[node]) {
          d[node] = value;
          q.Push(value, node);
        }
      }
      std::vector<uint32_t>& bucket = q.CurrentBucket();
      for (size_t i = 0; i < bucket.size(); ++i) {
        if (stop != nullptr && stop->Poll(polls)) return false;
        // The walk is bound by memory latency: fetch the rows of the nodes a few entries ahead (the bucket is
        // known in advance), their offsets first.
        if (i + 2 * kPrefetchAhead < bucket.size()) __builtin_prefetch(roff + bucket[i + 2 * kPrefetchAhead]);
        if (i + kPrefetchAhead < bucket.size()) {
          const uint64_t r = roff[bucket[i + kPrefetchAhead]];
          __builtin_prefetch(rfrom + r);
          __builtin_prefetch(cost_data + r);
          if constexpr (sizeof(CostData) > 4) __builtin_prefetch(cost_data + r + 7);
        }
        const uint32_t v = bucket[i];
        if (settled[v]) continue;
        settled[v] = 1;
        if (record_order) scratch.order.push_back(v);
        const double dv = d[v];
        for (uint64_t r = roff[v]; r < roff[v + 1]; ++r) {
          const uint32_t u = rfrom[r];
          const double du = dv + cost(r);
          if (du < d[u] && gate(u)) {
            d[u] = du;
            q.Push(du, u);
          }
        }
      }
      q.Advance();
    }
    return true;
  }
};

}  // namespace

int DistanceFields::FindComputed(std::span<const uint32_t> nodes) const {
  const int id = FindSource(nodes);  // sources are distinct: at most one can match
  return id >= 0 && fields_[id] != nullptr ? id : -1;
}

void DistanceFields::BuildReverse() {
  const size_t n = graph_.num_nodes();
  min_cost_ = std::numeric_limits<double>::infinity();
  max_cost_ = 0.0;
  for (double c : graph_.edge_costs) {
    min_cost_ = std::min(min_cost_, c);
    max_cost_ = std::max(max_cost_, c);
  }
  first_edges_after_ = min_cost_ > 0.0;
  use_buckets_ = !graph_.edge_costs.empty() && search::BucketQueue::Suits(min_cost_, max_cost_);
  reverse_ready_ = true;
  if (first_edges_after_ && IsSymmetric(graph_)) {
    roff_ = graph_.edge_offsets;
    rfrom_ = graph_.edge_targets;
    rcost_ = graph_.edge_costs;
    BuildCostCodes();
    return;
  }
  rev_offsets_.assign(n + 1, 0);
  for (uint32_t t : graph_.edge_targets) ++rev_offsets_[t + 1];
  for (size_t v = 0; v < n; ++v) rev_offsets_[v + 1] += rev_offsets_[v];
  rev_from_.resize(graph_.edge_targets.size());
  if (!first_edges_after_) rev_edge_.resize(graph_.edge_targets.size());
  rev_cost_.resize(graph_.edge_targets.size());
  std::vector<uint64_t> fill(rev_offsets_.begin(), rev_offsets_.end() - 1);
  for (uint32_t u = 0; u < n; ++u) {
    for (uint64_t e = graph_.edge_offsets[u]; e < graph_.edge_offsets[u + 1]; ++e) {
      const uint64_t slot = fill[graph_.edge_targets[e]]++;
      rev_from_[slot] = u;
      if (!first_edges_after_) rev_edge_[slot] = static_cast<uint32_t>(e);
      rev_cost_[slot] = graph_.edge_costs[e];
    }
  }
  roff_ = rev_offsets_;
  rfrom_ = rev_from_;
  rcost_ = rev_cost_;
  BuildCostCodes();
}

void DistanceFields::BuildCostCodes() {
  // Grids have few distinct costs (a step, a diagonal, stairs): a byte per edge instead of a double cuts the
  // memory each Dijkstra streams through. More than 256 distinct costs: none.
  cost_table_.clear();
  rcost_code_.resize(rcost_.size());
  uint8_t last = 0;
  for (size_t r = 0; r < rcost_.size(); ++r) {
    const double c = rcost_[r];
    if (cost_table_.empty() || cost_table_[last] != c) {
      size_t i = 0;
      while (i < cost_table_.size() && cost_table_[i] != c) ++i;
      if (i == cost_table_.size()) {
        if (i == 256) {
          cost_table_.clear();
          rcost_code_.clear();
          rcost_code_.shrink_to_fit();
          return;
        }
        cost_table_.push_back(c);
      }
      last = static_cast<uint8_t>(i);
    }
    rcost_code_[r] = last;
  }
}

template <typename Gate>
bool DistanceFields::Run(std::span<const std::pair<double, uint32_t>> seeds, double* d, DijkstraScratch& scratch,
                         bool record_order, uint32_t* next, const common::Interrupt* stop, Gate gate) const {
  const uint64_t* roff = roff_.data();
  const uint32_t* rfrom = rfrom_.data();
  const double* rcost = rcost_.data();
  if (record_order) scratch.order.clear();
  if (seeds.empty()) return true;
  if (use_buckets_) {
    BucketScan scan{roff, rfrom, graph_.num_nodes(), min_cost_, max_cost_, stop};
    if (!cost_table_.empty()) {
      const uint8_t* code = rcost_code_.data();
      const double* table = cost_table_.data();
      return scan.Run(
          seeds, d, scratch, record_order, [code, table](uint64_t r) { return table[code[r]]; }, code, gate);
    }
    return scan.Run(
        seeds, d, scratch, record_order, [rcost](uint64_t r) { return rcost[r]; }, rcost, gate);
  }
  search::RadixHeap& heap = scratch.heap;
  heap.Clear();
  for (const auto& [value, node] : seeds) {
    if (value < d[node]) {
      d[node] = value;
      heap.Push(value, node);
    }
  }
  const uint32_t* redge = next != nullptr && !rev_edge_.empty() ? rev_edge_.data() : nullptr;
  uint32_t polls = 0;
  while (!heap.empty()) {
    if (stop != nullptr && stop->Poll(polls)) return false;
    const search::RadixHeap::Item item = heap.Pop();
    const uint32_t v = item.id;
    const double dv = search::RadixHeap::DoubleOf(item.key);
    if (dv > d[v]) continue;  // stale: v settled earlier at a smaller distance
    if (record_order) scratch.order.push_back(v);
    for (uint64_t r = roff[v]; r < roff[v + 1]; ++r) {
      const uint32_t u = rfrom[r];
      const double du = dv + rcost[r];
      if (du < d[u] && gate(u)) {
        d[u] = du;
        if (redge != nullptr) next[u] = redge[r];
        heap.Push(du, u);
      }
    }
  }
  return true;
}

std::unique_ptr<DistanceField> DistanceFields::Compute(int id, DijkstraScratch& scratch,
                                                       const common::Interrupt* stop) const {
  if (stop != nullptr && stop->Stopped()) return nullptr;  // before allocating anything
  const size_t n = graph_.num_nodes();
  std::shared_ptr<const SceneField> shared = cache_ != nullptr ? cache_->Find(sources_[id]) : nullptr;
  if (shared != nullptr) {
    cache_hits_.fetch_add(1, std::memory_order_relaxed);
  } else {
    auto built = std::make_shared<SceneField>();
    built->dist.assign(n, std::numeric_limits<double>::infinity());
    // Filled by the first-edge pass below, or by Dijkstra itself (the fallback) from kNoEdge.
    if (first_edges_after_) {
      built->next_edge.resize(n);
    } else {
      built->next_edge.assign(n, kNoEdge);
    }
    double* d = built->dist.data();
    uint32_t* next = built->next_edge.data();
    scratch.seeds.clear();
    for (uint32_t s : sources_[id]) scratch.seeds.push_back({0.0, s});
    scratch.order.reserve(n);
    if (!Run(scratch.seeds, d, scratch, /*record_order=*/true, first_edges_after_ ? nullptr : next, stop, PassAll{})) {
      return nullptr;
    }
    if (first_edges_after_) {
      // First edges: a forward edge whose target's distance plus its cost gives the node's distance exactly (the
      // sum Dijkstra formed; costs > 0 make it lead strictly closer). A pass in node order reads the CSR in order.
      const uint64_t* off = graph_.edge_offsets.data();
      const uint32_t* to = graph_.edge_targets.data();
      const double* cost = graph_.edge_costs.data();
      for (uint32_t u = 0; u < n; ++u) {
        const double du = d[u];
        next[u] = kNoEdge;
        if (du == 0.0 || du == std::numeric_limits<double>::infinity()) continue;
        // Among equally short ways on, the one through the closest neighbour: the neighbour an exactly ordered
        // Dijkstra settles first, so paths keep the shape a heap-based search gives them (diagonals first).
        double best = std::numeric_limits<double>::infinity();
        for (uint64_t e = off[u]; e < off[u + 1]; ++e) {
          const double dt = d[to[e]];
          if (dt + cost[e] == du && dt < best) {
            best = dt;
            next[u] = static_cast<uint32_t>(e);
          }
        }
      }
    }
    // The settling order is kept only for other missions (their label stretches); without a cache it is dropped.
    if (cache_ != nullptr) {
      built->order.assign(scratch.order.begin(), scratch.order.end());
      cache_->Insert(sources_[id], built);
    }
    shared = std::move(built);
  }
  auto field = std::make_unique<DistanceField>();
  field->dist = shared->dist;
  field->next_edge = shared->next_edge;
  if (label_stretches_) {
    FillRunEnds(*field, cache_ != nullptr ? std::span<const uint32_t>(shared->order)
                                          : std::span<const uint32_t>(scratch.order));
  }
  field->scene = std::move(shared);
  return field;
}

void DistanceFields::FillRunEnds(DistanceField& field, std::span<const uint32_t> order) const {
  // Stretches of equal labels, in settling order (a node's successor settles before it).
  field.run_end.assign(graph_.num_nodes(), kNoEdge);
  uint32_t* run = field.run_end.data();
  const uint32_t* next = field.next_edge.data();
  for (uint32_t v : order) {
    if (next[v] == kNoEdge) continue;
    const uint32_t w = graph_.edge_targets[next[v]];
    if (next[w] == kNoEdge) {
      run[v] = w;
      continue;
    }
    const uint32_t x = graph_.edge_targets[next[w]];
    run[v] = graph_.node_label[x] == graph_.node_label[w] ? run[w] : w;
  }
}

bool DistanceFields::SeededDistances(std::span<const uint32_t> nodes, std::span<const double> values, double* d,
                                     const common::Interrupt* stop, Workspace* workspace) {
  return SeededRun(nodes, values, d, stop, workspace, PassAll{});
}

bool DistanceFields::GatedSeededDistances(std::span<const uint32_t> nodes, std::span<const double> values,
                                          std::span<const uint8_t> passable, double* d, const common::Interrupt* stop,
                                          Workspace* workspace) {
  const uint8_t* open = passable.data();
  return SeededRun(nodes, values, d, stop, workspace, [open](uint32_t v) { return open[v] != 0; });
}

template <typename Gate>
bool DistanceFields::SeededRun(std::span<const uint32_t> nodes, std::span<const double> values, double* d,
                               const common::Interrupt* stop, Workspace* workspace, Gate gate) {
  if (!reverse_ready_) BuildReverse();
  const size_t n = graph_.num_nodes();
  std::fill(d, d + n, std::numeric_limits<double>::infinity());
  Workspace local;
  DijkstraScratch& scratch = workspace != nullptr ? *workspace->scratch_ : *local.scratch_;
  scratch.seeds.clear();
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (values[i] < std::numeric_limits<double>::infinity()) scratch.seeds.push_back({values[i], nodes[i]});
  }
  return Run(scratch.seeds, d, scratch, /*record_order=*/false, nullptr, stop, gate);
}

const DistanceField& DistanceFields::Get(int id) { return *TryGet(id, nullptr); }

const DistanceField* DistanceFields::TryGet(int id, const common::Interrupt* stop) {
  if (!stopped_threads_.empty()) JoinStopped();  // one may be writing fields_[id]
  if (fields_[id] != nullptr) return fields_[id].get();
  const auto t0 = std::chrono::steady_clock::now();
  if (!reverse_ready_) BuildReverse();
  DijkstraScratch scratch;
  fields_[id] = Compute(id, scratch, stop);
  if (fields_[id] != nullptr) ++computed_;
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return fields_[id].get();
}

bool DistanceFields::ComputeAll(int threads, const common::Interrupt* stop) {
  JoinStopped();
  // Shared with the threads, which may outlive this call when it stops.
  struct Run {
    std::vector<int> todo;
    std::atomic<size_t> next{0};
    std::atomic<size_t> done{0};
  };
  auto run = std::make_shared<Run>();
  for (size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i] == nullptr) run->todo.push_back(static_cast<int>(i));
  }
  if (run->todo.empty()) return true;
  const auto t0 = std::chrono::steady_clock::now();
  if (!reverse_ready_) BuildReverse();
  auto work = [this, run, stop] {
    DijkstraScratch scratch;
    for (size_t k; (k = run->next.fetch_add(1)) < run->todo.size();) {
      if (stop != nullptr && stop->Stopped()) return;
      fields_[run->todo[k]] = Compute(run->todo[k], scratch, stop);
      if (fields_[run->todo[k]] == nullptr) return;
      run->done.fetch_add(1, std::memory_order_relaxed);
    }
  };
  const int extra = std::max(0, std::min<int>(threads, static_cast<int>(run->todo.size())) - 1);
  std::vector<std::thread> pool;
  for (int i = 0; i < extra; ++i) pool.emplace_back(work);
  work();
  const bool stopped = stop != nullptr && stop->Stopped();
  if (stopped) {
    // Joining waits for each thread's next poll of `stop`: left to whoever tears this down.
    stopped_threads_ = std::move(pool);
  } else {
    for (std::thread& t : pool) t.join();
  }
  computed_ += run->done.load();
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return !stopped && run->done.load() == run->todo.size();
}

size_t DistanceFields::MemoryBytes() const {
  size_t bytes = (rev_offsets_.capacity() + rev_cost_.capacity()) * 8 +
                 (rev_from_.capacity() + rev_edge_.capacity()) * 4 + rcost_code_.capacity();
  for (const auto& s : sources_) bytes += s.capacity() * 4;
  for (const auto& f : fields_) {
    if (f != nullptr) bytes += f->scene->MemoryBytes() + f->run_end.capacity() * 4;
  }
  return bytes;
}

}  // namespace sgplan::plan
