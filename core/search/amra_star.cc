#include "core/search/amra_star.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::search {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
// Clock reads are amortised over this many expansions; one expansion costs microseconds, so the flags are
// polled well within a millisecond.
constexpr uint32_t kPollEvery = 16;

double Decay(double w, double factor) {
  const double next = w * factor;
  return next < 1.0 + 1e-9 ? 1.0 : next;
}

}  // namespace

absl::string_view SearchStatusName(SearchStatus status) {
  switch (status) {
    case SearchStatus::kOptimal:
      return "OPTIMAL";
    case SearchStatus::kTimeLimit:
      return "TIME_LIMIT";
    case SearchStatus::kCancelled:
      return "CANCELLED";
    case SearchStatus::kInfeasible:
      return "INFEASIBLE";
  }
  return "UNKNOWN";
}

AmraStar::AmraStar(SearchDomain& domain, SearchOptions options) : domain_(domain), options_(std::move(options)) {}

uint32_t AmraStar::SlotOf(StateId state) {
  uint32_t& entry = t_.slot_of[state];
  if (entry != 0) return entry - 1;
  const uint32_t slot = static_cast<uint32_t>(t_.slots.size());
  t_.slots.push_back(SearchSlot{kInf, state, kNone, 0, 0, 0});
  t_.h_cache.resize(t_.h_cache.size() + heuristics_.size(), std::numeric_limits<double>::quiet_NaN());
  entry = slot + 1;
  return slot;
}

double AmraStar::Key(uint32_t slot, int queue) {
  const double f = t_.slots[slot].g + w1_ * H(slot, queue);
  if (f == kInf) return f;
  double k = std::floor(f / kProofQuantum) * kProofQuantum;
  while (k > f) k = std::nextafter(k, -kInf);
  return k;
}

double AmraStar::H(uint32_t slot, int queue) {
  const size_t k = static_cast<size_t>(queue_heuristic_[queue]);
  double& h = t_.h_cache[static_cast<size_t>(slot) * heuristics_.size() + k];
  if (std::isnan(h)) h = heuristics_[k]->Value(t_.slots[slot].state);
  return h;
}

// Puts a state with a new g-value into every queue that may expand it, or into INCONS where it is closed.
void AmraStar::Enqueue(uint32_t slot) {
  if (H(slot, 0) == kInf) return;  // the consistent heuristic proves no goal is reachable from here
  bool incons = false;
  if (t_.slots[slot].closed & 1u) {
    incons = true;
  } else {
    t_.open[0].Push(slot, Key(slot, 0), H(slot, 0));
  }
  const int queues = anchor_only_ ? 1 : num_queues_;
  for (int q = 1; q < queues; ++q) {
    const int level = queue_level_[q];
    if (level != 0 && !domain_.InLevel(level, t_.slots[slot].state)) continue;
    if (t_.slots[slot].closed & (2u << level)) {
      incons = true;
      continue;
    }
    const double key = Key(slot, q);
    if (key < kInf) t_.open[q].Push(slot, key, H(slot, q));
  }
  if (incons && !t_.slots[slot].incons) {
    t_.slots[slot].incons = 1;
    t_.incons.push_back(slot);
  }
}

void AmraStar::Expand(uint32_t slot, int queue) {
  const int level = queue_level_[queue];
  // The anchor's actions are the level-0 actions, so an anchor expansion also closes the state at level 0.
  t_.slots[slot].closed |= static_cast<uint8_t>(queue == 0 ? (1u | 2u) : (2u << level));
  if (queue == 0) t_.open[0].Remove(slot);
  for (int q = 1; q < num_queues_; ++q) {
    if (queue_level_[q] == level) t_.open[q].Remove(slot);
  }
  ++expansions_;
  ++queue_expansions_[queue];

  successors_.clear();
  domain_.Successors(level, t_.slots[slot].state, &successors_);
  const double g = t_.slots[slot].g;
  for (const Successor& s : successors_) {
    ++generated_;
    const double ng = g + s.cost;
    const uint32_t t = SlotOf(s.state);
    if (!(ng < t_.slots[t].g)) continue;
    t_.slots[t].g = ng;
    t_.slots[t].parent = slot;
    t_.slots[t].action = s.action;
    if (domain_.IsGoal(s.state)) {
      // The mission ends at its first accepting state: goals are recorded, never expanded.
      if (ng < best_cost_) {
        best_cost_ = ng;
        best_slot_ = t;
      }
      continue;
    }
    Enqueue(t);
  }
}

bool AmraStar::OutOfTime() {
  if (++poll_counter_ < kPollEvery) return false;
  poll_counter_ = 0;
  // Limits before the flag: a search that reached its deadline stops with TIME_LIMIT even when the cancellation
  // the same deadline causes elsewhere (a client's call) has already arrived (the Interrupt reads its deadline
  // first).
  if (options_.max_expansions != 0 && expansions_ >= options_.max_expansions) return true;
  if (stop_ == nullptr || !stop_->Stopped()) return false;
  stop_cancel_ = !stop_->StoppedByDeadline();
  return true;
}

