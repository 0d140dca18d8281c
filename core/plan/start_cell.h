// Resolving a start given as a grid cell (row, col, floor) of a grid scene, with an error a user can act on when
// the cell is not free: why (wall or object, inflated by the robot radius, outside every room, outside the map)
// and the nearest free cell.
#ifndef SGPLAN_CORE_PLAN_START_CELL_H_
#define SGPLAN_CORE_PLAN_START_CELL_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"

namespace sgplan::plan {

// `floor_id`: the floor's unique id or, as in the reference initial_positions.yaml, its map id. FailedPrecondition
// ("start not free: ...") for a cell that is no node, OutOfRange for a cell outside the floor's grid, NotFound for
// an unknown floor; each names the cell and, where one exists, the nearest free cell.
absl::StatusOr<scene::NodeIndex> ResolveStartCell(const scene::SceneGraph& scene, int32_t row, int32_t col,
                                                  uint64_t floor_id);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_START_CELL_H_
