// Why the start is boxed in, without a search: the moves out of the start's region — the nodes reachable from it
// while the automaton stays in its state — that the mission forbids (they would kill the run), counted per label.
// The account of an infeasible plan that h_LTL's exact cost-to-go proved at the start, where no search ran to
// count the moves it pruned.
#ifndef SGPLAN_CORE_PLAN_FORBIDDEN_EXITS_H_
#define SGPLAN_CORE_PLAN_FORBIDDEN_EXITS_H_

#include <cstdint>
#include <vector>

#include "core/plan/automaton_table.h"
#include "core/plan/product_graph.h"

namespace sgplan::plan {

// Per label id: the moves from the region of (start, q) into a node whose label takes q to a dead state.
std::vector<uint64_t> CountForbiddenExits(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start,
                                          uint32_t q);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_FORBIDDEN_EXITS_H_
