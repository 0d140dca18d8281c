// Exact squared Euclidean distance transform on a grid whose rows and columns may be spaced differently
// (Felzenszwalb & Huttenlocher, 2012): used to inflate obstacles by the robot radius with a true disk in metres.
#ifndef SGPLAN_CORE_SCENE_DISTANCE_TRANSFORM_H_
#define SGPLAN_CORE_SCENE_DISTANCE_TRANSFORM_H_

#include <cstdint>
#include <span>
#include <vector>

#include "core/common/interrupt.h"

namespace sgplan::scene {

// For each cell of a rows x cols row-major grid, the squared distance (dr * row_spacing)^2 + (dc * col_spacing)^2
// to the nearest cell with source[cell] != 0; +inf when there is none. Polls `interrupt` (may be null) every few
// rows and returns an empty vector once it has fired.
std::vector<double> SquaredDistanceTransform(std::span<const uint8_t> source, int32_t rows, int32_t cols,
                                             double row_spacing, double col_spacing,
                                             const common::Interrupt* interrupt = nullptr);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_DISTANCE_TRANSFORM_H_
