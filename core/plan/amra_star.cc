#include "core/plan/amra_star.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace sgplan::plan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
// Clock reads are amortised over this many expansions; one expansion costs microseconds, so the flags are
// polled well within a millisecond.
constexpr uint32_t kPollEvery = 16;
constexpr double kKeyQuantum = 1e-9;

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
  uint32_t& entry = slot_of_[state];
  if (entry != 0) return entry - 1;
  const uint32_t slot = static_cast<uint32_t>(slots_.size());
  slots_.push_back(Slot{kInf, state, kNone, 0, 0, 0});
  h_cache_.resize(h_cache_.size() + heuristics_.size(), std::numeric_limits<double>::quiet_NaN());
  entry = slot + 1;
  return slot;
}

double AmraStar::Key(uint32_t slot, int queue) {
  const double f = slots_[slot].g + w1_ * H(slot, queue);
  if (f == kInf) return f;
  double k = std::floor(f / kKeyQuantum) * kKeyQuantum;
  while (k > f) k = std::nextafter(k, -kInf);
  return k;
}

double AmraStar::H(uint32_t slot, int queue) {
  const size_t k = static_cast<size_t>(queue_heuristic_[queue]);
  double& h = h_cache_[static_cast<size_t>(slot) * heuristics_.size() + k];
  if (std::isnan(h)) h = heuristics_[k]->Value(slots_[slot].state);
  return h;
}

// Puts a state with a new g-value into every queue that may expand it, or into INCONS where it is closed.
void AmraStar::Enqueue(uint32_t slot) {
  if (H(slot, 0) == kInf) return;  // the consistent heuristic proves no goal is reachable from here
  bool incons = false;
  if (slots_[slot].closed & 1u) {
    incons = true;
  } else {
    open_[0].Push(slot, Key(slot, 0), H(slot, 0));
  }
  const int queues = anchor_only_ ? 1 : num_queues_;
  for (int q = 1; q < queues; ++q) {
    const int level = queue_level_[q];
    if (level != 0 && !domain_.InLevel(level, slots_[slot].state)) continue;
    if (slots_[slot].closed & (2u << level)) {
      incons = true;
      continue;
    }
    const double key = Key(slot, q);
    if (key < kInf) open_[q].Push(slot, key, H(slot, q));
  }
  if (incons && !slots_[slot].incons) {
    slots_[slot].incons = 1;
    incons_.push_back(slot);
  }
}

void AmraStar::Expand(uint32_t slot, int queue) {
  const int level = queue_level_[queue];
  // The anchor's actions are the level-0 actions, so an anchor expansion also closes the state at level 0.
  slots_[slot].closed |= static_cast<uint8_t>(queue == 0 ? (1u | 2u) : (2u << level));
  if (queue == 0) open_[0].Remove(slot);
  for (int q = 1; q < num_queues_; ++q) {
    if (queue_level_[q] == level) open_[q].Remove(slot);
  }
  ++expansions_;
  ++queue_expansions_[queue];

  successors_.clear();
  domain_.Successors(level, slots_[slot].state, &successors_);
  const double g = slots_[slot].g;
  for (const Successor& s : successors_) {
    ++generated_;
    const double ng = g + s.cost;
    const uint32_t t = SlotOf(s.state);
    if (!(ng < slots_[t].g)) continue;
    slots_[t].g = ng;
    slots_[t].parent = slot;
    slots_[t].action = s.action;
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
  if (options_.cancel != nullptr && options_.cancel->load(std::memory_order_relaxed)) {
    stop_cancel_ = true;
    return true;
  }
  if (options_.max_expansions != 0 && expansions_ >= options_.max_expansions) {
    stop_time_ = true;
    return true;
  }
  if (options_.time_limit_s > 0.0) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
    if (elapsed >= options_.time_limit_s) {
      stop_time_ = true;
      return true;
    }
  }
  return false;
}

AmraStar::Step AmraStar::ImprovePath() {
  while (true) {
    if (OutOfTime()) return stop_cancel_ ? Step::kCancelled : Step::kTimeLimit;
    const double anchor_min = open_[0].MinKey();
    if (anchor_min == kInf) return best_cost_ < kInf ? Step::kFound : Step::kExhausted;
    if (num_queues_ > 1 && !anchor_only_) {
      const size_t q = next_queue_;
      next_queue_ = next_queue_ + 1 < static_cast<size_t>(num_queues_) ? next_queue_ + 1 : 1;
      const double queue_min = open_[q].MinKey();
      if (queue_min <= w2_ * anchor_min) {
        if (best_cost_ <= queue_min) return Step::kFound;
        Expand(open_[q].Top(), static_cast<int>(q));
        continue;
      }
    }
    if (best_cost_ <= anchor_min) return Step::kFound;
    Expand(open_[0].Top(), 0);
  }
}

// min over OPEN_0 and INCONS of g + h: a lower bound on the optimum for a consistent anchor heuristic (ARA*).
double AmraStar::LowerBound() {
  double lb = kInf;
  auto visit = [&](uint32_t slot) {
    const double f = slots_[slot].g + H(slot, 0);
    if (f < lb) lb = f;
  };
  open_[0].ForEach(visit);
  for (uint32_t slot : incons_) visit(slot);
  return lb;
}

