// h_LTL of paper §IV-C (Eq. 3–5), consistent on the anchor level:
//   h(s, q) = 0 for accepting q, else min over active labels l of  D_l(s) + g(l, T(q, l)),
// where D_l(s) is a geodesic lower bound on the distance from s to a node labelled l, g(l, q) is the cheapest
// label sequence to acceptance in the label abstraction (edge cost c_l(l1, l2) = min over nodes labelled l1 of
// D_l2), found by a fixpoint over the small automaton, and the active labels are those that change some
// automaton state (labels that never do cannot bring acceptance closer, so dropping them keeps h admissible and
// consistent while making it stronger). D_l comes either from one distance field per proposition
// (D_l = max over the label's propositions; few Dijkstras) or from one field per active label (exact, more).
//
// Strengthening (optional, on by default): per automaton state q, a table H_q over the nodes — the exact cost-to-go
// of the product from (s, q), computed backwards from acceptance, one state at a time:
//   H_acc = 0;  H_q(s) = min over edges s -> t of c(s, t) + A_q(t),  where arriving at t from q gives
//   A_q(t) = H_q(t) when T(q, l(t)) = q, H_q'(t) when it moves on to a live q' = T(q, l(t)), +inf when it dies.
// One multi-source Dijkstra per state on the reversed graph, seeded at the nodes that move q on (with the
// successor's table) and passing only through nodes where q stays: unlike a distance over the whole graph it
// cannot cross the region that kills the run or changes the state, so on an acyclic automaton (self-loops aside)
// the tables are exact and the optimum is a walk down them (cost_to_go_walk.h). Automaton cycles are handled by
// passes from H = 0 upwards (every pass keeps H a lower bound and consistent). States of one cost class (which the
// scene's labels cannot tell apart, AutomatonTable::cost_class) share one table, and a move within the class counts
// as staying: a cycle inside a class is no cycle here. h = max(label-abstraction h, H_q),
// which stays consistent; without the label abstraction (LtlHeuristicOptions::label_abstraction), h = H_q. Only the
// states a run from the initial state can reach over the scene's labels get tables (a plan from any other state, given
// to PlanFrom, uses the label abstraction alone, or h = 0 without it). Where the memory budget cannot hold a table for
// each of those states, none gets one (h is the label abstraction alone): the states nearest acceptance, the ones a
// partial set would cover, are where the label abstraction is already tight.
#ifndef SGPLAN_CORE_PLAN_LTL_HEURISTIC_H_
#define SGPLAN_CORE_PLAN_LTL_HEURISTIC_H_

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/huge_page_allocator.h"
#include "core/common/interrupt.h"
#include "core/plan/automaton_table.h"
#include "core/plan/distance_fields.h"
#include "core/plan/euclidean_distance.h"
#include "core/plan/product_graph.h"
#include "core/plan/product_state.h"
#include "core/search/search_domain.h"

namespace sgplan::plan {

// kPerProposition / kPerLabel: geodesic (distance fields); kEuclidean: straight-line distance to the nearest node
// of each proposition (kd-tree, as the paper's reference implementation), scaled to stay below geodesic ones.
enum class LabelDistance { kPerProposition, kPerLabel, kEuclidean };

struct LtlHeuristicOptions {
  bool product_fields = true;  // build the H_q fields (see above)
  // Memory for the fields (|V| doubles each): all reachable states' fields, or none.
  size_t product_fields_max_bytes = size_t{256} << 20;
  int max_cycle_passes = 4;  // passes over the automaton's cycles (1 suffices for a DAG)
  int threads = 2;           // an acyclic automaton's fields are built in parallel
  PositionFn position;       // node positions, for LabelDistance::kEuclidean
  // false: no label abstraction, so no distance field is read: h = H_q, and 0 for a state without a table. For a
  // planner whose tables are exact on every reachable state (ExactByConstruction), where the label bound is
  // never the larger term and its fields would be built for nothing.
  bool label_abstraction = true;
};

class LtlHeuristic : public search::Heuristic {
 public:
  // `proposition_fields[p]`: the field id (in `fields`) of proposition p's node set (bit p of the masks).
  static absl::StatusOr<std::unique_ptr<LtlHeuristic>> Build(const ProductGraph& graph, const AutomatonTable& automaton,
                                                             std::span<const uint64_t> label_masks,
                                                             std::span<const int> proposition_fields,
                                                             LabelDistance mode, DistanceFields& fields,
                                                             const LtlHeuristicOptions& options = {},
                                                             const common::Interrupt* stop = nullptr);

