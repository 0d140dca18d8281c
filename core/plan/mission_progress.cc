#include "core/plan/mission_progress.h"

#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sgplan::plan {
namespace {

// "enter(room_3), reach(object_7)" or "none of the mission's propositions".
std::string HoldingAt(uint64_t mask, std::span<const std::string> propositions) {
  std::vector<std::string> holding;
  for (size_t i = 0; i < propositions.size(); ++i) {
    if ((mask >> i) & 1) holding.push_back(propositions[i]);
  }
  return holding.empty() ? "none of the mission's propositions" : absl::StrJoin(holding, ", ");
}

}  // namespace

absl::StatusOr<TravelledReplay> ReplayTravelled(const ValidatorInputs& in,
                                                const std::function<bool(uint32_t)>& violated,
                                                std::span<const std::string> propositions,
                                                std::span<const uint32_t> travelled) {
  if (travelled.empty()) return absl::InvalidArgumentError("the travelled path is empty");
  const size_t num_nodes = in.edge_offsets.size() - 1;
  TravelledReplay replay;
  uint32_t q = in.initial;
  for (size_t i = 0; i < travelled.size(); ++i) {
    const uint32_t node = travelled[i];
    if (node >= num_nodes) {
      return absl::InvalidArgumentError(
          absl::StrCat("[", i, "] = ", node, " is not a node (the scene has ", num_nodes, ")"));
    }
    if (i > 0) {
      const std::optional<double> edge = CheapestEdge(in, travelled[i - 1], node);
      if (!edge.has_value()) {
        return absl::InvalidArgumentError(
            absl::StrCat("[", i - 1, "] -> [", i, "]: no edge from node ", travelled[i - 1], " to ", node));
      }
      replay.cost += *edge;
    }
    const uint64_t mask = in.node_mask(node);
    const uint32_t next = in.next(q, mask);
    if (violated(next)) {
      return absl::FailedPreconditionError(absl::StrCat(
          "[", i, "] (node ", node, ", where ", HoldingAt(mask, propositions),
          " holds) violates the mission: ", i == 0 ? "the mission's start" : absl::StrCat("automaton state ", q),
          " moves to state ", next, ", from which no path satisfies it"));
    }
    q = next;
  }
  replay.state = q;
  return replay;
}

}  // namespace sgplan::plan
