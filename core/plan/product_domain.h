// The hierarchical product domain of paper §IV-B over V × Q (state ids: product_state.h).
//   Level 0 (occupancy): along a graph edge s -> s', (s, q) -> (s', T(q, l(s'))); moves into a dead automaton
//   state are pruned.
//   Levels 1..K (e.g. objects, rooms, floors): from a node of the level's region, a jump along the shortest path
//   to the nearest node of another target attribute's node set. The automaton follows the label of every node on
//   that path: a jump that would pass through a forbidden label is pruned, and a jump that reaches an accepting
//   state on the way stops there (the mission ends at its first accepting state). Its cost is the path's cost.
// Distance fields for jumps are computed on first use. Goal: any state whose q is accepting.
#ifndef SGPLAN_CORE_PLAN_PRODUCT_DOMAIN_H_
#define SGPLAN_CORE_PLAN_PRODUCT_DOMAIN_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/common/interrupt.h"
#include "core/plan/automaton_table.h"
#include "core/plan/distance_fields.h"
#include "core/plan/product_graph.h"
#include "core/plan/product_state.h"
#include "core/search/search_domain.h"

namespace sgplan::plan {

struct HierarchyLevel {
  std::string name;             // "object", "room", "floor"
  std::vector<uint8_t> member;  // per node: 1 when the node lies in one of the level's attributes; empty = all
  std::vector<int> targets;     // field ids (in the shared DistanceFields) of the attributes jumps may go to
};

class ProductDomain : public search::SearchDomain {
 public:
  // All references must outlive the domain.
  ProductDomain(const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                std::vector<HierarchyLevel> levels);

  // Lazily computed jump fields stop when `stop` fires (may be null); the jumps that needed them are left out,
  // which only drops shortcuts: the occupancy level keeps every path.
  void set_interrupt(const common::Interrupt* stop) { stop_ = stop; }

  uint64_t NumStates() const override { return static_cast<uint64_t>(graph_.num_nodes()) * automaton_.num_states; }
  int NumLevels() const override { return 1 + static_cast<int>(levels_.size()); }
  bool InLevel(int level, search::StateId state) const override;
  void Successors(int level, search::StateId state, std::vector<search::Successor>* out) override;
  bool IsGoal(search::StateId state) const override { return automaton_.accepting[QOf(state)] != 0; }
  double ActionCost(search::StateId from, uint32_t action, search::StateId to) override;

  search::StateId Encode(uint32_t node, uint32_t q) const { return layout_.Encode(node, q); }
  uint32_t NodeOf(search::StateId s) const { return layout_.NodeOf(s); }
  uint32_t QOf(search::StateId s) const { return layout_.QOf(s); }
  const HierarchyLevel& level(int k) const { return levels_[k - 1]; }

  // Appends the product states the action from `from` to `to` passes through, `from` excluded and `to` included:
  // `to` for an edge, the whole walked path for a jump. Turns a search path into a node path.
  void AppendActionStates(search::StateId from, uint32_t action, search::StateId to, std::vector<search::StateId>* out);

  struct NodePath {
    std::vector<uint32_t> nodes;   // start ... goal
    std::vector<uint32_t> states;  // automaton state after each node
  };
  // A search path (states, and the action into each) as the node path it stands for, jumps walked out.
  NodePath ToNodePath(std::span<const search::StateId> states, std::span<const uint32_t> actions);

  // How often a move into a dead automaton state was pruned, per label id (for infeasibility reports).
  const std::vector<uint64_t>& blocked_by_label() const { return blocked_; }
  uint64_t jumps_generated() const { return jumps_; }

 private:
  // Walks the field's shortest path from (node, q); false when it passes through a dead automaton state.
  bool WalkJump(uint32_t node, uint32_t q, const DistanceField& field, std::vector<search::StateId>* trace,
                search::StateId* end, double* cost);

  const ProductGraph& graph_;
  const AutomatonTable& automaton_;
  DistanceFields& fields_;
  std::vector<HierarchyLevel> levels_;
  ProductStateLayout layout_;
  const common::Interrupt* stop_ = nullptr;
  std::vector<uint64_t> blocked_;
  uint64_t jumps_ = 0;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_PRODUCT_DOMAIN_H_
