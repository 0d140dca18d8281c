// h_LLM of paper §IV-D: the cost of the guide an LLM gave for (the node's room, automaton state) — the sum of its
// calls' costs, e.g. Euclidean distances between entity centres. Inadmissible: used only by non-anchor queues.
// Where no guide exists (a node in no room, a (room, state) the table lacks) it falls back to another heuristic.
#ifndef SGPLAN_CORE_PLAN_LLM_HEURISTIC_H_
#define SGPLAN_CORE_PLAN_LLM_HEURISTIC_H_

#include <cstdint>
#include <span>
#include <vector>

#include "core/plan/automaton_table.h"
#include "core/plan/product_state.h"
#include "core/search/search_domain.h"

namespace sgplan::plan {

class LlmHeuristic : public search::Heuristic {
 public:
  // `node_room[v]`: room index of node v or -1; `room_state_cost[room * num_states + q]`: the guide's cost, NaN
  // when there is none. `fallback` may be null (then 0). References must outlive the heuristic.
  LlmHeuristic(std::span<const int32_t> node_room, std::vector<double> room_state_cost, const AutomatonTable& automaton,
               search::Heuristic* fallback)
      : node_room_(node_room),
        cost_(std::move(room_state_cost)),
        automaton_(automaton),
        nq_(automaton.num_states),
        layout_{static_cast<uint32_t>(node_room.size())},
        fallback_(fallback) {}

  double Value(search::StateId state) override;
  // Share of (room, state) pairs with a guide, for reports.
  double Coverage() const;

 private:
  std::span<const int32_t> node_room_;
  std::vector<double> cost_;
  const AutomatonTable& automaton_;
  uint32_t nq_;
  ProductStateLayout layout_;  // node_room has one entry per node
  search::Heuristic* fallback_;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_LLM_HEURISTIC_H_
