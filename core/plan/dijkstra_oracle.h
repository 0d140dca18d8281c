// The reference optimum: plain Dijkstra over V × Q with no heuristic and no hierarchy, written separately from
// the anytime search so that tests and the benchmark can check every final cost against it.
#ifndef SGPLAN_CORE_PLAN_DIJKSTRA_ORACLE_H_
#define SGPLAN_CORE_PLAN_DIJKSTRA_ORACLE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/plan/automaton_table.h"
#include "core/plan/product_graph.h"

namespace sgplan::plan {

struct OracleResult {
  bool feasible = false;
  double cost = 0.0;
  std::vector<uint32_t> path_nodes;   // start ... goal
  std::vector<uint32_t> path_states;  // automaton state after each node
  uint64_t settled = 0;
  double seconds = 0.0;
  std::string error;  // set when the product graph is too large to solve
};

// Start state (start_node, T(initial, l(start_node))); goal: the first accepting state.
OracleResult SolveWithDijkstra(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start_node);
// From (start_node, q0): the rest of a mission part-way done, q0 being the state with start_node's label read.
OracleResult SolveWithDijkstraFrom(const ProductGraph& graph, const AutomatonTable& automaton, uint32_t start_node,
                                   uint32_t q0);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_DIJKSTRA_ORACLE_H_
