// The mission automaton restricted to the labels that occur in the scene: a flat table q × label id → q, with
// accepting flags, "dead" flags (no accepting state reachable over occurring labels — wider than the DFA's own
// sink) and cost classes (states the occurring labels cannot tell apart — more than the DFA's own minimisation
// merges, since it tells states apart by labels the scene lacks). Built once per (mission, scene) from any DFA
// through its Next(q, mask) function.
#ifndef SGPLAN_CORE_PLAN_AUTOMATON_TABLE_H_
#define SGPLAN_CORE_PLAN_AUTOMATON_TABLE_H_

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "absl/status/statusor.h"

namespace sgplan::plan {

struct AutomatonTable {
  uint32_t num_states = 0;
  uint32_t num_labels = 0;
  uint32_t initial = 0;
  std::vector<uint32_t> next;      // [q * num_labels + label]
  std::vector<uint8_t> accepting;  // per q
  std::vector<uint8_t> dead;       // per q: no accepting state reachable
  // Per q: states of one class have the same cost-to-go from every node (both accept, both are dead, or each
  // occurring label takes them to one class). Numbered below num_states; every dead state in one class, every
  // accepting state in one class (a plan ends at the first).
  std::vector<uint32_t> cost_class;

  uint32_t Next(uint32_t q, uint32_t label) const { return next[static_cast<size_t>(q) * num_labels + label]; }
};

// Table entries the cost classes' refinement may visit (over all its rounds): far more than a mission's automaton
// needs (|Q| 256 × 20 labels × 10 rounds is about 60 000), and a bound on the time an automaton near the server's
// state limit can take there. Beyond it, each live state that does not accept is a class of its own.
inline constexpr uint64_t kMaxCostClassWork = uint64_t{1} << 26;

// `next(q, mask)` must be defined for every q < num_states and every mask in `label_masks`. InvalidArgument
// naming the state and mask for a transition outside [0, num_states).
absl::StatusOr<AutomatonTable> MakeAutomatonTable(uint32_t num_states, uint32_t initial,
                                                  std::span<const uint8_t> accepting,
                                                  std::span<const uint64_t> label_masks,
                                                  const std::function<uint32_t(uint32_t, uint64_t)>& next,
                                                  uint64_t max_refinement_work = kMaxCostClassWork);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_AUTOMATON_TABLE_H_
