#include "core/plan/path_validator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace sgplan::plan {

std::optional<double> CheapestEdge(const ValidatorInputs& in, uint32_t from, uint32_t to) {
  double best = std::numeric_limits<double>::infinity();
  for (uint64_t e = in.edge_offsets[from]; e < in.edge_offsets[from + 1]; ++e) {
    if (in.edge_targets[e] == to && in.edge_costs[e] < best) best = in.edge_costs[e];
  }
  if (best == std::numeric_limits<double>::infinity()) return std::nullopt;
  return best;
}

absl::Status ValidatePath(const ValidatorInputs& in, std::span<const uint32_t> nodes, double claimed_cost,
                          std::span<const uint32_t> claimed_states) {
  if (nodes.empty()) return absl::InvalidArgumentError("path is empty");
  const size_t n = in.edge_offsets.size() - 1;
  if (!claimed_states.empty() && claimed_states.size() != nodes.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("path has ", nodes.size(), " nodes but ", claimed_states.size(), " automaton states"));
  }
  double cost = 0.0;
  uint32_t q = in.initial;
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i] >= n) return absl::InvalidArgumentError(absl::StrCat("path[", i, "] = node ", nodes[i], " >= ", n));
    if (i > 0) {
      const std::optional<double> edge = CheapestEdge(in, nodes[i - 1], nodes[i]);
      if (!edge.has_value()) {
        return absl::InvalidArgumentError(
            absl::StrCat("path[", i - 1, "] -> path[", i, "]: no edge from node ", nodes[i - 1], " to ", nodes[i]));
      }
      cost += *edge;
    }
    if (i > 0 && in.accepting(q)) {
      return absl::InvalidArgumentError(
          absl::StrCat("path continues after the mission was accepted at path[", i - 1, "]"));
    }
    q = in.next(q, in.node_mask(nodes[i]));
    if (!claimed_states.empty() && claimed_states[i] != q) {
      return absl::InvalidArgumentError(
          absl::StrCat("path[", i, "]: automaton state ", claimed_states[i], " claimed, ", q, " recomputed"));
    }
  }
  if (!in.accepting(q)) {
    return absl::InvalidArgumentError(absl::StrCat("path ends in automaton state ", q, ", which is not accepting"));
  }
  if (std::abs(cost - claimed_cost) > 1e-9 * std::max(1.0, std::abs(cost))) {
    return absl::InvalidArgumentError(absl::StrCat("path cost ", cost, " recomputed, ", claimed_cost, " claimed"));
  }
  return absl::OkStatus();
}

}  // namespace sgplan::plan
