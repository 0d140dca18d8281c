// UpdateScene's changes (sgplan.v1.SceneChange) checked against a scene and added to its edits: node ids and
// regions resolved to nodes, room ids to rooms, factors bounded, object ids to the version's objects and
// positions to the map. A bad change is INVALID_ARGUMENT naming its field
// (e.g. "changes[2].close_passage.room_b") and leaves the edits as they were, so an update applies whole or not
// at all.
#ifndef SGPLAN_SERVER_SCENE_CHANGES_H_
#define SGPLAN_SERVER_SCENE_CHANGES_H_

#include <google/protobuf/repeated_ptr_field.h>

#include "absl/status/status.h"
#include "core/scene/scene_edits.h"
#include "core/scene/scene_graph.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// At most this many changes in one update, and this large a cost factor.
inline constexpr int kMaxSceneChanges = 10'000;
inline constexpr double kMaxCostFactor = 1e6;
// Added objects: at most this many per scene, names and affordances this long, boxes this large.
inline constexpr size_t kMaxAddedObjects = 10'000;
inline constexpr size_t kMaxObjectTextBytes = 256;
inline constexpr int kMaxObjectAffordances = 64;
inline constexpr double kMaxObjectSizeM = 1000;

// Adds `changes`, in order, to `edits` (of `loaded`, the scene as loaded); on error `edits` is unchanged.
absl::Status AddSceneChanges(const scene::SceneGraph& loaded,
                             const google::protobuf::RepeatedPtrField<sgplan::v1::SceneChange>& changes,
                             scene::SceneEdits& edits);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SCENE_CHANGES_H_
