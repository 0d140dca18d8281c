// Turns per-floor cell grids (status, room per cell, object footprints) plus stairs links into a SceneGraph:
// one node per free cell (row-major, floor by floor), 8-connected moves at their Euclidean length, stairs
// edges both ways, objects' member nodes = the nodes that reach them at the default reach distance. Shared by
// the reference-grid importer and the generator so both produce the same grid semantics.
#ifndef SGPLAN_CORE_SCENE_GRID_SCENE_ASSEMBLY_H_
#define SGPLAN_CORE_SCENE_GRID_SCENE_ASSEMBLY_H_

#include <cstdint>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/scene/scene_graph.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {

struct GridFloorLayout {
  EntityIndex floor = kNoEntity;  // index in the builder
  int32_t rows = 0;
  int32_t cols = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d resolution = Eigen::Vector2d::Ones();
  double ground_z = 0.0;
  std::vector<CellStatus> status;  // rows*cols
  std::vector<EntityIndex> room;   // rows*cols: the cell's room entity, or kNoEntity
  // Object footprints (CSR): entity indices, offsets, row-major cells.
  std::vector<EntityIndex> footprint_entity;
  std::vector<uint32_t> footprint_offsets{0};
  std::vector<uint32_t> footprint_cells;
};

struct StairsLink {
  size_t floor_a = 0;  // index into the layouts
  uint32_t cell_a = 0;
  size_t floor_b = 0;
  uint32_t cell_b = 0;
  double cost = 0.0;
};

struct GridSceneSize {
  uint64_t nodes = 0;
  uint64_t edges = 0;  // directed, stairs included
};

// What AssembleGridScene would build from these layouts, counted without allocating, so a caller can refuse
// an oversized scene first. CANCELLED / DEADLINE_EXCEEDED when `interrupt` (may be null) fires.
absl::StatusOr<GridSceneSize> CountGridScene(std::span<const GridFloorLayout> floors, size_t num_stairs_links,
                                             const common::Interrupt* interrupt);

// Entities (floors, rooms, objects) must already be in `builder`. `interrupt` (may be null) is polled every few
// rows and once per object.
absl::StatusOr<SceneGraph> AssembleGridScene(SceneGraphBuilder builder, std::vector<GridFloorLayout> floors,
                                             std::span<const StairsLink> stairs,
                                             const common::Interrupt* interrupt = nullptr);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_GRID_SCENE_ASSEMBLY_H_
