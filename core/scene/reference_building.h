// The reference scenes' building.yaml (../shared/data/paper-scenes/README.md), parsed into plain structs: the
// floors with their grid metadata and stairs, rooms with their connections, objects with their affordances.
// yaml-cpp's exceptions stop here and become Status values naming the file, line and entity.
#ifndef SGPLAN_CORE_SCENE_REFERENCE_BUILDING_H_
#define SGPLAN_CORE_SCENE_REFERENCE_BUILDING_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "absl/status/statusor.h"
#include "core/common/bounded_yaml.h"
#include "core/common/interrupt.h"

namespace sgplan::scene {

struct ReferenceObject {
  int64_t id = 0;  // category-map id (pixel value - 5)
  uint64_t uuid = 0;
  std::string name;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::vector<std::string> affordances;
  std::vector<std::string> materials;
};

struct ReferenceRoom {
  int64_t id = 0;  // room-map id (pixel value - 5)
  uint64_t uuid = 0;
  std::string name;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::vector<uint64_t> connected_uuids;
  std::vector<ReferenceObject> objects;
};

struct GridPortal {
  int32_t row = 0;
  int32_t col = 0;
};

struct ReferenceFloor {
  int64_t id = 0;
  uint64_t uuid = 0;
  std::string name;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d resolution = Eigen::Vector2d::Ones();
  int64_t rows = 0;
  int64_t cols = 0;
  double ground_z = 0.0;
  std::string room_map;  // relative to building.yaml
  std::string cat_map;
  std::optional<GridPortal> up_portal, down_portal;
  double up_cost = 0.0, down_cost = 0.0;  // +inf when absent
  int64_t up_stairs_id = -1, down_stairs_id = -1;
  std::vector<ReferenceRoom> rooms;
};

struct ReferenceBuilding {
  std::string name;
  uint64_t uuid = 0;
  std::vector<ReferenceFloor> floors;  // in the file's order
};

// `file` is only used in messages. The text is loaded within `limits` (aliases counted at every use);
// `interrupt` (may be null) is polled through the parse and once per entity. Every number must be finite;
// stairs costs positive or .inf (no stairs), sizes >= 0, grid_map_size whole numbers.
absl::StatusOr<ReferenceBuilding> ParseReferenceBuilding(const std::string& yaml_text, const std::string& file,
                                                         const common::YamlLimits& limits = {},
                                                         const common::Interrupt* interrupt = nullptr);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_REFERENCE_BUILDING_H_
