// The remaining mission of each automaton state (paper §IV-D): the cheapest sequence of letters that drives the
// automaton from that state to acceptance (Dijkstra over the automaton), rendered as text such as
// "enter room_13, then reach object_43" for guidance prompts and for users.
#ifndef SGPLAN_CORE_LTL_REMAINING_MISSION_H_
#define SGPLAN_CORE_LTL_REMAINING_MISSION_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/ltl/dfa.h"

namespace sgplan::ltl {

inline constexpr uint32_t kNoLetter = std::numeric_limits<uint32_t>::max();

// Cost of reading letter `to` right after letter `from` (kNoLetter for the first letter read from the state);
// letters index the `letters` list given to ComputeRemainingMissions. Must be >= 0. E.g. the planner's
// label-to-label lower bounds; the default is 1 per letter.
using LetterStepCost = std::function<double(uint32_t from, uint32_t to)>;

struct RemainingMission {
  bool reachable = false;  // false for sinks: no word reaches acceptance
  double cost = std::numeric_limits<double>::infinity();
  std::vector<uint32_t> letters;  // indices into the letters list; empty when the state is accepting already
  std::vector<uint64_t> masks;    // the same letters as masks
  std::string text;               // "enter room_13, then reach object_43"; "done" when accepting; "impossible"
};

// One entry per state of `dfa`. `letters` are the masks that can occur (non-empty); cost nullptr = 1 per letter.
// Errors on an empty letter list or a negative cost; `stop` (may be null) is polled through the search: its
// CancelledError / DeadlineExceededError once it fires.
absl::StatusOr<std::vector<RemainingMission>> ComputeRemainingMissions(const Dfa& dfa,
                                                                       absl::Span<const uint64_t> letters,
                                                                       const LetterStepCost& cost = nullptr,
                                                                       const common::Interrupt* stop = nullptr);

// "enter room_13" / "reach object_43 and enter room_2" / "move on" (no proposition true) for one mask.
std::string DescribeLetter(const std::vector<std::string>& propositions, uint64_t mask);
// Letters joined by ", then ".
std::string DescribeWord(const std::vector<std::string>& propositions, absl::Span<const uint64_t> masks);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_REMAINING_MISSION_H_
