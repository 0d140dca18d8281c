#include "core/plan/unreachable_goals.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/scene/spark_dsg_format.h"

namespace sgplan::plan {
namespace {

// Nodes reachable from `start` along out-edges.
std::vector<uint8_t> ReachableFrom(const scene::SceneGraph& graph, scene::NodeIndex start, size_t* count) {
  std::vector<uint8_t> seen(graph.num_nodes(), 0);
  std::vector<scene::NodeIndex> stack = {start};
  seen[start] = 1;
  *count = 1;
  while (!stack.empty()) {
    const scene::NodeIndex n = stack.back();
    stack.pop_back();
    for (scene::NodeIndex m : graph.out_targets(n)) {
      if (seen[m]) continue;
      seen[m] = 1;
      ++*count;
      stack.push_back(m);
    }
  }
  return seen;
}

}  // namespace

std::string DescribeNode(const scene::SceneGraph& graph, scene::NodeIndex n) {
  if (auto symbol = graph.FindNodeExternalId(n))
    return absl::StrCat("node ", n, " (", scene::FormatNodeSymbol(*symbol), ")");
  return absl::StrCat("node ", n);
}

std::string DescribeUnreachableGoals(const scene::SceneGraph& graph, scene::NodeIndex start,
                                     const scene::Labeling& labeling, std::span<const std::string> propositions,
                                     uint64_t needed) {
  size_t component_size = 0;
  const std::vector<uint8_t> reachable = ReachableFrom(graph, start, &component_size);
  std::vector<std::string> parts;
  for (size_t i = 0; i < propositions.size() && i < labeling.proposition_nodes.size(); ++i) {
    if (((needed >> i) & 1) == 0) continue;
    const std::vector<scene::NodeIndex>& nodes = labeling.proposition_nodes[i];
    if (nodes.empty()) continue;
    bool any = false;
    for (scene::NodeIndex n : nodes) any = any || reachable[n];
    if (any) continue;
    parts.push_back(absl::StrCat(propositions[i], " holds only at ", nodes.size(), " node(s) such as ",
                                 DescribeNode(graph, nodes.front()), ", none of them reachable"));
  }
  if (parts.empty()) return "";
  return absl::StrCat("the start ", DescribeNode(graph, start),
                      " and the mission's goal are in different connected "
                      "components of the scene graph (the start's has ",
                      component_size, " of ", graph.num_nodes(), " nodes): ", absl::StrJoin(parts, "; "));
}

}  // namespace sgplan::plan
