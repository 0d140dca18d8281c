// The planning inputs of one (scene, mission) as plain index-addressed views: the graph in CSR form, each node's
// label id, and optional geometry (positions, floors, rooms). Built from a scene graph and its labeling by
// scene_product.h, or directly by tests; the views must outlive every user.
#ifndef SGPLAN_CORE_PLAN_PRODUCT_GRAPH_H_
#define SGPLAN_CORE_PLAN_PRODUCT_GRAPH_H_

#include <cstdint>
#include <span>

#include "absl/status/status.h"

namespace sgplan::plan {

struct ProductGraph {
  std::span<const uint64_t> edge_offsets;  // num_nodes + 1
  std::span<const uint32_t> edge_targets;
  std::span<const double> edge_costs;    // > 0
  std::span<const uint32_t> node_label;  // per node: label id < num_labels
  uint32_t num_labels = 0;

  size_t num_nodes() const { return edge_offsets.empty() ? 0 : edge_offsets.size() - 1; }
  // InvalidArgument naming the array and index of the first inconsistency.
  absl::Status Validate() const;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_PRODUCT_GRAPH_H_
