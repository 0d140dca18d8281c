// Euclidean distance from every node to the nearest node of a set, with a static 3-D kd-tree over the set (the
// label distances of the paper's reference implementation). A lower bound on the geodesic distance when no edge
// is shorter than the straight line between its endpoints; EuclideanScale() gives the factor that makes it one
// on any graph.
#ifndef SGPLAN_CORE_PLAN_EUCLIDEAN_DISTANCE_H_
#define SGPLAN_CORE_PLAN_EUCLIDEAN_DISTANCE_H_

#include <cstdint>
#include <functional>
#include <span>

#include <Eigen/Core>

#include "core/plan/product_graph.h"

namespace sgplan::plan {

using PositionFn = std::function<Eigen::Vector3d(uint32_t node)>;

// out[v] = min over s in `set` of |p(v) - p(s)| for every node v (+inf when the set is empty).
void EuclideanDistances(std::span<const uint32_t> set, size_t num_nodes, const PositionFn& position, double* out);

// min(1, min over edges of cost / straight-line length): scaled by it, straight-line distances never exceed
// geodesic ones (grids give 1).
double EuclideanScale(const ProductGraph& graph, const PositionFn& position);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_EUCLIDEAN_DISTANCE_H_