void AmraStar::StartIteration() {
  for (Slot& s : slots_) s.closed = 0;
  // At w1 = w2 = 1 the anchor alone proves the optimum (ARA*'s last iteration); the inadmissible queues could only
  // spend expansions on states the anchor has to expand anyway, so they are dropped.
  anchor_only_ = w1_ == 1.0 && w2_ == 1.0;
  for (int q = 0; q < num_queues_; ++q) {
    if (q > 0 && anchor_only_) {
      open_[q] = IntrusiveHeap();
      continue;
    }
    open_[q].RekeyWithTie([&](uint32_t slot) { return std::pair<double, double>(Key(slot, q), H(slot, q)); });
  }
  std::vector<uint32_t> incons;
  incons.swap(incons_);
  for (uint32_t slot : incons) {
    slots_[slot].incons = 0;
    Enqueue(slot);
  }
}

SearchStats AmraStar::Stats() const {
  SearchStats st;
  st.expansions = expansions_;
  st.queue_expansions = queue_expansions_;
  st.generated = generated_;
  st.states_stored = slots_.size();
  st.iterations = iteration_;
  st.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  st.memory_bytes =
      slots_.capacity() * sizeof(Slot) + h_cache_.capacity() * sizeof(double) + incons_.capacity() * sizeof(uint32_t);
  // The state table is mapped lazily: only touched pages cost memory; count them as at most one page per slot.
  st.memory_bytes += std::min<uint64_t>(num_states_ * sizeof(uint32_t), slots_.size() * uint64_t{4096});
  for (const IntrusiveHeap& h : open_) st.memory_bytes += h.MemoryBytes();
  return st;
}

SearchSolution AmraStar::MakeSolution(double bound) {
  SearchSolution sol;
  sol.cost = best_cost_;
  sol.bound = bound;
  sol.iteration = iteration_;
  sol.w1 = w1_;
  sol.w2 = w2_;
  for (uint32_t s = best_slot_; s != kNone; s = slots_[s].parent) {
    sol.states.push_back(slots_[s].state);
    sol.actions.push_back(slots_[s].parent == kNone ? 0 : slots_[s].action);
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

absl::StatusOr<SearchResult> AmraStar::Run(StateId start, const SolutionCallback& on_solution) {
  const int num_levels = domain_.NumLevels();
  if (num_levels < 1 || num_levels > 7) {
    return absl::InvalidArgumentError(absl::StrCat("domain has ", num_levels, " levels; 1 to 7 are supported"));
  }
  if (absl::Status st = options_.Validate(num_levels); !st.ok()) return st;
  num_states_ = domain_.NumStates();
  if (num_states_ >= kNone) {
    return absl::InvalidArgumentError(absl::StrCat("domain has ", num_states_, " states; at most 2^32 - 2"));
  }
  if (start >= num_states_) {
    return absl::InvalidArgumentError(absl::StrCat("start state ", start, " outside [0, ", num_states_, ")"));
  }
  start_time_ = std::chrono::steady_clock::now();
  slot_of_ = ZeroedTable<uint32_t>(num_states_);
  if (!slot_of_.ok()) return absl::ResourceExhaustedError("cannot allocate the state table");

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
  open_.assign(num_queues_, IntrusiveHeap());
  slots_.reserve(std::min<uint64_t>(num_states_, uint64_t{1} << 16));
  h_cache_.reserve(slots_.capacity() * heuristics_.size());
  queue_expansions_.assign(num_queues_, 0);
  w1_ = options_.w1;
  w2_ = options_.w2;
  anchor_only_ = w1_ == 1.0 && w2_ == 1.0;
  best_cost_ = kInf;
  iteration_ = 0;

  SearchResult result;
  const uint32_t s0 = SlotOf(start);
  slots_[s0].g = 0.0;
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

  double reported_cost = kInf;
  double reported_bound = kInf;
  while (true) {
    ++iteration_;
    const Step step = ImprovePath();
    if (step == Step::kTimeLimit || step == Step::kCancelled) {
      result.status = step == Step::kCancelled ? SearchStatus::kCancelled : SearchStatus::kTimeLimit;
      // A solution found inside the interrupted iteration has no proven bound of its own beyond the last one.
      if (best_cost_ < reported_cost) {
        const double lb = LowerBound();
        const double bound = lb > 0.0 && lb < kInf ? best_cost_ / lb : kInf;
        result.best = Report(std::max(1.0, bound), result.has_solution ? &result.best : nullptr);
        result.has_solution = true;
        if (on_solution) on_solution(result.best);
      }
      break;
    }
    if (step == Step::kExhausted) {
      result.status = SearchStatus::kInfeasible;
      break;
    }
    // kFound: cost <= w1 * w2 * optimum, and cost / min(g + h over OPEN_0 and INCONS) proves a bound too.
    const double lb = LowerBound();
    double bound = w1_ * w2_;
    if (lb == kInf || best_cost_ <= lb * (1.0 + 1e-12)) {
      bound = 1.0;
    } else if (lb > 0.0) {
      bound = std::min(bound, best_cost_ / lb);
    }
    bound = std::max(1.0, bound);
    if (best_cost_ < reported_cost || (bound == 1.0 && reported_bound > 1.0)) {
      result.best = Report(bound, result.has_solution ? &result.best : nullptr);
      result.has_solution = true;
      reported_cost = best_cost_;
      reported_bound = bound;
      if (on_solution) on_solution(result.best);
    }
    if (bound == 1.0) {
      result.status = SearchStatus::kOptimal;
      break;
    }
    w1_ = Decay(w1_, options_.w1_decay);
    w2_ = Decay(w2_, options_.w2_decay);
    StartIteration();
  }
  result.stats = Stats();
  return result;
}

}  // namespace sgplan::plan