  // Its distance columns may point into its own storage: never copied.
  LtlHeuristic(const LtlHeuristic&) = delete;
  LtlHeuristic& operator=(const LtlHeuristic&) = delete;

  // State ids as the product domain's (product_state.h).
  double Value(search::StateId state) override { return NodeValue(layout_.NodeOf(state), layout_.QOf(state)); }
  double NodeValue(uint32_t node, uint32_t q) const;

  size_t num_active_labels() const { return active_.size(); }
  uint32_t num_states() const { return num_q_; }
  size_t num_nodes() const { return layout_.num_nodes; }
  // g(l, q) of Eq. 4 for label id l (+inf for an inactive label or a dead state; 0 for an active label without
  // the label abstraction).
  double LabelCost(uint32_t label, uint32_t q) const;
  bool has_label_abstraction() const { return label_bound_; }
  double build_seconds() const { return build_seconds_; }
  double product_seconds() const { return product_seconds_; }  // of build_seconds(): the per-state fields
  bool has_product_fields() const { return !product_.empty(); }
  // The per-state fields built: one per cost class (AutomatonTable::cost_class) of the states that have one.
  size_t num_product_fields() const { return layout_.num_nodes == 0 ? 0 : product_.size() / layout_.num_nodes; }
  // Whether state q has a per-state field (H_q); the others use the label abstraction alone.
  bool HasProductField(uint32_t q) const { return q < product_row_.size() && product_row_[q] >= 0; }
  // Whether every live state the initial one reaches has a per-state field and the fields are the exact
  // cost-to-go (an acyclic automaton, or passes over its cycles that converged): then a plan from any of those
  // states is a walk down them (cost_to_go_walk.h).
  bool ExactOnEveryReachableState() const { return exact_on_reachable_; }
  // Before any field is built: whether Build() with `options` over `num_nodes` nodes will give
  // ExactOnEveryReachableState() (an acyclic automaton over the reachable states, all of them within the budget),
  // unless stopped. False says nothing: cycle passes may still converge.
  static bool ExactByConstruction(const AutomatonTable& automaton, size_t num_nodes,
                                  const LtlHeuristicOptions& options);
  size_t MemoryBytes() const;

 private:
  LtlHeuristic() = default;
  double Dist(uint32_t node, size_t a) const;
  // The label abstraction's bound at (node, q), q live and not accepting: min over active labels of D_l + g.
  double LabelBound(uint32_t node, uint32_t q) const;
  // The distance columns, then g_ and next_cost_ (LtlHeuristicOptions::label_abstraction).
  absl::Status BuildLabelAbstraction(const ProductGraph& graph, const AutomatonTable& automaton,
                                     std::span<const uint64_t> label_masks, std::span<const int> proposition_fields,
                                     DistanceFields& fields, const LtlHeuristicOptions& options,
                                     const common::Interrupt* stop);
  // node_dist_ from columns_ (node-major: one cache line per node for a search); columns_ then point into it.
  void CopyColumnsNodeMajor();
  void AddColumn(const double* column, std::shared_ptr<const void> owner);
  // Build()'s phases. Sets active_ and active_index_: the labels that move some live automaton state.
  void FindActiveLabels(const AutomatonTable& automaton);
  // node_dist_ with one column per proposition the active labels use (kPerProposition, kEuclidean); errors when a
  // label uses a proposition without a field or when `stop` fired.
  absl::Status FillPropositionColumns(const ProductGraph& graph, std::span<const uint64_t> label_masks,
                                      std::span<const int> proposition_fields, DistanceFields& fields,
                                      const LtlHeuristicOptions& options, const common::Interrupt* stop);
  // node_dist_ with one column per active label (kPerLabel); errors when `stop` fired.
  absl::Status FillLabelColumns(const ProductGraph& graph, DistanceFields& fields, const common::Interrupt* stop);
  // c_l(a, b) = min over nodes labelled a of D_b, at [a * |active| + b].
  std::vector<double> LabelStepCosts(const ProductGraph& graph) const;
  // g_ (the fixpoint of Eq. 4) and next_cost_ from the costs c_l.
  void SolveLabelAbstraction(const AutomatonTable& automaton, const std::vector<double>& cl);

