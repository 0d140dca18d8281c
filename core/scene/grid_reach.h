// Square-window reach on grid floors: which nodes have a footprint cell of an object within the window of
// half-size (hr, hc) cells around them. A 2-D prefix sum over the footprint's neighbourhood answers each cell in
// O(1); the work is bounded by the footprint's bounding box grown by the window.
#ifndef SGPLAN_CORE_SCENE_GRID_REACH_H_
#define SGPLAN_CORE_SCENE_GRID_REACH_H_

#include <cstdint>
#include <span>
#include <vector>

#include "core/scene/scene_graph.h"

namespace sgplan::scene {

// max(1, floor(distance / resolution)), tolerant of rounding (0.5 / 0.05 is 10, not 9).
int32_t ReachHalfWindow(double distance, double resolution);

// Sorted nodes of `cell_node` (rows x cols, kNoNode = not a node) whose window contains a footprint cell.
std::vector<NodeIndex> ReachWindowNodes(int32_t rows, int32_t cols, std::span<const NodeIndex> cell_node,
                                        std::span<const uint32_t> footprint_cells, int32_t half_rows,
                                        int32_t half_cols);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_GRID_REACH_H_
