// A small synthetic planning problem for the search-engine tests: an 8-connected grid with walls, three
// rectangular regions as propositions a, b, c, and hand-written DFAs over them.
#ifndef SGPLAN_TESTS_PLAN_SYNTHETIC_SCENE_H_
#define SGPLAN_TESTS_PLAN_SYNTHETIC_SCENE_H_

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/plan/automaton_table.h"
#include "core/plan/product_graph.h"

namespace sgplan::plan::testing {

struct Rect {
  int r0, c0, r1, c1;  // inclusive
  bool Contains(int r, int c) const { return r >= r0 && r <= r1 && c >= c0 && c <= c1; }
};

struct SyntheticScene {
  int rows = 0, cols = 0;
  std::vector<int32_t> cell_node;  // -1 = wall
  std::vector<uint64_t> offsets{0};
  std::vector<uint32_t> targets;
  std::vector<double> costs;
  std::vector<uint64_t> node_mask;  // per node
  std::vector<uint32_t> node_label;
  std::vector<uint64_t> label_mask;
  std::vector<std::vector<uint32_t>> prop_nodes;
  std::vector<int32_t> node_room;  // a coarse "room" per node: the grid quadrant

  ProductGraph Graph() const {
    ProductGraph g;
    g.edge_offsets = offsets;
    g.edge_targets = targets;
    g.edge_costs = costs;
    g.node_label = node_label;
    g.num_labels = static_cast<uint32_t>(label_mask.size());
    return g;
  }
  uint32_t Node(int r, int c) const { return static_cast<uint32_t>(cell_node[r * cols + c]); }
};

// `walls` are blocked cells; regions[i] is proposition i.
inline SyntheticScene MakeGridScene(int rows, int cols, const std::vector<Rect>& walls,
                                    const std::vector<Rect>& regions) {
  SyntheticScene s;
  s.rows = rows;
  s.cols = cols;
  s.cell_node.assign(rows * cols, -1);
  int32_t n = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      bool wall = false;
      for (const Rect& w : walls) wall = wall || w.Contains(r, c);
      if (!wall) s.cell_node[r * cols + c] = n++;
    }
  }
  s.prop_nodes.resize(regions.size());
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int32_t v = s.cell_node[r * cols + c];
      if (v < 0) continue;
      uint64_t mask = 0;
      for (size_t i = 0; i < regions.size(); ++i) {
        if (regions[i].Contains(r, c)) {
          mask |= uint64_t{1} << i;
          s.prop_nodes[i].push_back(static_cast<uint32_t>(v));
        }
      }
      s.node_mask.push_back(mask);
      s.node_room.push_back((r < rows / 2 ? 0 : 2) + (c < cols / 2 ? 0 : 1));
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          if (dr == 0 && dc == 0) continue;
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= rows || cc >= cols || s.cell_node[rr * cols + cc] < 0) continue;
          s.targets.push_back(static_cast<uint32_t>(s.cell_node[rr * cols + cc]));
          s.costs.push_back(0.1 * std::sqrt(static_cast<double>(dr * dr + dc * dc)));
        }
      }
      s.offsets.push_back(s.targets.size());
    }
  }
  for (uint64_t m : s.node_mask) {
    uint32_t id = 0;
    while (id < s.label_mask.size() && s.label_mask[id] != m) ++id;
    if (id == s.label_mask.size()) s.label_mask.push_back(m);
    s.node_label.push_back(id);
  }
  return s;
}

// DFA for F(a & F b) & G !c over bits a = 0, b = 1, c = 2. States: 0 start, 1 seen a, 2 accepting, 3 sink.
inline uint32_t SequenceAvoidNext(uint32_t q, uint64_t m) {
  const bool a = m & 1, b = m & 2, c = m & 4;
  if (q == 3 || c) return 3;
  if (q == 2) return 2;
  if (q == 0) return a ? (b ? 2 : 1) : 0;
  return b ? 2 : 1;
}

inline AutomatonTable SequenceAvoidTable(const SyntheticScene& s) {
  const uint8_t acc[] = {0, 0, 1, 0};
  return *MakeAutomatonTable(4, 0, acc, s.label_mask, SequenceAvoidNext);
}

}  // namespace sgplan::plan::testing

#endif  // SGPLAN_TESTS_PLAN_SYNTHETIC_SCENE_H_
