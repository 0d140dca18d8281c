// Geodesic distance fields over the scene graph: for a node set (a proposition's nodes, a room, a floor), the
// shortest-path distance from every node to the set and the first edge of such a path. Registered cheaply and
// computed on first use (multi-source Dijkstra on the reversed graph), so only the fields a query touches cost
// time; computed fields and their time and memory are counted for the preprocessing report.
#ifndef SGPLAN_CORE_PLAN_DISTANCE_FIELDS_H_
#define SGPLAN_CORE_PLAN_DISTANCE_FIELDS_H_

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <thread>
#include <utility>
#include <vector>

#include "core/common/huge_page_allocator.h"
#include "core/common/interrupt.h"
#include "core/plan/product_graph.h"
#include "core/plan/scene_field_cache.h"

namespace sgplan::plan {

inline constexpr uint32_t kNoEdge = std::numeric_limits<uint32_t>::max();

struct DistanceField {
  // Distance to the set; +inf when the set is unreachable. A view into `scene`.
  std::span<const double> dist;
  // Per node: the CSR index of the first edge on a shortest path to the set; kNoEdge inside the set or when
  // unreachable. A view into `scene`.
  std::span<const uint32_t> next_edge;
  // Per node v outside the set: the last node u of the longest stretch of the shortest path after v whose nodes
  // all carry the label of v's successor (u = v's successor when the next label differs). A jump walks these
  // stretches, one automaton step each where the state is stable under the label, instead of every node. Empty
  // when the fields were built without label stretches.
  common::HugeVector<uint32_t> run_end;
  // The arrays that depend on the scene alone (shared with a SceneFieldCache and other missions' planners).
  std::shared_ptr<const SceneField> scene;
};

class DistanceFields {
 public:
  explicit DistanceFields(const ProductGraph& graph);
  ~DistanceFields();

  // Registers a node set; an identical set registered before returns the same id.
  int AddSource(std::vector<uint32_t> nodes);
  // The id of the registered set equal to `nodes` (sorted, distinct), or -1.
  int FindSource(std::span<const uint32_t> nodes) const;
  // What one more field holds per node of the graph, with the label stretches as set now.
  size_t FieldBytesPerNode() const { return sizeof(double) + sizeof(uint32_t) * (label_stretches_ ? 2 : 1); }
  // The field of a registered set, computed on first use.
  const DistanceField& Get(int id);
  // As Get(), but null when `stop` fires while the field is computed (nothing is kept; a later call starts over).
  const DistanceField* TryGet(int id, const common::Interrupt* stop);
  // Multi-source Dijkstra toward seeds with initial values: dist[v] = min over seeds i of d(v, nodes[i]) +
  // values[i] (+inf when none is reachable). `dist` has num_nodes entries. Not counted as a field.
  // Thread-safe once PrepareReverse() has run (it builds the reversed graph every Dijkstra here walks), with one
  // `workspace` (reused work arrays; may be null) per thread. False (and `dist` unusable) when `stop` fired.
  class Workspace {
   public:
    Workspace();
    ~Workspace();

   private:
    friend class DistanceFields;
    std::unique_ptr<struct DijkstraScratch> scratch_;
  };
  bool SeededDistances(std::span<const uint32_t> nodes, std::span<const double> values, double* dist,
                       const common::Interrupt* stop = nullptr, Workspace* workspace = nullptr);
  // As SeededDistances(), but a path may enter only nodes with passable[v] != 0 (beyond its seed): nothing relaxes
  // into a node that is not passable, so a seed keeps its value and any other such node stays +inf. For cost-to-go
  // fields of the product, where entering some nodes changes or kills the automaton state.
  bool GatedSeededDistances(std::span<const uint32_t> nodes, std::span<const double> values,
                            std::span<const uint8_t> passable, double* dist, const common::Interrupt* stop = nullptr,
                            Workspace* workspace = nullptr);
  void PrepareReverse() {
    if (!reverse_ready_) BuildReverse();
  }
  // Computes every registered field not computed yet, on up to `threads` threads (fields are independent). False
  // when `stop` fired: the fields finished before it are kept, the others are not. It returns as soon as the
  // calling thread sees the stop; the other threads (each within a poll of it) are joined later, by the next call
  // here or by the destructor, so a caller can give back what it held first. `stop` must then outlive this object.
  bool ComputeAll(int threads, const common::Interrupt* stop = nullptr);
  // Fields are looked up in (and added to) `cache` (may be null; must outlive this object), which must be bound
  // to this graph (SceneFieldCache::Bind).
  void set_cache(SceneFieldCache* cache) { cache_ = cache; }
  // Off: fields computed from now on leave run_end empty (4 bytes a node each); a jump then walks node by node.
  // For a planner whose plans walk h_LTL's tables and rarely search.
  void set_label_stretches(bool on) { label_stretches_ = on; }
  size_t cache_hits() const { return cache_hits_.load(); }
  bool IsComputed(int id) const { return fields_[id] != nullptr; }
  // The id of a computed field over exactly `nodes` (sorted, distinct), or -1. Safe while other threads only
  // read fields (no field is being added or computed).
  int FindComputed(std::span<const uint32_t> nodes) const;
  // The graph served as its own reverse (known once a field or PrepareReverse() ran).
  bool symmetric() const { return reverse_ready_ && rev_offsets_.empty(); }

