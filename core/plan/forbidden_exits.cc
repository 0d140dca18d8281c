#include "core/plan/forbidden_exits.h"

namespace sgplan::plan {

std::vector<uint64_t> CountForbiddenExits(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start,
                                          uint32_t q) {
  std::vector<uint64_t> forbidden(automaton.num_labels, 0);
  std::vector<uint8_t> seen(graph.num_nodes(), 0);
  std::vector<uint32_t> frontier = {start};
  seen[start] = 1;
  while (!frontier.empty()) {
    const uint32_t v = frontier.back();
    frontier.pop_back();
    for (uint64_t e = graph.edge_offsets[v]; e < graph.edge_offsets[v + 1]; ++e) {
      const uint32_t t = graph.edge_targets[e];
      const uint32_t label = graph.node_label[t];
      const uint32_t next = automaton.Next(q, label);
      if (automaton.dead[next]) {
        ++forbidden[label];
      } else if (next == q && !seen[t]) {
        seen[t] = 1;
        frontier.push_back(t);
      }
    }
  }
  return forbidden;
}

}  // namespace sgplan::plan
