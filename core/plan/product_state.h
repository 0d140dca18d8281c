// ProductStateLayout: how a product state (node, automaton state q) is numbered, in one place for the domain
// and the heuristics that decode its ids. q-major (id = q * |V| + node): a search holds the states of a few
// automaton states at a time, each around a stretch of path, so in a state-indexed table (the search's lazily
// mapped state -> slot table) they share pages. Node-major ids put every q of a node on one page instead, and a
// search over a many-state automaton touched a page per few nodes it reached (10^6 nodes, 256 states: peak RSS
// 1113-1157 MiB node-major, 979-987 q-major).
#ifndef SGPLAN_CORE_PLAN_PRODUCT_STATE_H_
#define SGPLAN_CORE_PLAN_PRODUCT_STATE_H_

#include <cstdint>

#include "core/search/search_domain.h"

namespace sgplan::plan {

struct ProductStateLayout {
  uint32_t num_nodes = 0;

  search::StateId Encode(uint32_t node, uint32_t q) const { return q * num_nodes + node; }
  uint32_t QOf(search::StateId s) const { return s / num_nodes; }
  uint32_t NodeOf(search::StateId s) const { return s - QOf(s) * num_nodes; }
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_PRODUCT_STATE_H_