  // The node set of a registered field (sorted, distinct).
  std::span<const uint32_t> source(int id) const { return sources_[id]; }
  size_t num_sources() const { return sources_.size(); }
  size_t num_computed() const { return computed_; }
  double compute_seconds() const { return seconds_; }
  size_t MemoryBytes() const;

 private:
  void BuildReverse();
  void BuildCostCodes();
  void FillRunEnds(DistanceField& field, std::span<const uint32_t> order) const;
  // Null when `stop` fired.
  std::unique_ptr<DistanceField> Compute(int id, struct DijkstraScratch& scratch, const common::Interrupt* stop) const;
  // Multi-source Dijkstra on the reversed graph from (value, node) seeds, in any order, into `d` (+inf
  // filled); records the settling order in the scratch when asked, and first edges in `next` only for the
  // comparison-queue fallback. False when `stop` fired.
  // `gate(v)`: whether v may take a value from a neighbour (PassAll: every node).
  struct PassAll {
    bool operator()(uint32_t) const { return true; }
  };
  template <typename Gate>
  bool Run(std::span<const std::pair<double, uint32_t>> seeds, double* d, DijkstraScratch& scratch, bool record_order,
           uint32_t* next, const common::Interrupt* stop, Gate gate) const;
  template <typename Gate>
  bool SeededRun(std::span<const uint32_t> nodes, std::span<const double> values, double* d,
                 const common::Interrupt* stop, Workspace* workspace, Gate gate);

  // Waits for the threads a stopped ComputeAll() left finishing their last field.
  void JoinStopped();

  const ProductGraph& graph_;
  std::vector<std::vector<uint32_t>> sources_;
  std::vector<std::unique_ptr<DistanceField>> fields_;
  bool label_stretches_ = true;
  // Reversed CSR: for node v, the forward edges u -> v as (u, cost, forward edge index). A symmetric graph (every
  // edge has a twin back at the same cost, as on grids) is its own reverse: the views then point at the graph
  // and nothing is built.
  bool reverse_ready_ = false;
  std::span<const uint64_t> roff_;
  std::span<const uint32_t> rfrom_;
  std::span<const double> rcost_;
  std::vector<uint64_t> rev_offsets_;
  std::vector<uint32_t> rev_from_;
  std::vector<uint32_t> rev_edge_;   // built only when costs can be 0 (first edges are then kept during Dijkstra)
  std::vector<double> rev_cost_;     // the forward edge's cost, stored in reversed order: no indirection in Dijkstra
  std::vector<uint8_t> rcost_code_;  // per reversed edge: index into cost_table_ (empty: > 256 distinct costs)
  std::vector<double> cost_table_;
  double min_cost_ = 0.0, max_cost_ = 0.0;
  bool use_buckets_ = false;        // edge costs suit a bucket queue (see bucket_queue.h); else a radix heap
  bool first_edges_after_ = false;  // costs > 0: first edges are found after Dijkstra from the distances
  SceneFieldCache* cache_ = nullptr;
  mutable std::atomic<size_t> cache_hits_{0};
  size_t computed_ = 0;
  double seconds_ = 0.0;
  std::vector<std::thread> stopped_threads_;  // of a stopped ComputeAll(); they write only fields_[their field]
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_DISTANCE_FIELDS_H_
