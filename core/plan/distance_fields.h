// Geodesic distance fields over the scene graph: for a node set (a proposition's nodes, a room, a floor), the
// shortest-path distance from every node to the set and the first edge of such a path. Registered cheaply and
// computed on first use (multi-source Dijkstra on the reversed graph), so only the fields a query touches cost
// time; computed fields and their time and memory are counted for the preprocessing report.
#ifndef SGPLAN_CORE_PLAN_DISTANCE_FIELDS_H_
#define SGPLAN_CORE_PLAN_DISTANCE_FIELDS_H_

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "core/plan/interrupt.h"
#include "core/plan/product_graph.h"

namespace sgplan::plan {

inline constexpr uint32_t kNoEdge = std::numeric_limits<uint32_t>::max();

struct DistanceField {
  // Distance to the set; +inf when the set is unreachable.
  std::vector<double> dist;
  // Per node: the CSR index of the first edge on a shortest path to the set; kNoEdge inside the set or when
  // unreachable.
  std::vector<uint32_t> next_edge;
  // Per node v outside the set: the last node u of the longest stretch of the shortest path after v whose nodes
  // all carry the label of v's successor (u = v's successor when the next label differs). A jump walks these
  // stretches, one automaton step each where the state is stable under the label, instead of every node.
  std::vector<uint32_t> run_end;
};

class DistanceFields {
 public:
  explicit DistanceFields(const ProductGraph& graph);
  ~DistanceFields();

  // Registers a node set; an identical set registered before returns the same id.
  int AddSource(std::vector<uint32_t> nodes);
  // The field of a registered set, computed on first use.
  const DistanceField& Get(int id);
  // As Get(), but null when `stop` fires while the field is computed (nothing is kept; a later call starts over).
  const DistanceField* TryGet(int id, const Interrupt* stop);
  // Multi-source Dijkstra toward seeds with initial values: dist[v] = min over seeds i of d(v, nodes[i]) +
  // values[i] (+inf when none is reachable). `dist` has num_nodes entries. Not counted as a field.
  // Thread-safe once PrepareReverse() has run (it builds the reversed graph every Dijkstra here walks). False
  // (and `dist` unusable) when `stop` fired.
  bool SeededDistances(std::span<const uint32_t> nodes, std::span<const double> values, double* dist,
                       const Interrupt* stop = nullptr);
  void PrepareReverse() {
    if (rev_offsets_.empty()) BuildReverse();
  }
  // Computes every registered field not computed yet, on up to `threads` threads (fields are independent). False
  // when `stop` fired: the fields finished before it are kept, the others are not.
  bool ComputeAll(int threads, const Interrupt* stop = nullptr);
  bool IsComputed(int id) const { return fields_[id] != nullptr; }

  size_t num_sources() const { return sources_.size(); }
  size_t num_computed() const { return computed_; }
  double compute_seconds() const { return seconds_; }
  size_t MemoryBytes() const;

 private:
  void BuildReverse();
  // Null when `stop` fired.
  std::unique_ptr<DistanceField> Compute(int id, struct DijkstraScratch& scratch, const Interrupt* stop) const;

  const ProductGraph& graph_;
  std::vector<std::vector<uint32_t>> sources_;
  std::vector<std::unique_ptr<DistanceField>> fields_;
  // Reversed CSR: for node v, the forward edges u -> v as (u, forward edge index).
  std::vector<uint64_t> rev_offsets_;
  std::vector<uint32_t> rev_from_;
  std::vector<uint32_t> rev_edge_;
  std::vector<double> rev_cost_;  // the forward edge's cost, stored in reversed order: no indirection in Dijkstra
  size_t computed_ = 0;
  double seconds_ = 0.0;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_DISTANCE_FIELDS_H_
