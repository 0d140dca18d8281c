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

namespace {

// "room 20 ('bathroom')", or the proposition's own text when the scene has no such entity.
std::string DescribeEntity(const scene::SceneGraph& graph, const scene::Proposition& proposition,
                           absl::string_view kind) {
  const scene::Entity* entity = nullptr;
  switch (proposition.kind) {
    case scene::PropositionKind::kEnterRoom:
      entity = graph.FindRoom(proposition.entity_id);
      break;
    case scene::PropositionKind::kReachObject:
      entity = graph.FindObject(proposition.entity_id);
      break;
    case scene::PropositionKind::kEnterFloor:
      entity = graph.FindFloor(proposition.entity_id);
      break;
  }
  std::string text = absl::StrCat(kind, " ", proposition.entity_id);
  if (entity != nullptr && !entity->name.empty()) absl::StrAppend(&text, " ('", entity->name, "')");
  return text;
}

}  // namespace

std::string DescribePropositionsHoldingNowhere(const scene::SceneGraph& graph, const scene::Labeling& labeling,
                                               std::span<const std::string> propositions) {
  std::vector<std::string> parts;
  for (size_t i = 0; i < propositions.size() && i < labeling.proposition_nodes.size(); ++i) {
    if (!labeling.proposition_nodes[i].empty()) continue;
    absl::StatusOr<scene::Proposition> proposition = scene::ParseProposition(propositions[i]);
    if (!proposition.ok()) {
      parts.push_back(absl::StrCat(propositions[i], " holds at no node of the scene"));
      continue;
    }
    switch (proposition->kind) {
      case scene::PropositionKind::kEnterRoom:
        parts.push_back(absl::StrCat(propositions[i],
                                     " holds at no node: ", DescribeEntity(graph, *proposition, "room"),
                                     " has no node (a grid import keeps only the cells free at its robot radius)"));
        break;
      case scene::PropositionKind::kEnterFloor:
        parts.push_back(absl::StrCat(
            propositions[i], " holds at no node: ", DescribeEntity(graph, *proposition, "floor"), " has no node"));
        break;
      case scene::PropositionKind::kReachObject:
        if (graph.WasRemoved(proposition->entity_id)) {
          parts.push_back(absl::StrCat(propositions[i], " holds at no node: a scene update removed object ",
                                       proposition->entity_id));
          break;
        }
        parts.push_back(absl::StrCat(propositions[i], " holds at no node: no node lies within the reach distance of ",
                                     DescribeEntity(graph, *proposition, "object")));
        break;
    }
  }
  return absl::StrJoin(parts, "; ");
}

}  // namespace sgplan::plan
