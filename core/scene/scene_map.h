// A scene as a map for drawing (GetSceneMap): per floor its bounds and height, an outline and a label anchor per
// room, the objects, and a coarse raster of where its nodes are. The size of the answer is bounded by the options
// whatever the scene's: a viewer draws a 500 000-node building from it without one element per node.
#ifndef SGPLAN_CORE_SCENE_SCENE_MAP_H_
#define SGPLAN_CORE_SCENE_SCENE_MAP_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/scene/convex_outline.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

struct SceneMapOptions {
  static constexpr uint32_t kMaxRasterCellsLimit = 4u << 20;
  static constexpr uint32_t kMaxOutlinePointsLimit = 1024;
  uint32_t max_raster_cells = 512 * 512;  // per floor, in [1, kMaxRasterCellsLimit]
  uint32_t max_outline_points = 32;       // per room, in [4, kMaxOutlinePointsLimit]
};

// Cell (row, col) covers x in [origin.x + col * cell_size, + cell_size), y in [origin.y + row * cell_size, ...).
struct FreeSpaceRaster {
  uint32_t width = 0;   // columns, along x
  uint32_t height = 0;  // rows, along y
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell_size = 1.0;      // metres
  std::vector<uint8_t> cells;  // width * height, row-major: 1 where a node lies, else 0
};

struct RoomOutline {
  EntityIndex room = kNoEntity;
  Polygon2d outline;  // convex, counter-clockwise, contains every node of the room on this floor
  Eigen::Vector2d label_anchor = Eigen::Vector2d::Zero();  // the room's node nearest the mean of its nodes
  size_t num_nodes = 0;
};

struct ObjectMark {
  EntityIndex object = kNoEntity;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // its centre
  EntityIndex room = kNoEntity;
};

struct FloorMap {
  EntityIndex floor = kNoEntity;
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  // bounds of the floor's nodes
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  double z = 0.0;  // the height SceneGraph::NearestNode picks this floor by
  size_t num_nodes = 0;
  std::vector<RoomOutline> rooms;  // in room id order
  std::vector<ObjectMark> objects;
  FreeSpaceRaster free_space;
};

struct SceneMap {
  std::vector<FloorMap> floors;  // the floors that have nodes, in floor id order
};

// InvalidArgument starting with the option's name ("max_raster_cells = ...") when one is out of range.
absl::Status CheckSceneMapOptions(const SceneMapOptions& options);

// CheckSceneMapOptions' error, or Cancelled / DeadlineExceeded when `stop` (may be null) fires first.
absl::StatusOr<SceneMap> BuildSceneMap(const SceneGraph& graph, const SceneMapOptions& options,
                                       const common::Interrupt* stop = nullptr);

// The free-space raster of `nodes` (positions on one floor) within [min, max], at most `max_cells` cells, none
// finer than `finest_cell` metres (a grid floor's resolution: finer cells would show the grid's holes).
FreeSpaceRaster RasterizeNodes(const SceneGraph& graph, std::span<const NodeIndex> nodes, const Eigen::Vector2d& min,
                               const Eigen::Vector2d& max, uint32_t max_cells, double finest_cell);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SCENE_MAP_H_
