// Scene versions (UpdateScene): the next version of a loaded scene — its graph with the update's changes added to
// the edits so far (scene_edits.h), its digest and attribute hierarchy, and its missions carried over. A mission
// keeps its automaton, and its labels unless an object it names moved, came or went; its planners are built anew
// for the new graph on its next plan, with the guide it had. The previous version lives on for the plans that
// hold it.
#ifndef SGPLAN_SERVER_SCENE_VERSIONS_H_
#define SGPLAN_SERVER_SCENE_VERSIONS_H_

#include <memory>

#include "absl/status/statusor.h"
#include "server/planner_memory.h"
#include "server/scene_registry.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// The version after `current` with `request`'s changes; INVALID_ARGUMENT naming the field of a bad change (and
// nothing made). `memory` (may be null) accounts its missions' planners.
absl::StatusOr<std::shared_ptr<SceneEntry>> NextSceneVersion(const SceneEntry& current,
                                                             const sgplan::v1::UpdateSceneRequest& request,
                                                             PlannerMemory* memory);

// The same version again on another replica, from the update another replica applied (`update` as GetScene lists
// it): INTERNAL when the digest it makes differs from the update's.
absl::StatusOr<std::shared_ptr<SceneEntry>> ReplaySceneUpdate(const SceneEntry& current,
                                                              const sgplan::v1::SceneUpdate& update,
                                                              PlannerMemory* memory);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SCENE_VERSIONS_H_
