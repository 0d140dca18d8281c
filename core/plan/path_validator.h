// Independent check of a returned path: it re-walks the edges in the graph's CSR, re-sums their costs,
// recomputes each node's label mask from the labeling and steps the mission's own DFA (not the planner's
// restricted table), so a bug in the planner's domain cannot hide in its own check.
#ifndef SGPLAN_CORE_PLAN_PATH_VALIDATOR_H_
#define SGPLAN_CORE_PLAN_PATH_VALIDATOR_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <span>

#include "absl/status/status.h"

namespace sgplan::plan {

struct ValidatorInputs {
  std::span<const uint64_t> edge_offsets;
  std::span<const uint32_t> edge_targets;
  std::span<const double> edge_costs;
  std::function<uint64_t(uint32_t node)> node_mask;         // label mask of a node
  std::function<uint32_t(uint32_t q, uint64_t mask)> next;  // the DFA
  std::function<bool(uint32_t q)> accepting;
  uint32_t initial = 0;
};

// The cost of the cheapest edge from `from` to `to` in the inputs' CSR; nullopt when there is none (an edge of
// infinite cost counts as none). `from` must be a node of the graph.
std::optional<double> CheapestEdge(const ValidatorInputs& inputs, uint32_t from, uint32_t to);

// OK when: every consecutive pair is joined by an edge, the edge costs sum to `claimed_cost` (relative 1e-9),
// the run from `initial` over the labels of every node is accepted at the last node and at no earlier node, and
// (when `claimed_states` is non-empty) the automaton states match. Otherwise InvalidArgument naming the index.
absl::Status ValidatePath(const ValidatorInputs& inputs, std::span<const uint32_t> nodes, double claimed_cost,
                          std::span<const uint32_t> claimed_states = {});

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_PATH_VALIDATOR_H_
