// Resolving a start given as a position in metres: the node it snaps to (scene::SceneGraph::NearestNode), refused
// when that node is farther from the position than a limit — a position off the map is a client error, not a
// request to start somewhere else.
#ifndef SGPLAN_CORE_PLAN_START_POSITION_H_
#define SGPLAN_CORE_PLAN_START_POSITION_H_

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/scene/scene_graph.h"

namespace sgplan::plan {

// InvalidArgument for a non-finite coordinate or a position more than `max_distance_m` (Euclidean, in 3D) from the
// node it snaps to, naming both, the distance and `limit_name` (what sets the limit); FailedPrecondition for a scene
// without nodes.
absl::StatusOr<scene::NodeIndex> ResolveStartPosition(const scene::SceneGraph& scene, const Eigen::Vector3d& position,
                                                      double max_distance_m, absl::string_view limit_name);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_START_POSITION_H_
