// Paths a client sends against a loaded scene and mission: the node ids checked against the scene, the path
// validator's inputs built from the scene's edges and the mission's own automaton (ValidatePath), and a Plan
// request's mission progress (PlanRequest.progress) turned into the automaton state its plan continues from.
#ifndef SGPLAN_SERVER_MISSION_WALKS_H_
#define SGPLAN_SERVER_MISSION_WALKS_H_

#include <cstdint>
#include <vector>

#include <google/protobuf/repeated_field.h>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/plan/path_validator.h"
#include "core/scene/scene_graph.h"
#include "server/mission_store.h"
#include "server/plan_call.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// At most this many nodes in one path of a request.
inline constexpr size_t kMaxPathNodes = 10'000'000;

// The ids as node indices; InvalidArgument naming `field`[i] for an id that is not a node (or for an empty list
// unless `allow_empty`, or one over kMaxPathNodes).
absl::StatusOr<std::vector<uint32_t>> CheckedNodes(const google::protobuf::RepeatedField<uint64_t>& nodes,
                                                   const scene::SceneGraph& graph, absl::string_view field,
                                                   bool allow_empty);

// The validator's view of `graph` and `mission`; both must outlive it.
plan::ValidatorInputs ValidatorInputsFor(const scene::SceneGraph& graph, const MissionEntry& mission);

// Sets target->state (and, for a travelled path with no start in the request, target->from) from the request's
// progress; nothing when it has none. `start_given`: the request named its start (then resolved in target->from).
// InvalidArgument for a state the automaton lacks, a travelled path that is not a walk of the scene or does not end
// at the start; FailedPrecondition for a state or a path that already violates the mission.
absl::Status ApplyMissionProgress(const sgplan::v1::PlanRequest& request, bool start_given, PlanTarget* target);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_MISSION_WALKS_H_
