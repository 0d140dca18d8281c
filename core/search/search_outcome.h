// What the anytime search reports: each improved solution as it is found (cost, proven suboptimality bound,
// iteration, elapsed time, expansions per queue) and, at the end, how it ended — a status value separate from
// errors, which are absl::Status.
#ifndef SGPLAN_CORE_SEARCH_SEARCH_OUTCOME_H_
#define SGPLAN_CORE_SEARCH_SEARCH_OUTCOME_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/search/search_domain.h"

namespace sgplan::search {

enum class SearchStatus {
  kOptimal,     // the last solution is proven optimal (bound 1; within 1e-9 + 2e-10 of its cost, see amra_star.cc)
  kTimeLimit,   // stopped at the time (or expansion) limit; the last solution, if any, holds its bound
  kCancelled,   // the cancellation flag was raised
  kInfeasible,  // no goal state is reachable
};
absl::string_view SearchStatusName(SearchStatus status);  // "OPTIMAL", "TIME_LIMIT", "CANCELLED", "INFEASIBLE"

struct SearchStats {
  uint64_t expansions = 0;                 // all queues
  std::vector<uint64_t> queue_expansions;  // [0] anchor, [i] SearchOptions::queues[i-1]
  uint64_t generated = 0;                  // successor evaluations
  uint64_t states_stored = 0;              // distinct states given a g-value
  uint32_t iterations = 0;
  double elapsed_s = 0.0;
  size_t memory_bytes = 0;  // search arrays (state table, slots, heaps, heuristic cache)
};

// "Optimal" is proven up to the heuristics' rounding shrink and the search's key quantum: a cost within this
// relative margin plus one quantum of a lower bound on the optimum is the optimum (far below one grid step).
// Without the margin a search with an exact heuristic would expand every state on every equally short path
// before it could stop, their keys sitting a rounding below the optimum.
inline constexpr double kProofQuantum = 1e-9;
inline constexpr double kProofMargin = 2e-10;
inline bool ProvenOptimal(double cost, double lower_bound) {
  return cost < std::numeric_limits<double>::infinity() && cost <= lower_bound + kProofQuantum + kProofMargin * cost;
}

struct SearchSolution {
  double cost = 0.0;
  double bound = 0.0;  // proven: cost <= bound * optimum
  uint32_t iteration = 0;
  double w1 = 1.0, w2 = 1.0;
  std::vector<StateId> states;    // start ... goal
  std::vector<uint32_t> actions;  // actions[i] led into states[i]; actions[0] is unused (0)
  SearchStats stats;              // at the moment of the report
};

using SolutionCallback = std::function<void(const SearchSolution&)>;

struct SearchResult {
  SearchStatus status = SearchStatus::kInfeasible;
  bool has_solution = false;
  SearchSolution best;  // valid when has_solution
  SearchStats stats;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_SEARCH_OUTCOME_H_
