// AMRA* (Saxena, Kusnur, Likhachev, ICRA 2022): anytime, multi-resolution, multi-heuristic A*. One anchor queue
// ordered by a consistent heuristic over the level-0 actions, any number of inadmissible queues each at a level
// with its own heuristic, a w1/w2 schedule decaying to 1 and reuse of all search effort across iterations
// (g-values kept; OPEN and INCONS re-keyed). State data is flat and index-addressed: a lazily touched table
// state id -> slot, per-slot records and intrusive heaps (SearchTables); no per-state allocation.
#ifndef SGPLAN_CORE_SEARCH_AMRA_STAR_H_
#define SGPLAN_CORE_SEARCH_AMRA_STAR_H_

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/search/search_domain.h"
#include "core/search/search_options.h"
#include "core/search/search_outcome.h"
#include "core/search/search_tables.h"

namespace sgplan::search {

class AmraStar {
 public:
  // `domain` and the heuristics in `options` must outlive the object.
  AmraStar(SearchDomain& domain, SearchOptions options);

  // Runs the anytime search from `start`; `on_solution` (may be empty) fires on every improved solution and on
  // the proof of optimality. `stop` (may be null; polled at least every millisecond of search work) ends it with
  // TIME_LIMIT at its deadline, CANCELLED at its cancellation, the best path so far kept. InvalidArgument for bad
  // options or a start id outside the domain.
  absl::StatusOr<SearchResult> Run(StateId start, const SolutionCallback& on_solution,
                                   const common::Interrupt* stop = nullptr);

  // After Run(): every state given a g-value, with it (for diagnostics such as "how far did it get").
  template <typename Fn>
  void ForEachStored(Fn fn) const {
    for (const SearchSlot& s : t_.slots) fn(s.state, s.g);
  }
  // After Run(): its tables, to be freed when the caller sees fit (the search holds none afterwards).
  SearchTables TakeTables() { return std::exchange(t_, SearchTables()); }

 private:
  enum class Step { kContinue, kFound, kExhausted, kTimeLimit, kCancelled };

  uint32_t SlotOf(StateId state);  // creates the slot (g = +inf) when missing
  double H(uint32_t slot, int queue);
  // g + w1 h, rounded down to a multiple of kProofQuantum: keys that differ by rounding (or by the heuristic's
  // shrink) tie, and ties go to the smaller h — deeper along a path — instead of spreading over every
  // equal-cost path of a grid. Rounded down, a queue's minimum key stays a lower bound of its g + w1 h.
  double Key(uint32_t slot, int queue);
  void Expand(uint32_t slot, int queue);
  void Enqueue(uint32_t slot);
  Step ImprovePath();
  bool OutOfTime();
  double LowerBound();
  void StartIteration();
  SearchSolution MakeSolution(double bound);
  SearchSolution Report(double bound, const SearchSolution* previous);
  SearchStats Stats() const;
  // Run()'s phases: the checks of its inputs, the reset of the search's state, the iterations into *result, and
  // the bound a found solution proves.
  absl::Status CheckRun(StateId start);
  absl::Status ResetForRun(const common::Interrupt* stop);
  void RunIterations(const SolutionCallback& on_solution, SearchResult* result);
  double FoundBound();

  SearchDomain& domain_;
  SearchOptions options_;
  int num_queues_ = 1;                  // anchor + inadmissible
  std::vector<int> queue_level_;        // per queue
  std::vector<int> queue_heuristic_;    // per queue: index into heuristics_
  std::vector<Heuristic*> heuristics_;  // distinct
  SearchTables t_;
  std::vector<Successor> successors_;
  double w1_ = 1.0, w2_ = 1.0;
  double best_cost_ = 0.0;
  uint32_t best_slot_ = 0;
  uint32_t iteration_ = 0;
  size_t next_queue_ = 1;
  uint32_t poll_counter_ = 0;
  const common::Interrupt* stop_ = nullptr;  // Run()'s
  bool stop_cancel_ = false;
  bool anchor_only_ = false;  // the last iteration (w1 = w2 = 1): anchor expansions only
  std::vector<uint64_t> queue_expansions_;
  uint64_t expansions_ = 0, generated_ = 0;
  std::chrono::steady_clock::time_point start_time_;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_AMRA_STAR_H_
