// A mission part-way done: the nodes a robot has driven since the mission started, replayed through the scene's
// edges and the mission's own automaton, give the automaton state it is in now, from which the rest of the
// mission is planned (MissionPlanner::PlanFrom). A path that already violates the mission is refused, naming the
// step that broke it and what held there.
#ifndef SGPLAN_CORE_PLAN_MISSION_PROGRESS_H_
#define SGPLAN_CORE_PLAN_MISSION_PROGRESS_H_

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "absl/status/statusor.h"
#include "core/plan/path_validator.h"

namespace sgplan::plan {

struct TravelledReplay {
  uint32_t state = 0;  // the automaton state at the last node, its label read
  double cost = 0.0;   // of the travelled edges (the cheapest between each pair)
};

// `violated(q)`: no word leads from q to acceptance. `propositions` name the bits of a label mask.
// InvalidArgument when `travelled` is empty, names a node outside the graph or a step without an edge (naming the
// index); FailedPrecondition when a step moves the automaton into a violated state.
absl::StatusOr<TravelledReplay> ReplayTravelled(const ValidatorInputs& in,
                                                const std::function<bool(uint32_t)>& violated,
                                                std::span<const std::string> propositions,
                                                std::span<const uint32_t> travelled);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_MISSION_PROGRESS_H_
