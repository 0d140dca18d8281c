#include "core/plan/product_domain.h"

#include <limits>

namespace sgplan::plan {

ProductDomain::ProductDomain(const ProductGraph& graph, const AutomatonTable& automaton, DistanceFields& fields,
                             std::vector<HierarchyLevel> levels)
    : graph_(graph),
      automaton_(automaton),
      fields_(fields),
      levels_(std::move(levels)),
      layout_{static_cast<uint32_t>(graph.num_nodes())},
      blocked_(automaton.num_labels, 0) {}

bool ProductDomain::InLevel(int level, search::StateId state) const {
  if (level == 0) return true;
  const HierarchyLevel& l = levels_[level - 1];
  return l.member.empty() || l.member[NodeOf(state)] != 0;
}

bool ProductDomain::WalkJump(uint32_t node, uint32_t q, const DistanceField& field, std::vector<search::StateId>* trace,
                             search::StateId* end, double* cost) {
  double c = 0.0;
  uint32_t v = node;
  while (field.next_edge[v] != kNoEdge) {
    const uint32_t e = field.next_edge[v];
    const uint32_t w = graph_.edge_targets[e];
    const uint32_t label = graph_.node_label[w];
    const uint32_t qw = automaton_.Next(q, label);
    if (automaton_.dead[qw]) {
      ++blocked_[label];
      return false;
    }
    // The mission ends at its first accepting state; a state the stretch's label keeps in place lets the walk
    // skip the whole stretch of that label in one step.
    const uint32_t u = field.run_end.empty() ? w : field.run_end[v];
    if (!automaton_.accepting[qw] && u != w && automaton_.Next(qw, label) == qw) {
      if (trace != nullptr) {
        for (uint32_t x = w;; x = graph_.edge_targets[field.next_edge[x]]) {
          trace->push_back(Encode(x, qw));
          if (x == u) break;
        }
      }
      c += field.dist[v] - field.dist[u];
      v = u;
      q = qw;
      continue;
    }
    c += graph_.edge_costs[e];
    v = w;
    q = qw;
    if (trace != nullptr) trace->push_back(Encode(v, q));
    if (automaton_.accepting[q]) break;
  }
  *end = Encode(v, q);
  *cost = c;
  return true;
}

void ProductDomain::Successors(int level, search::StateId state, std::vector<search::Successor>* out) {
  const uint32_t node = NodeOf(state);
  const uint32_t q = QOf(state);
  if (level == 0) {
    for (uint64_t e = graph_.edge_offsets[node]; e < graph_.edge_offsets[node + 1]; ++e) {
      const uint32_t t = graph_.edge_targets[e];
      const uint32_t label = graph_.node_label[t];
      const uint32_t nq = automaton_.Next(q, label);
      if (automaton_.dead[nq]) {
        ++blocked_[label];
        continue;
      }
      out->push_back({Encode(t, nq), graph_.edge_costs[e], 0});
    }
    return;
  }
  const HierarchyLevel& l = levels_[level - 1];
  if (!l.member.empty() && !l.member[node]) return;
  for (int target : l.targets) {
    const DistanceField* f = fields_.TryGet(target, stop_);
    if (f == nullptr) continue;  // interrupted: the search stops at its next poll
    const DistanceField& field = *f;
    // Already inside the target, or it is unreachable: no jump.
    if (field.next_edge[node] == kNoEdge) continue;
    search::StateId end;
    double cost;
    if (!WalkJump(node, q, field, nullptr, &end, &cost)) continue;
    ++jumps_;
    out->push_back({end, cost, static_cast<uint32_t>(target) + 1});
  }
}

void ProductDomain::AppendActionStates(search::StateId from, uint32_t action, search::StateId to,
                                       std::vector<search::StateId>* out) {
  if (action == 0) {
    out->push_back(to);
    return;
  }
  search::StateId end;
  double cost;
  WalkJump(NodeOf(from), QOf(from), fields_.Get(static_cast<int>(action - 1)), out, &end, &cost);
}

double ProductDomain::ActionCost(search::StateId from, uint32_t action, search::StateId to) {
  const uint32_t node = NodeOf(from);
  if (action == 0) {
    double best = std::numeric_limits<double>::infinity();
    for (uint64_t e = graph_.edge_offsets[node]; e < graph_.edge_offsets[node + 1]; ++e) {
      if (graph_.edge_targets[e] == NodeOf(to) && graph_.edge_costs[e] < best) best = graph_.edge_costs[e];
    }
    return best;
  }
  search::StateId end;
  double cost;
  WalkJump(node, QOf(from), fields_.Get(static_cast<int>(action - 1)), nullptr, &end, &cost);
  return cost;
}

ProductDomain::NodePath ProductDomain::ToNodePath(std::span<const search::StateId> states,
                                                  std::span<const uint32_t> actions) {
  std::vector<search::StateId> walked;
  if (!states.empty()) walked.push_back(states[0]);
  for (size_t i = 1; i < states.size(); ++i) AppendActionStates(states[i - 1], actions[i], states[i], &walked);
  NodePath path;
  path.nodes.reserve(walked.size());
  path.states.reserve(walked.size());
  for (search::StateId s : walked) {
    path.nodes.push_back(NodeOf(s));
    path.states.push_back(QOf(s));
  }
  return path;
}

}  // namespace sgplan::plan
