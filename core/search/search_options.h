// Typed, validated-once options of the anytime search (AMRA*): the weight schedule, the queues (one anchor plus
// any number of inadmissible queues, each at a resolution level with a heuristic) and an expansion cap.
#ifndef SGPLAN_CORE_SEARCH_SEARCH_OPTIONS_H_
#define SGPLAN_CORE_SEARCH_SEARCH_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace sgplan::search {

class Heuristic;

// The weight schedule's defaults, shared by SearchOptions and the planner's PlanOptions: 10 -> 2 -> 1, one greedy
// solution, one refinement, then the proof (slower decays re-expand more).
inline constexpr double kDefaultWeight = 10.0;
inline constexpr double kDefaultWeightDecay = 0.2;

// An inadmissible queue: expansions use the level's actions, keys g + w1 * h.
struct QueueSpec {
  int level = 0;
  Heuristic* heuristic = nullptr;
  std::string name;  // for reports, e.g. "room/llm"
};

struct SearchOptions {
  // Weight schedule: start at w1, w2 and multiply by the decay factors after every iteration until both reach 1.
  double w1 = kDefaultWeight;
  double w2 = kDefaultWeight;
  double w1_decay = kDefaultWeightDecay;
  double w2_decay = kDefaultWeightDecay;
  // Consistent heuristic of the anchor queue (level 0 actions); required.
  Heuristic* anchor_heuristic = nullptr;
  std::vector<QueueSpec> queues;
  // 0 = no limit; a hard cap on expansions (all queues), reported as TIME_LIMIT. (The time limit, the caller's
  // deadline and its cancellation are one Interrupt, given to AmraStar::Run.)
  uint64_t max_expansions = 0;

  // InvalidArgument naming the field.
  absl::Status Validate(int num_levels) const;
};

}  // namespace sgplan::search

#endif  // SGPLAN_CORE_SEARCH_SEARCH_OPTIONS_H_
