#include "core/plan/start_position.h"

#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"

namespace sgplan::plan {
namespace {

std::string PointText(const Eigen::Vector3d& p) {
  return absl::StrCat("(", absl::SixDigits(p.x()), ", ", absl::SixDigits(p.y()), ", ", absl::SixDigits(p.z()), ")");
}

}  // namespace

absl::StatusOr<scene::NodeIndex> ResolveStartPosition(const scene::SceneGraph& scene, const Eigen::Vector3d& position,
                                                      double max_distance_m, absl::string_view limit_name) {
  if (!position.allFinite()) return absl::InvalidArgumentError("the position has a non-finite coordinate");
  const std::optional<scene::NodeIndex> node = scene.NearestNode(position);
  if (!node) return absl::FailedPreconditionError("the scene has no nodes");
  const Eigen::Vector3d& at = scene.position(*node);
  const double distance = (at - position).norm();
  if (!(distance <= max_distance_m)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the position ", PointText(position), " is ", absl::SixDigits(distance),
                     " m from the nearest node (node ", *node, " at ", PointText(at), "), more than the ",
                     absl::SixDigits(max_distance_m), " m a start may be snapped (", limit_name, ")"));
  }
  return *node;
}

}  // namespace sgplan::plan
