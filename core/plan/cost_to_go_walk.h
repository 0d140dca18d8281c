// A plan without a search where h_LTL is exact: from the start, step to the occupancy-level successor that
// minimises edge cost + h, until an accepting state. The walk's cost is a real path's; when it equals h(start)
// (within the search's proof margin), h being a lower bound proves the path optimal. That holds wherever every
// state on the way has an exact per-state cost-to-go table (LtlHeuristic's H_q over an acyclic automaton);
// elsewhere the walk gives up after its first step off the gradient and the caller searches instead.
#ifndef SGPLAN_CORE_PLAN_COST_TO_GO_WALK_H_
#define SGPLAN_CORE_PLAN_COST_TO_GO_WALK_H_

#include <optional>

#include "core/common/interrupt.h"
#include "core/plan/product_domain.h"
#include "core/search/search_domain.h"
#include "core/search/search_outcome.h"

namespace sgplan::plan {

// The proven-optimal path from `start` (bound 1, one iteration), or nullopt when the heuristic is not exact along
// the way, the path would take more than `max_steps` (0 = no limit) or `stop` (may be null) fired.
std::optional<search::SearchSolution> WalkCostToGo(ProductDomain& domain, search::Heuristic& heuristic,
                                                   search::StateId start, uint64_t max_steps = 0,
                                                   const common::Interrupt* stop = nullptr);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_COST_TO_GO_WALK_H_
