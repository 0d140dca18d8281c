#include "server/mission_walks.h"

#include "absl/strings/str_cat.h"
#include "core/common/status_context.h"
#include "core/common/status_macros.h"
#include "core/plan/mission_progress.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

absl::Status ApplyAutomatonState(uint32_t q, PlanTarget* target) {
  const MissionEntry& mission = *target->mission;
  constexpr absl::string_view kField = "PlanRequest.progress.automaton_state";
  if (q >= mission.dfa.num_states()) {
    return absl::InvalidArgumentError(absl::StrCat(kField, " = ", q, " is not a state of mission '", mission.mission_id,
                                                   "' (its automaton has ", mission.dfa.num_states(), ")"));
  }
  if (mission.dfa.is_sink(q)) {
    return absl::FailedPreconditionError(absl::StrCat(
        kField, " = ", q, ": the mission is already violated there (no path from that state satisfies it)"));
  }
  target->state = q;
  return absl::OkStatus();
}

absl::Status ApplyTravelled(const v1::TravelledPath& travelled, bool start_given, PlanTarget* target) {
  constexpr absl::string_view kField = "PlanRequest.progress.travelled.nodes";
  // A walk of the scene as loaded: the robot may have passed a door that an update closed since.
  const scene::SceneGraph& graph = *target->scene->loaded;
  const MissionEntry& mission = *target->mission;
  SGPLAN_ASSIGN_OR_RETURN(std::vector<uint32_t> nodes,
                          CheckedNodes(travelled.nodes(), graph, kField, /*allow_empty=*/false));
  if (start_given && nodes.back() != target->from) {
    return absl::InvalidArgumentError(absl::StrCat("PlanRequest.start is node ", target->from, ", not ", kField,
                                                   "'s last node ", nodes.back(), " (or leave the start unset)"));
  }
  const absl::StatusOr<plan::TravelledReplay> replay = plan::ReplayTravelled(
      ValidatorInputsFor(graph, mission), [&mission](uint32_t q) { return mission.dfa.is_sink(q); },
      mission.propositions, nodes);
  if (!replay.ok()) return common::WithContext(kField, replay.status());
  target->from = nodes.back();
  target->state = replay->state;
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::vector<uint32_t>> CheckedNodes(const google::protobuf::RepeatedField<uint64_t>& nodes,
                                                   const scene::SceneGraph& graph, absl::string_view field,
                                                   bool allow_empty) {
  if (nodes.empty() && !allow_empty) return absl::InvalidArgumentError(absl::StrCat(field, " is empty"));
  if (static_cast<size_t>(nodes.size()) > kMaxPathNodes) {
    return absl::InvalidArgumentError(absl::StrCat(field, " has ", nodes.size(), " nodes, over ", kMaxPathNodes));
  }
  std::vector<uint32_t> out;
  out.reserve(nodes.size());
  for (int i = 0; i < nodes.size(); ++i) {
    if (nodes[i] >= graph.num_nodes()) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, "[", i, "] = ", nodes[i], " is not a node (the scene has ", graph.num_nodes(), ")"));
    }
    out.push_back(static_cast<uint32_t>(nodes[i]));
  }
  return out;
}

plan::ValidatorInputs ValidatorInputsFor(const scene::SceneGraph& graph, const MissionEntry& mission) {
  plan::ValidatorInputs inputs;
  inputs.edge_offsets = graph.edge_offsets();
  inputs.edge_targets = graph.edge_targets();
  inputs.edge_costs = graph.edge_costs();
  inputs.node_mask = [&mission](uint32_t n) { return mission.labeling.MaskOf(n); };
  inputs.next = [&mission](uint32_t q, uint64_t mask) { return mission.dfa.Next(q, mask); };
  inputs.accepting = [&mission](uint32_t q) { return mission.dfa.is_accepting(q); };
  inputs.initial = mission.dfa.initial_state();
  return inputs;
}

absl::Status ApplyMissionProgress(const v1::PlanRequest& request, bool start_given, PlanTarget* target) {
  if (!request.has_progress()) return absl::OkStatus();
  switch (request.progress().progress_case()) {
    case v1::MissionProgress::kAutomatonState:
      return ApplyAutomatonState(request.progress().automaton_state(), target);
    case v1::MissionProgress::kTravelled:
      return ApplyTravelled(request.progress().travelled(), start_given, target);
    default:
      return absl::InvalidArgumentError(
          "PlanRequest.progress: set automaton_state or travelled (or leave progress unset)");
  }
}

}  // namespace sgplan::server
