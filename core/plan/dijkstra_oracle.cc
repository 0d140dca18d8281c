#include "core/plan/dijkstra_oracle.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <queue>
#include <utility>

namespace sgplan::plan {
namespace {

template <typename T>
struct CallocArray {
  explicit CallocArray(size_t n) : p(static_cast<T*>(std::calloc(std::max<size_t>(n, 1), sizeof(T)))) {}
  ~CallocArray() { std::free(p); }
  CallocArray(const CallocArray&) = delete;
  CallocArray& operator=(const CallocArray&) = delete;
  T* p;
};

}  // namespace

OracleResult SolveWithDijkstra(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start_node) {
  const auto t0 = std::chrono::steady_clock::now();
  OracleResult r;
  const uint64_t nq = automaton.num_states;
  const uint64_t n = graph.num_nodes() * nq;
  const uint32_t q0 = automaton.Next(automaton.initial, graph.node_label[start_node]);
  auto finish = [&] {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (automaton.dead[q0]) return finish();
  // Zero-filled on demand: parent == 0 means "not reached", else parent state + 1.
  CallocArray<double> dist(n);
  CallocArray<uint64_t> parent(n);
  CallocArray<uint8_t> done(n);
  using Item = std::pair<double, uint64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const uint64_t s0 = start_node * nq + q0;
  dist.p[s0] = 0.0;
  parent.p[s0] = s0 + 1;
  open.push({0.0, s0});
  uint64_t goal = n;
  while (!open.empty()) {
    const auto [d, s] = open.top();
    open.pop();
    if (done.p[s]) continue;
    done.p[s] = 1;
    ++r.settled;
    const uint64_t v = s / nq;
    const uint32_t q = static_cast<uint32_t>(s % nq);
    if (automaton.accepting[q]) {
      goal = s;
      break;
    }
    for (uint64_t e = graph.edge_offsets[v]; e < graph.edge_offsets[v + 1]; ++e) {
      const uint32_t t = graph.edge_targets[e];
      const uint32_t tq = automaton.Next(q, graph.node_label[t]);
      if (automaton.dead[tq]) continue;
      const uint64_t ts = t * nq + tq;
      const double nd = d + graph.edge_costs[e];
      if (parent.p[ts] == 0 || nd < dist.p[ts]) {
        dist.p[ts] = nd;
        parent.p[ts] = s + 1;
        open.push({nd, ts});
      }
    }
  }
  if (goal == n) return finish();
  r.feasible = true;
  r.cost = dist.p[goal];
  for (uint64_t s = goal;; s = parent.p[s] - 1) {
    r.path_nodes.push_back(static_cast<uint32_t>(s / nq));
    r.path_states.push_back(static_cast<uint32_t>(s % nq));
    if (parent.p[s] - 1 == s) break;
  }
  std::reverse(r.path_nodes.begin(), r.path_nodes.end());
  std::reverse(r.path_states.begin(), r.path_states.end());
  return finish();
}

}  // namespace sgplan::plan