AmraStar::Step AmraStar::ImprovePath() {
  while (true) {
    if (OutOfTime()) return stop_cancel_ ? Step::kCancelled : Step::kTimeLimit;
    const double anchor_min = t_.open[0].MinKey();
    if (anchor_min == kInf) return best_cost_ < kInf ? Step::kFound : Step::kExhausted;
    if (num_queues_ > 1 && !anchor_only_) {
      const size_t q = next_queue_;
      next_queue_ = next_queue_ + 1 < static_cast<size_t>(num_queues_) ? next_queue_ + 1 : 1;
      const double queue_min = t_.open[q].MinKey();
      if (queue_min <= w2_ * anchor_min) {
        if (best_cost_ <= queue_min) return Step::kFound;
        Expand(t_.open[q].Top(), static_cast<int>(q));
        continue;
      }
    }
    if (ProvenOptimal(best_cost_, anchor_min)) return Step::kFound;
    Expand(t_.open[0].Top(), 0);
  }
}

// min over OPEN_0 and INCONS of g + h: a lower bound on the optimum for a consistent anchor heuristic (ARA*).
double AmraStar::LowerBound() {
  double lb = kInf;
  auto visit = [&](uint32_t slot) {
    const double f = t_.slots[slot].g + H(slot, 0);
    if (f < lb) lb = f;
  };
  t_.open[0].ForEach(visit);
  for (uint32_t slot : t_.incons) visit(slot);
  return lb;
}

void AmraStar::StartIteration() {
  for (SearchSlot& s : t_.slots) s.closed = 0;
  // At w1 = w2 = 1 the anchor alone proves the optimum (ARA*'s last iteration); the inadmissible queues could only
  // spend expansions on states the anchor has to expand anyway, so they are dropped.
  anchor_only_ = w1_ == 1.0 && w2_ == 1.0;
  for (int q = 0; q < num_queues_; ++q) {
    if (q > 0 && anchor_only_) {
      t_.open[q] = IntrusiveHeap();
      continue;
    }
    t_.open[q].RekeyWithTie([&](uint32_t slot) { return std::pair<double, double>(Key(slot, q), H(slot, q)); });
  }
  std::vector<uint32_t> incons;
  incons.swap(t_.incons);
  for (uint32_t slot : incons) {
    t_.slots[slot].incons = 0;
    Enqueue(slot);
  }
}

SearchStats AmraStar::Stats() const {
  SearchStats st;
  st.expansions = expansions_;
  st.queue_expansions = queue_expansions_;
  st.generated = generated_;
  st.states_stored = t_.slots.size();
  st.iterations = iteration_;
  st.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  st.memory_bytes = t_.MemoryBytes();
  return st;
}

SearchSolution AmraStar::MakeSolution(double bound) {
  SearchSolution sol;
  sol.cost = best_cost_;
  sol.bound = bound;
  sol.iteration = iteration_;
  sol.w1 = w1_;
  sol.w2 = w2_;
  for (uint32_t s = best_slot_; s != kNone; s = t_.slots[s].parent) {
    sol.states.push_back(t_.slots[s].state);
    sol.actions.push_back(t_.slots[s].parent == kNone ? 0 : t_.slots[s].action);
  }
  std::reverse(sol.states.begin(), sol.states.end());
  std::reverse(sol.actions.begin(), sol.actions.end());
  // Parents may have improved since the goal got its g-value: the path they spell is then cheaper than g(goal).
  // Its exact cost is what is reported, and it is an upper bound on the optimum like any real path.
  double cost = 0.0;
  for (size_t i = 1; i < sol.states.size(); ++i)
    cost += domain_.ActionCost(sol.states[i - 1], sol.actions[i], sol.states[i]);
  sol.cost = cost;
  if (cost < best_cost_) best_cost_ = cost;
  sol.stats = Stats();
  return sol;
}

// A new report: the current best path, or — when re-spelling it from the parents gives no cheaper path than the
// one reported last (the same solution, a rounding apart) — that last path again with the new bound, so reported
// costs never increase.
SearchSolution AmraStar::Report(double bound, const SearchSolution* previous) {
  SearchSolution sol = MakeSolution(bound);
  if (previous == nullptr || sol.cost < previous->cost) return sol;
  SearchSolution again = *previous;
  again.bound = bound;
  again.iteration = sol.iteration;
  again.w1 = sol.w1;
  again.w2 = sol.w2;
  again.stats = sol.stats;
  return again;
}

// The domain's levels and size, the options and the start; records the domain's size in the tables.
absl::Status AmraStar::CheckRun(StateId start) {
  const int num_levels = domain_.NumLevels();
  if (num_levels < 1 || num_levels > 7) {
    return absl::InvalidArgumentError(absl::StrCat("domain has ", num_levels, " levels; 1 to 7 are supported"));
  }
  SGPLAN_RETURN_IF_ERROR(options_.Validate(num_levels));
  t_.num_states = domain_.NumStates();
  if (t_.num_states >= kNone) {
    return absl::InvalidArgumentError(absl::StrCat("domain has ", t_.num_states, " states; at most 2^32 - 2"));
  }
  if (start >= t_.num_states) {
    return absl::InvalidArgumentError(absl::StrCat("start state ", start, " outside [0, ", t_.num_states, ")"));
  }
  return absl::OkStatus();
}

