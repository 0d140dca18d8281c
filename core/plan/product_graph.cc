#include "core/plan/product_graph.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace sgplan::plan {

absl::Status ProductGraph::Validate() const {
  if (edge_offsets.empty()) return absl::InvalidArgumentError("edge_offsets is empty");
  const size_t n = num_nodes();
  if (edge_offsets[0] != 0 || edge_offsets[n] != edge_targets.size() || edge_costs.size() != edge_targets.size()) {
    return absl::InvalidArgumentError(absl::StrCat("edge arrays disagree: offsets end at ", edge_offsets[n], ", ",
                                                   edge_targets.size(), " targets, ", edge_costs.size(), " costs"));
  }
  if (node_label.size() != n) {
    return absl::InvalidArgumentError(absl::StrCat("node_label has ", node_label.size(), " entries for ", n, " nodes"));
  }
  for (size_t v = 0; v < n; ++v) {
    if (edge_offsets[v + 1] < edge_offsets[v]) {
      return absl::InvalidArgumentError(absl::StrCat("edge_offsets decreases at node ", v));
    }
    if (node_label[v] >= num_labels) {
      return absl::InvalidArgumentError(
          absl::StrCat("node_label[", v, "] = ", node_label[v], " >= num_labels ", num_labels));
    }
  }
  for (size_t e = 0; e < edge_targets.size(); ++e) {
    if (edge_targets[e] >= n) {
      return absl::InvalidArgumentError(absl::StrCat("edge ", e, " targets node ", edge_targets[e], " >= ", n));
    }
    if (!(edge_costs[e] > 0.0) || !std::isfinite(edge_costs[e])) {
      return absl::InvalidArgumentError(absl::StrCat("edge ", e, " has cost ", edge_costs[e], "; costs must be > 0"));
    }
  }
  return absl::OkStatus();
}

}  // namespace sgplan::plan
