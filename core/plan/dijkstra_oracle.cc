#include "core/plan/dijkstra_oracle.h"

#include <cstdint>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <utility>

#include "core/search/radix_heap.h"
#include "core/search/zeroed_table.h"

namespace sgplan::plan {
OracleResult SolveWithDijkstra(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start_node) {
  return SolveWithDijkstraFrom(graph, automaton, start_node,
                               automaton.Next(automaton.initial, graph.node_label[start_node]));
}

OracleResult SolveWithDijkstraFrom(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start_node,
                                   uint32_t q0) {
  const auto t0 = std::chrono::steady_clock::now();
  OracleResult r;
  const uint64_t nq = automaton.num_states;
  const uint64_t n = graph.num_nodes() * nq;
  auto finish = [&] {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (automaton.dead[q0]) return finish();
  if (n >= UINT32_MAX) {
    r.error = "the product graph has 2^32 states or more";
    return finish();
  }
  // Zero-filled on demand, so only the states reached cost memory. parent == 0 means "not reached", else parent
  // state + 1; a popped entry whose key exceeds the state's distance is stale (keys only ever decrease).
  search::ZeroedTable<double> dist_table(n, /*dense=*/true);
  search::ZeroedTable<uint32_t> parent_table(n, /*dense=*/true);
  if (!dist_table.ok() || !parent_table.ok()) {
    r.error = "cannot map the state tables";
    return finish();
  }
  double* dist = dist_table.data();
  uint32_t* parent = parent_table.data();
  search::RadixHeap open;
  const uint32_t s0 = static_cast<uint32_t>(start_node * nq + q0);
  dist[s0] = 0.0;
  parent[s0] = s0 + 1;
  open.Push(0.0, s0);
  uint64_t goal = n;
  const uint64_t* offsets = graph.edge_offsets.data();
  const uint32_t* targets = graph.edge_targets.data();
  const double* costs = graph.edge_costs.data();
  const uint32_t* labels = graph.node_label.data();
  const uint32_t nl = automaton.num_labels;
  const uint32_t* next = automaton.next.data();
  const uint8_t* dead = automaton.dead.data();
  while (!open.empty()) {
    const search::RadixHeap::Item item = open.Pop();
    const uint32_t s = item.id;
    const double d = search::RadixHeap::DoubleOf(item.key);
    if (d > dist[s]) continue;
    ++r.settled;
    const uint64_t v = s / nq;
    const uint32_t q = static_cast<uint32_t>(s % nq);
    if (automaton.accepting[q]) {
      goal = s;
      break;
    }
    const uint32_t* row = next + static_cast<size_t>(q) * nl;
    for (uint64_t e = offsets[v]; e < offsets[v + 1]; ++e) {
      const uint32_t t = targets[e];
      const uint32_t tq = row[labels[t]];
      if (dead[tq]) continue;
      const uint32_t ts = static_cast<uint32_t>(t * nq + tq);
      const double nd = d + costs[e];
      if (parent[ts] == 0 || nd < dist[ts]) {
        dist[ts] = nd;
        parent[ts] = s + 1;
        open.Push(nd, ts);
      }
    }
  }
  if (goal == n) return finish();
  r.feasible = true;
  r.cost = dist[goal];
  for (uint64_t s = goal;; s = parent[s] - 1) {
    r.path_nodes.push_back(static_cast<uint32_t>(s / nq));
    r.path_states.push_back(static_cast<uint32_t>(s % nq));
    if (parent[s] - 1 == s) break;
  }
  std::reverse(r.path_nodes.begin(), r.path_nodes.end());
  std::reverse(r.path_states.begin(), r.path_states.end());
  return finish();
}

}  // namespace sgplan::plan
