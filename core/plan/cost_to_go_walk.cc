#include "core/plan/cost_to_go_walk.h"

#include <chrono>
#include <limits>
#include <vector>

namespace sgplan::plan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A shortest path visits a product state at most once; a walk longer than this has left the gradient (zero-cost
// edges can make it circle).
constexpr size_t kMaxSteps = size_t{1} << 26;

// One step down the gradient: the successor minimising cost + h. False at a dead end.
bool BestStep(ProductDomain& domain, search::Heuristic& heuristic, search::StateId state,
              std::vector<search::Successor>& scratch, search::Successor* best, double* best_f) {
  scratch.clear();
  domain.Successors(0, state, &scratch);
  *best_f = kInf;
  for (const search::Successor& s : scratch) {
    const double f = s.cost + (domain.IsGoal(s.state) ? 0.0 : heuristic.Value(s.state));
    if (f < *best_f) {
      *best_f = f;
      *best = s;
    }
  }
  return *best_f < kInf;
}

}  // namespace

std::optional<search::SearchSolution> WalkCostToGo(ProductDomain& domain, search::Heuristic& heuristic,
                                                   search::StateId start, uint64_t max_steps,
                                                   const common::Interrupt* stop) {
  const size_t step_limit = max_steps != 0 && max_steps < kMaxSteps ? max_steps : kMaxSteps;
  const auto t0 = std::chrono::steady_clock::now();
  if (stop != nullptr && stop->Stopped()) return std::nullopt;  // the search reports the stop
  const double h0 = domain.IsGoal(start) ? 0.0 : heuristic.Value(start);
  if (!(h0 < kInf)) return std::nullopt;
  search::SearchSolution sol;
  sol.states.push_back(start);
  sol.actions.push_back(0);
  std::vector<search::Successor> scratch;
  search::StateId state = start;
  double h = h0;
  uint32_t polls = 0;
  while (!domain.IsGoal(state)) {
    if (sol.states.size() > step_limit || (stop != nullptr && stop->Poll(polls))) return std::nullopt;
    search::Successor step{};
    double f = kInf;
    if (!BestStep(domain, heuristic, state, scratch, &step, &f)) return std::nullopt;
    // Off the gradient (h is not exact here): a search does better than a greedy walk.
    if (!search::ProvenOptimal(f, h)) return std::nullopt;
    sol.cost += step.cost;
    sol.states.push_back(step.state);
    sol.actions.push_back(step.action);
    ++sol.stats.expansions;
    sol.stats.generated += scratch.size();
    state = step.state;
    h = f - step.cost;
  }
  // h(start) is a lower bound on the optimum: a real path that costs no more is optimal.
  if (!search::ProvenOptimal(sol.cost, h0)) return std::nullopt;
  sol.bound = 1.0;
  sol.iteration = 1;
  sol.stats.queue_expansions = {sol.stats.expansions};
  sol.stats.iterations = 1;
  sol.stats.states_stored = 0;  // nothing is stored: no search tables
  sol.stats.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sol;
}

}  // namespace sgplan::plan