  uint32_t num_q_ = 1;
  // Per q, copied from the automaton table so that the heuristic stands on its own: a planner on a later scene
  // version may keep using it after the planner that built it is gone (MissionPlannerOptions::lower_bounds).
  std::vector<uint8_t> accepting_, dead_;
  std::vector<uint32_t> active_;       // active label ids
  std::vector<int32_t> active_index_;  // label id -> index in active_, -1 inactive
  std::vector<uint64_t> active_mask_;  // per active label: its propositions, as bits of used_props_
  LabelDistance mode_ = LabelDistance::kPerProposition;
  bool label_bound_ = true;  // the label abstraction was built (LtlHeuristicOptions::label_abstraction)
  size_t width_ = 0;         // distance columns: per proposition used, or per active label
  // Distance column i at node v is columns_[i][v * column_stride_]. As built, each column is a distance field's
  // scene part (or the Euclidean distances), kept alive by its owner, with stride 1. Where every reachable state
  // has an exact per-state field, a plan walks and rarely reads them, so they stay as they are; otherwise a search
  // reads them at every state, and they are copied node-major into node_dist_ (stride width_).
  std::vector<const double*> columns_;
  size_t column_stride_ = 1;
  std::vector<std::shared_ptr<const void>> column_owners_;
  common::HugeVector<double> node_dist_;  // [node * width_ + column], when copied
  std::vector<double> g_;                 // [a * num_q + q]: g(l_a, q)
  std::vector<double> next_cost_;         // [q * |active| + a]: g(l_a, T(q, l_a)), +inf when T(q, l_a) is dead
  std::vector<int32_t> product_row_;      // per q: row of product_ (-1: none); one row per cost class
  std::vector<uint32_t> row_state_;       // while the rows are built: per q, the state whose row it shares
  common::HugeVector<double> product_;    // [row * num_nodes + node]: H_q
  ProductStateLayout layout_;
  double build_seconds_ = 0.0;
  double product_seconds_ = 0.0;
  bool exact_on_reachable_ = false;

  // False when `stop` fired; `*rows_done` counts the fields finished.
  bool BuildProductFields(const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                          const LtlHeuristicOptions& options, const common::Interrupt* stop, size_t* rows_done,
                          size_t* rows_total);
  // BuildProductFields()'s schedules, false when `stop` fired. Acyclic automaton: the rows on `threads` threads,
  // each once its successors' rows are done.
  bool BuildAcyclicRowsInParallel(const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                                  const std::vector<uint32_t>& rows, const std::vector<std::vector<uint32_t>>& succ,
                                  const std::vector<uint8_t>& candidate, int threads, const common::Interrupt* stop,
                                  size_t* rows_done);
  // The rows of `order`, `passes` times while some row still changes; *converged: a pass changed none.
  bool BuildRowsInOrder(const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                        const std::vector<uint32_t>& order, int passes, const common::Interrupt* stop,
                        size_t* rows_done, bool* converged);
  // One thread's work arrays for ComputeProductRow, reused across its rows.
  struct RowScratch {
    static constexpr uint32_t kStays = 0xffffffffu, kDies = 0xfffffffeu;
    void SetTransitions(uint32_t q, const AutomatonTable& automaton, std::span<const uint32_t> row_state);
    std::vector<uint32_t> moves;  // per label: kStays, kDies or the live successor
    std::vector<uint32_t> seed_nodes;
    std::vector<double> seed_values;
    std::vector<uint32_t> exits;  // nodes where q does not stay (seeds and nodes that kill the run)
    std::vector<double> exit_values;
    std::vector<double> next;  // only for rows computed more than once (automaton cycles)
    std::vector<uint8_t> passable;
    DistanceFields::Workspace workspace;
  };
  // Fills the scratch's passable flags, seeds (with their successors' values) and exits for state q; true when
  // some node kills the run.
  bool CollectSeeds(uint32_t q, const ProductGraph& graph, const AutomatonTable& automaton, RowScratch& scratch) const;
  // H_q from the current rows of q's successors. `in_place`: the row's only computation (acyclic automaton), true;
  // else true when the row changed. Sets *stopped (row unchanged unless in place) when `stop` fired.
  bool ComputeProductRow(uint32_t q, const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                         bool in_place, RowScratch& scratch, const common::Interrupt* stop, bool* stopped);
  void StepOutOfExits(const ProductGraph& graph, RowScratch& scratch, double* arrive) const;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_LTL_HEURISTIC_H_
