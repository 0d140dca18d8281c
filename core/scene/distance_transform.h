// Exact squared Euclidean distance transform on a grid (Felzenszwalb & Huttenlocher, 2012), in cell units:
// used to inflate obstacles by the robot radius with a true disk.
#ifndef SGPLAN_CORE_SCENE_DISTANCE_TRANSFORM_H_
#define SGPLAN_CORE_SCENE_DISTANCE_TRANSFORM_H_

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/interrupt.h"

namespace sgplan::scene {

// For each cell of a rows x cols row-major grid, the squared distance (dr^2 + dc^2, in cells) to the nearest
// cell with source[cell] != 0; a large value (> rows^2 + cols^2) when there is none. Polls `interrupt` (may be
// null) every few rows and returns an empty vector once it has fired.
std::vector<int64_t> SquaredDistanceTransform(std::span<const uint8_t> source, int32_t rows, int32_t cols,
                                              const common::Interrupt* interrupt = nullptr);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_DISTANCE_TRANSFORM_H_
