// h_LTL's per-automaton-state fields on a synthetic grid: consistent on every product edge (also for an automaton
// with a cycle and under a memory budget that gives only some states a field), admissible from every start,
// exact on a mission without avoidance, and never weaker than the label abstraction alone.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "core/plan/dijkstra_oracle.h"
#include "core/plan/distance_fields.h"
#include "core/plan/ltl_heuristic.h"
#include "tests/plan/synthetic_scene.h"

namespace sgplan::plan {
namespace {

using testing::MakeGridScene;
using testing::Rect;
using testing::SyntheticScene;

SyntheticScene Scene() {
  const std::vector<Rect> walls = {{0, 30, 14, 30}, {17, 30, 30, 30}, {34, 30, 39, 30}};
  const std::vector<Rect> regions = {{2, 50, 6, 56}, {33, 2, 37, 8}, {29, 26, 33, 34}};
  return MakeGridScene(40, 60, walls, regions);
}

// F(a & F b): 0 start, 1 seen a, 2 accepting.
uint32_t SequenceNext(uint32_t q, uint64_t m) {
  if (q == 2 || (q == 1 && (m & 2))) return 2;
  if (q == 0) return (m & 1) ? ((m & 2) ? 2 : 1) : 0;
  return 1;
}
// As above, but entering c after a starts over (a cycle 0 -> 1 -> 0).
uint32_t ResetNext(uint32_t q, uint64_t m) {
  if (q == 1 && (m & 4) && !(m & 2)) return 0;
  return SequenceNext(q, m);
}

struct Built {
  SyntheticScene scene = Scene();
  ProductGraph graph;
  AutomatonTable automaton;
  std::unique_ptr<DistanceFields> fields;
  std::unique_ptr<LtlHeuristic> h;
};

std::unique_ptr<Built> Build(uint32_t (*next)(uint32_t, uint64_t), const LtlHeuristicOptions& options) {
  auto b = std::make_unique<Built>();
  b->graph = b->scene.Graph();
  const uint8_t acc[] = {0, 0, 1};
  b->automaton = *MakeAutomatonTable(3, 0, acc, b->scene.label_mask, next);
  b->fields = std::make_unique<DistanceFields>(b->graph);
  std::vector<int> prop_fields;
  for (const auto& nodes : b->scene.prop_nodes) prop_fields.push_back(b->fields->AddSource(nodes));
  auto h = LtlHeuristic::Build(b->graph, b->automaton, b->scene.label_mask, prop_fields, LabelDistance::kPerProposition,
                               *b->fields, options);
  EXPECT_TRUE(h.ok()) << h.status();
  b->h = *std::move(h);
  return b;
}

// Consistency on every product edge and admissibility against the oracle from a spread of starts.
void ExpectConsistentAndAdmissible(const Built& b) {
  size_t checked = 0;
  for (uint32_t v = 0; v < b.graph.num_nodes(); ++v) {
    for (uint32_t q = 0; q < b.automaton.num_states; ++q) {
      if (b.automaton.dead[q]) continue;
      const double hv = b.h->NodeValue(v, q);
      for (uint64_t e = b.graph.edge_offsets[v]; e < b.graph.edge_offsets[v + 1]; ++e) {
        const uint32_t t = b.graph.edge_targets[e];
        const uint32_t tq = b.automaton.Next(q, b.graph.node_label[t]);
        if (b.automaton.dead[tq]) continue;
        ASSERT_LE(hv, b.graph.edge_costs[e] + b.h->NodeValue(t, tq)) << "node " << v << " q " << q;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000u);
  for (uint32_t start = 0; start < b.graph.num_nodes(); start += 97) {
    const OracleResult oracle = SolveWithDijkstra(b.graph, b.automaton, start);
    const uint32_t q0 = b.automaton.Next(b.automaton.initial, b.graph.node_label[start]);
    if (!oracle.feasible) continue;
    EXPECT_LE(b.h->NodeValue(start, q0), oracle.cost * (1 + 1e-12)) << "start " << start;
  }
}

TEST(LtlProductFieldsTest, ExactWithoutAvoidanceAndNeverWeakerThanTheLabelAbstraction) {
  auto with = Build(SequenceNext, {});
  LtlHeuristicOptions off;
  off.product_fields = false;
  auto without = Build(SequenceNext, off);
  ASSERT_TRUE(with->h->has_product_fields());
  ASSERT_FALSE(without->h->has_product_fields());
  ExpectConsistentAndAdmissible(*with);
  size_t tighter = 0;
  for (uint32_t v = 0; v < with->graph.num_nodes(); ++v) {
    for (uint32_t q = 0; q < 2; ++q) {
      EXPECT_GE(with->h->NodeValue(v, q), without->h->NodeValue(v, q));
      tighter += with->h->NodeValue(v, q) > without->h->NodeValue(v, q) * (1 + 1e-6) ? 1 : 0;
    }
  }
  EXPECT_GT(tighter, 0u);
  // Without avoidance the relaxation loses nothing: h at the start is the optimum (up to the rounding shrink).
  for (uint32_t start : {with->scene.Node(20, 3), with->scene.Node(38, 58), with->scene.Node(0, 0)}) {
    const OracleResult oracle = SolveWithDijkstra(with->graph, with->automaton, start);
    ASSERT_TRUE(oracle.feasible);
    const uint32_t q0 = with->automaton.Next(0, with->graph.node_label[start]);
    EXPECT_NEAR(with->h->NodeValue(start, q0), oracle.cost, 1e-8 * oracle.cost) << "start " << start;
  }
}

TEST(LtlProductFieldsTest, ConsistentWithAnAutomatonCycle) {
  auto b = Build(ResetNext, {});
  ASSERT_TRUE(b->h->has_product_fields());
  ExpectConsistentAndAdmissible(*b);
}

TEST(LtlProductFieldsTest, ConsistentWhenTheBudgetCoversOnlySomeStates) {
  LtlHeuristicOptions one_row;
  one_row.product_fields_max_bytes = Scene().node_label.size() * sizeof(double);  // one field: state 1 only
  for (auto next : {SequenceNext, ResetNext}) {
    auto b = Build(next, one_row);
    ASSERT_TRUE(b->h->has_product_fields());
    ExpectConsistentAndAdmissible(*b);
  }
}

}  // namespace
}  // namespace sgplan::plan