// A fresh search: the state table, the queues with their distinct heuristics, the first weights.
absl::Status AmraStar::ResetForRun(const common::Interrupt* stop) {
  start_time_ = std::chrono::steady_clock::now();
  stop_ = stop;
  stop_cancel_ = false;
  t_.slot_of = ZeroedTable<uint32_t>(t_.num_states);
  if (!t_.slot_of.ok()) return absl::ResourceExhaustedError("cannot allocate the state table");

  num_queues_ = 1 + static_cast<int>(options_.queues.size());
  heuristics_ = {options_.anchor_heuristic};
  queue_level_ = {0};
  queue_heuristic_ = {0};
  for (const QueueSpec& q : options_.queues) {
    queue_level_.push_back(q.level);
    auto it = std::find(heuristics_.begin(), heuristics_.end(), q.heuristic);
    queue_heuristic_.push_back(static_cast<int>(it - heuristics_.begin()));
    if (it == heuristics_.end()) heuristics_.push_back(q.heuristic);
  }
  t_.open.assign(num_queues_, IntrusiveHeap());
  t_.slots.reserve(std::min<uint64_t>(t_.num_states, uint64_t{1} << 16));
  t_.h_cache.reserve(t_.slots.capacity() * heuristics_.size());
  queue_expansions_.assign(num_queues_, 0);
  w1_ = options_.w1;
  w2_ = options_.w2;
  anchor_only_ = w1_ == 1.0 && w2_ == 1.0;
  best_cost_ = kInf;
  iteration_ = 0;
  return absl::OkStatus();
}

absl::StatusOr<SearchResult> AmraStar::Run(StateId start, const SolutionCallback& on_solution,
                                           const common::Interrupt* stop) {
  SGPLAN_RETURN_IF_ERROR(CheckRun(start));
  SGPLAN_RETURN_IF_ERROR(ResetForRun(stop));

  SearchResult result;
  const uint32_t s0 = SlotOf(start);
  t_.slots[s0].g = 0.0;
  if (domain_.IsGoal(start)) {
    best_cost_ = 0.0;
    best_slot_ = s0;
    result.status = SearchStatus::kOptimal;
    result.has_solution = true;
    result.best = MakeSolution(1.0);
    if (on_solution) on_solution(result.best);
    result.stats = Stats();
    return result;
  }
  Enqueue(s0);
  RunIterations(on_solution, &result);
  result.stats = Stats();
  return result;
}

// The anytime loop: one ImprovePath() per iteration, a report on each better path or bound, weights decaying
// until the optimum is proven, the queues run dry or the search is stopped.
void AmraStar::RunIterations(const SolutionCallback& on_solution, SearchResult* result) {
  double reported_cost = kInf;
  double reported_bound = kInf;
  while (true) {
    ++iteration_;
    const Step step = ImprovePath();
    if (step == Step::kTimeLimit || step == Step::kCancelled) {
      result->status = step == Step::kCancelled ? SearchStatus::kCancelled : SearchStatus::kTimeLimit;
      // A solution found inside the interrupted iteration has no proven bound of its own beyond the last one.
      if (best_cost_ < reported_cost) {
        const double lb = LowerBound();
        const double bound = lb > 0.0 && lb < kInf ? best_cost_ / lb : kInf;
        result->best = Report(std::max(1.0, bound), result->has_solution ? &result->best : nullptr);
        result->has_solution = true;
        if (on_solution) on_solution(result->best);
      }
      return;
    }
    if (step == Step::kExhausted) {
      result->status = SearchStatus::kInfeasible;
      return;
    }
    const double bound = FoundBound();
    if (best_cost_ < reported_cost || (bound == 1.0 && reported_bound > 1.0)) {
      result->best = Report(bound, result->has_solution ? &result->best : nullptr);
      result->has_solution = true;
      reported_cost = best_cost_;
      reported_bound = bound;
      if (on_solution) on_solution(result->best);
    }
    if (bound == 1.0) {
      result->status = SearchStatus::kOptimal;
      return;
    }
    w1_ = Decay(w1_, options_.w1_decay);
    w2_ = Decay(w2_, options_.w2_decay);
    StartIteration();
  }
}

// kFound: cost <= w1 * w2 * optimum, and cost / min(g + h over OPEN_0 and INCONS) proves a bound too.
double AmraStar::FoundBound() {
  const double lb = LowerBound();
  double bound = w1_ * w2_;
  if (lb == kInf || ProvenOptimal(best_cost_, lb)) {
    bound = 1.0;
  } else if (lb > 0.0) {
    bound = std::min(bound, best_cost_ / lb);
  }
  return std::max(1.0, bound);
}

}  // namespace sgplan::search
