// h_LTL's per-automaton-state fields on a synthetic grid:
// - consistent on every product edge, also for an automaton with a cycle, and under a budget too small for every
//   reachable state's field (then none is built);
// - admissible from every start, exact on a mission without avoidance, never weaker than the label abstraction
//   alone, which exact tables do without;
// - no field for a state no run reaches; every field equal to the exact product cost-to-go, and said exact on
//   every reachable state only when it is;
// - one field for the states the scene's labels cannot tell apart (their cost class);
// - the seeded Dijkstra those fields run on, against a plain one, for seeds in any order.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <random>

#include <gtest/gtest.h>

#include "core/plan/dijkstra_oracle.h"
#include "core/plan/distance_fields.h"
#include "core/plan/ltl_heuristic.h"
#include "tests/plan/synthetic_scene.h"

namespace sgplan::plan {
namespace {

using testing::MakeGridScene;
using testing::Rect;
using testing::SequenceAvoidNext;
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
// As SequenceNext, plus a live state 3 that no transition enters (c there accepts).
uint32_t UnreachableStateNext(uint32_t q, uint64_t m) {
  if (q == 3) return (m & 4) ? 2 : 3;
  return SequenceNext(q, m);
}
// As above, but entering c after a starts over (a cycle 0 -> 1 -> 0).
uint32_t ResetNext(uint32_t q, uint64_t m) {
  if (q == 1 && (m & 4) && !(m & 2)) return 0;
  return SequenceNext(q, m);
}

// F((a | c) & F b), with a & c together killing the run from the start and from "seen a" but not from "seen c":
// 0 start, 1 seen a, 2 accepting, 3 seen c, 4 dead. On the scene, whose regions are apart, a & c never holds, so
// states 1 and 3 cannot be told apart there, though the DFA's minimisation (over every letter) must keep both.
uint32_t TwinStatesNext(uint32_t q, uint64_t m) {
  const bool a = m & 1, b = m & 2, c = m & 4;
  if (q == 2 || q == 4) return q;
  if (a && c && q != 3) return 4;
  if (q == 0) return (a || c) ? (b ? 2 : a ? 1 : 3) : 0;
  return b ? 2 : q;
}
// As TwinStatesNext, but c after a and a after c swap states 1 and 3: a cycle, inside their one class.
uint32_t TwinCycleNext(uint32_t q, uint64_t m) {
  const bool a = m & 1, b = m & 2, c = m & 4;
  if (!b && !(a && c)) {
    if (q == 1 && c) return 3;
    if (q == 3 && a) return 1;
  }
  return TwinStatesNext(q, m);
}

struct Built {
  SyntheticScene scene = Scene();
  ProductGraph graph;
  AutomatonTable automaton;
  std::unique_ptr<DistanceFields> fields;
  std::unique_ptr<LtlHeuristic> h;
};

std::unique_ptr<Built> Build(uint32_t (*next)(uint32_t, uint64_t), const LtlHeuristicOptions& options,
                             uint32_t num_states = 3) {
  auto b = std::make_unique<Built>();
  b->graph = b->scene.Graph();
  const uint8_t acc[] = {0, 0, 1, 0, 0};  // state 2 accepts
  b->automaton = *MakeAutomatonTable(num_states, 0, std::span(acc, num_states), b->scene.label_mask, next);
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

// Where the tables are exact by construction the label abstraction never is the larger term (beyond rounding: its
// sums may come out an ulp above the table's): without it, h is the same on every reachable state, and no distance
// field is computed for it.
TEST(LtlProductFieldsTest, WithoutTheLabelAbstractionExactTablesGiveTheSameHAndNoField) {
  auto with = Build(SequenceNext, {});
  LtlHeuristicOptions rows_only;
  rows_only.label_abstraction = false;
  ASSERT_TRUE(LtlHeuristic::ExactByConstruction(with->automaton, with->graph.num_nodes(), rows_only));
  auto without = Build(SequenceNext, rows_only);
  ASSERT_TRUE(without->h->ExactOnEveryReachableState());
  EXPECT_TRUE(with->h->has_label_abstraction());
  EXPECT_FALSE(without->h->has_label_abstraction());
  EXPECT_EQ(without->fields->num_computed(), 0u);
  EXPECT_GT(with->fields->num_computed(), 0u);
  for (uint32_t v = 0; v < with->graph.num_nodes(); ++v) {
    for (uint32_t q = 0; q < 3; ++q) {
      const double rows = without->h->NodeValue(v, q), both = with->h->NodeValue(v, q);
      ASSERT_LE(rows, both) << "node " << v << " q " << q;
      ASSERT_GE(rows, both * (1 - 1e-12)) << "node " << v << " q " << q;
    }
  }
  ExpectConsistentAndAdmissible(*without);
  EXPECT_LT(without->h->MemoryBytes(), with->h->MemoryBytes());
}

TEST(LtlProductFieldsTest, ConsistentWithAnAutomatonCycle) {
  auto b = Build(ResetNext, {});
  ASSERT_TRUE(b->h->has_product_fields());
  ExpectConsistentAndAdmissible(*b);
}

TEST(LtlProductFieldsTest, ABudgetForSomeStatesOnlyBuildsNoTableAndStaysConsistent) {
  LtlHeuristicOptions one_row;
  one_row.product_fields_max_bytes = Scene().node_label.size() * sizeof(double);  // one field of the two needed
  for (auto next : {SequenceNext, ResetNext}) {
    auto b = Build(next, one_row);
    EXPECT_FALSE(b->h->has_product_fields());
    EXPECT_FALSE(b->h->HasProductField(0));
    EXPECT_FALSE(b->h->HasProductField(1));
    ExpectConsistentAndAdmissible(*b);
    LtlHeuristicOptions two_rows = one_row;
    two_rows.product_fields_max_bytes *= 2;
    EXPECT_TRUE(Build(next, two_rows)->h->has_product_fields());
  }
}

TEST(LtlProductFieldsTest, OneThreadGivesTheFieldsOfTwo) {
  LtlHeuristicOptions one_thread;
  one_thread.threads = 1;
  for (auto next : {SequenceNext, ResetNext}) {
    auto two = Build(next, {});
    auto one = Build(next, one_thread);
    for (uint32_t v = 0; v < two->graph.num_nodes(); ++v) {
      for (uint32_t q = 0; q < 2; ++q) ASSERT_EQ(one->h->NodeValue(v, q), two->h->NodeValue(v, q)) << v << " " << q;
    }
  }
}

TEST(LtlProductFieldsTest, NoFieldForAStateNoRunReaches) {
  auto b = Build(UnreachableStateNext, {}, 4);
  ASSERT_FALSE(b->automaton.dead[3]);
  EXPECT_TRUE(b->h->HasProductField(0));
  EXPECT_TRUE(b->h->HasProductField(1));
  EXPECT_FALSE(b->h->HasProductField(3));
  ExpectConsistentAndAdmissible(*b);  // state 3 included: the label abstraction alone, still consistent
}

// The exact cost-to-go J(v, q) of every product state by a plain Dijkstra backwards over the product (binary heap):
// 0 in an accepting state, else the least c(v, t) + J(t, Next(q, label(t))); +inf where no accepting state is
// reachable. Indexed [q * n + v].
std::vector<double> ExactProductCostToGo(const ProductGraph& g, const AutomatonTable& automaton) {
  const size_t n = g.num_nodes();
  const uint32_t nq = automaton.num_states;
  std::vector<std::vector<std::pair<uint32_t, double>>> into(n);  // into[t]: (u, c) for edges u -> t
  for (uint32_t u = 0; u < n; ++u) {
    for (uint64_t e = g.edge_offsets[u]; e < g.edge_offsets[u + 1]; ++e)
      into[g.edge_targets[e]].push_back({u, g.edge_costs[e]});
  }
  std::vector<double> j(static_cast<size_t>(nq) * n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, uint64_t>;  // (cost, q * n + v)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (uint32_t q = 0; q < nq; ++q) {
    if (!automaton.accepting[q]) continue;
    for (uint32_t v = 0; v < n; ++v) {
      j[q * n + v] = 0.0;
      heap.push({0.0, q * n + v});
    }
  }
  while (!heap.empty()) {
    const auto [d, s] = heap.top();
    heap.pop();
    if (d > j[s]) continue;
    const uint32_t t = static_cast<uint32_t>(s % n), tq = static_cast<uint32_t>(s / n);
    for (uint32_t q = 0; q < nq; ++q) {
      if (automaton.accepting[q] || automaton.Next(q, g.node_label[t]) != tq) continue;
      for (const auto& [u, c] : into[t]) {
        const uint64_t from = q * n + u;
        if (d + c < j[from]) {
          j[from] = d + c;
          heap.push({j[from], from});
        }
      }
    }
  }
  return j;
}

// Every (node, state) with a field holds the exact cost-to-go (h takes the field, the label abstraction being
// lower), on one thread and on two, with and without a region that kills the run, and with a state no run
// reaches: the seeds a row starts from carry different values (its successor's field) in node order, so a
// Dijkstra that took them out of order would leave values too high, and a planner trusting them as exact would
// call a longer path optimal.
TEST(LtlProductFieldsTest, FieldsEqualTheExactProductCostToGo) {
  struct Case {
    uint32_t (*next)(uint32_t, uint64_t);
    uint32_t num_states;
  };
  for (const Case c : {Case{SequenceNext, 3}, Case{SequenceAvoidNext, 4}, Case{UnreachableStateNext, 4}}) {
    for (const int threads : {1, 2}) {
      LtlHeuristicOptions options;
      options.threads = threads;
      auto b = Build(c.next, options, c.num_states);
      const std::vector<double> exact = ExactProductCostToGo(b->graph, b->automaton);
      const size_t n = b->graph.num_nodes();
      size_t checked = 0;
      for (uint32_t q = 0; q < c.num_states; ++q) {
        if (!b->h->HasProductField(q)) continue;
        for (uint32_t v = 0; v < n; ++v) {
          const double want = exact[q * n + v];
          const double got = b->h->NodeValue(v, q);
          if (std::isinf(want)) {
            ASSERT_TRUE(std::isinf(got)) << "node " << v << " q " << q << ": " << got << " vs +inf";
          } else {
            ASSERT_NEAR(got, want, 1e-9 * (1 + want)) << "node " << v << " q " << q << ", " << threads << " threads";
          }
          ++checked;
        }
      }
      EXPECT_GE(checked, 2 * n);  // states 0 and 1 at least
    }
  }
}

// A planner whose tables are exact builds its fields without label stretches: the same distances and first
// edges, no run ends (a jump then walks node by node).
TEST(LtlProductFieldsTest, FieldsWithoutLabelStretchesKeepTheirDistancesAndFirstEdges) {
  const SyntheticScene scene = Scene();
  const ProductGraph graph = scene.Graph();
  DistanceFields with(graph), without(graph);
  without.set_label_stretches(false);
  const int a = with.AddSource(scene.prop_nodes[0]), b = without.AddSource(scene.prop_nodes[0]);
  const DistanceField& full = with.Get(a);
  const DistanceField& lean = without.Get(b);
  EXPECT_EQ(full.run_end.size(), graph.num_nodes());
  EXPECT_TRUE(lean.run_end.empty());
  EXPECT_TRUE(std::equal(full.dist.begin(), full.dist.end(), lean.dist.begin(), lean.dist.end()));
  EXPECT_TRUE(std::equal(full.next_edge.begin(), full.next_edge.end(), lean.next_edge.begin(), lean.next_edge.end()));
}

// ExactOnEveryReachableState() is what lets a planner leave out its room and floor levels (every plan a walk), so
// it must hold only when it is true: every state a run reaches has a field, and each field is the exact
// cost-to-go — not under a budget that leaves a state without one, nor after passes over a cycle that stopped
// before converging.
TEST(LtlProductFieldsTest, ExactOnEveryReachableStateOnlyWhenEveryReachedStatesFieldIsTheCostToGo) {
  struct Case {
    uint32_t (*next)(uint32_t, uint64_t);
    uint32_t num_states;
    LtlHeuristicOptions options;
    bool exact;
    bool by_construction;  // known before building: acyclic, every reachable state within the budget
  };
  LtlHeuristicOptions one_thread, one_row, one_pass;
  one_thread.threads = 1;
  one_row.product_fields_max_bytes = Scene().node_label.size() * sizeof(double);
  one_pass.max_cycle_passes = 1;
  const Case cases[] = {{SequenceNext, 3, {}, true, true},         {SequenceNext, 3, one_thread, true, true},
                        {UnreachableStateNext, 4, {}, true, true}, {SequenceAvoidNext, 4, {}, true, true},
                        {ResetNext, 3, {}, true, false},  // a cycle whose passes converge: known only after
                        {SequenceNext, 3, one_row, false, false},  {ResetNext, 3, one_pass, false, false}};
  for (const Case& c : cases) {
    auto b = Build(c.next, c.options, c.num_states);
    EXPECT_EQ(b->h->ExactOnEveryReachableState(), c.exact) << "case " << (&c - cases);
    EXPECT_EQ(LtlHeuristic::ExactByConstruction(b->automaton, b->graph.num_nodes(), c.options), c.by_construction)
        << "case " << (&c - cases);
    if (!b->h->ExactOnEveryReachableState()) continue;
    const std::vector<double> exact = ExactProductCostToGo(b->graph, b->automaton);
    const size_t n = b->graph.num_nodes();
    for (uint32_t q = 0; q < 2; ++q) {  // states 0 and 1: the reachable ones that do not accept
      ASSERT_TRUE(b->h->HasProductField(q)) << "case " << (&c - cases) << " q " << q;
      for (uint32_t v = 0; v < n; ++v) {
        const double want = exact[q * n + v], got = b->h->NodeValue(v, q);
        if (std::isinf(want)) {
          ASSERT_TRUE(std::isinf(got)) << "case " << (&c - cases) << " node " << v << " q " << q;
        } else {
          ASSERT_NEAR(got, want, 1e-9 * (1 + want)) << "case " << (&c - cases) << " node " << v << " q " << q;
        }
      }
    }
  }
}

// The classes are those of the labels that occur: with a node where a & c hold at once, states 1 and 3 of
// TwinStatesNext part.
TEST(AutomatonCostClassTest, MergesOnlyStatesTheOccurringLabelsCannotTellApart) {
  const uint8_t acc[] = {0, 0, 1, 0, 0};
  const std::vector<uint64_t> apart = {0, 1, 2, 4}, together = {0, 1, 2, 4, 5};
  const AutomatonTable on_scene = *MakeAutomatonTable(5, 0, acc, apart, TwinStatesNext);
  EXPECT_EQ(on_scene.cost_class[1], on_scene.cost_class[3]);
  EXPECT_NE(on_scene.cost_class[0], on_scene.cost_class[1]);
  EXPECT_NE(on_scene.cost_class[2], on_scene.cost_class[1]);
  EXPECT_NE(on_scene.cost_class[4], on_scene.cost_class[1]);
  const AutomatonTable with_both = *MakeAutomatonTable(5, 0, acc, together, TwinStatesNext);
  EXPECT_NE(with_both.cost_class[1], with_both.cost_class[3]);
  // Every dead state in one class, every accepting one in one class, whatever their transitions.
  const uint8_t two_accepting[] = {0, 0, 1, 1, 0};
  const AutomatonTable merged = *MakeAutomatonTable(5, 0, two_accepting, apart, TwinStatesNext);
  EXPECT_EQ(merged.cost_class[2], merged.cost_class[3]);
  // Over its work budget the refinement merges nothing it has not proven: each live state alone.
  const AutomatonTable cut = *MakeAutomatonTable(5, 0, acc, apart, TwinStatesNext, /*max_refinement_work=*/10);
  EXPECT_NE(cut.cost_class[1], cut.cost_class[3]);
  EXPECT_NE(cut.cost_class[0], cut.cost_class[1]);
  for (uint32_t q = 0; q < 5; ++q) EXPECT_LT(cut.cost_class[q], 5u);
}

// States the scene's labels cannot tell apart share one field, which is their exact cost-to-go, on one thread and
// on two; a cycle inside their class leaves the automaton acyclic for the fields, so exact by construction.
TEST(LtlProductFieldsTest, StatesTheSceneCannotTellApartShareOneExactField) {
  for (auto next : {TwinStatesNext, TwinCycleNext}) {
    for (const int threads : {1, 2}) {
      LtlHeuristicOptions options;
      options.threads = threads;
      auto b = Build(next, options, 5);
      ASSERT_EQ(b->automaton.cost_class[1], b->automaton.cost_class[3]);
      EXPECT_EQ(b->h->num_product_fields(), 2u);  // states 0 and {1, 3}
      EXPECT_TRUE(LtlHeuristic::ExactByConstruction(b->automaton, b->graph.num_nodes(), options));
      EXPECT_TRUE(b->h->ExactOnEveryReachableState());
      const std::vector<double> exact = ExactProductCostToGo(b->graph, b->automaton);
      const size_t n = b->graph.num_nodes();
      for (uint32_t q : {0u, 1u, 3u}) {
        ASSERT_TRUE(b->h->HasProductField(q)) << "q " << q;
        for (uint32_t v = 0; v < n; ++v) {
          const double want = exact[q * n + v], got = b->h->NodeValue(v, q);
          if (std::isinf(want)) {
            ASSERT_TRUE(std::isinf(got)) << "node " << v << " q " << q;
          } else {
            ASSERT_NEAR(got, want, 1e-9 * (1 + want)) << "node " << v << " q " << q << ", " << threads << " threads";
          }
        }
      }
      ExpectConsistentAndAdmissible(*b);
    }
  }
}

// Plain Dijkstra toward the seeds over reversed edges with a binary heap; a node with passable[v] == 0 takes no
// value from a neighbour.
std::vector<double> ReferenceSeededDistances(const ProductGraph& g, const std::vector<uint32_t>& nodes,
                                             const std::vector<double>& values, const std::vector<uint8_t>& passable) {
  const size_t n = g.num_nodes();
  std::vector<std::vector<std::pair<uint32_t, double>>> into(n);  // into[t]: (u, c) for edges u -> t
  for (uint32_t u = 0; u < n; ++u) {
    for (uint64_t e = g.edge_offsets[u]; e < g.edge_offsets[u + 1]; ++e)
      into[g.edge_targets[e]].push_back({u, g.edge_costs[e]});
  }
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (values[i] < d[nodes[i]]) {
      d[nodes[i]] = values[i];
      heap.push({values[i], nodes[i]});
    }
  }
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > d[v]) continue;
    for (const auto& [u, c] : into[v]) {
      if (passable[u] && dv + c < d[u]) {
        d[u] = dv + c;
        heap.push({d[u], u});
      }
    }
  }
  return d;
}

// Equal up to the rounding of sums taken in another order; +inf only as +inf.
bool SameDistance(double a, double b) {
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::abs(a - b) <= 1e-12 * (1 + std::abs(b));
}

// Seeds in shuffled order with values spread over few buckets (the counting sort) and over far more buckets than
// seeds (the comparison sort), some nodes closed, against the plain Dijkstra.
TEST(SeededDistancesTest, MatchAPlainDijkstraForSeedsInAnyOrder) {
  const SyntheticScene scene = Scene();
  const ProductGraph graph = scene.Graph();
  const size_t n = graph.num_nodes();
  DistanceFields fields(graph);
  fields.PrepareReverse();
  DistanceFields::Workspace workspace;
  std::mt19937 rng(7);
  for (const double spread : {0.0, 3.0, 1e5}) {
    for (const size_t num_seeds : {size_t{1}, size_t{40}, size_t{400}}) {
      std::vector<uint8_t> passable(n, 1);
      for (uint32_t v = 0; v < n; ++v) passable[v] = rng() % 10 != 0;
      std::vector<uint32_t> nodes;
      std::vector<double> values;
      for (size_t i = 0; i < num_seeds; ++i) {
        const uint32_t v = static_cast<uint32_t>(rng() % n);
        passable[v] = 0;  // as in a cost-to-go row: a seed is where the state moves on
        nodes.push_back(v);
        values.push_back(spread * std::uniform_real_distribution<double>(0.0, 1.0)(rng));
      }
      const std::vector<double> expected = ReferenceSeededDistances(graph, nodes, values, passable);
      std::vector<double> gated(n);
      ASSERT_TRUE(fields.GatedSeededDistances(nodes, values, passable, gated.data(), nullptr, &workspace));
      const std::vector<uint8_t> open(n, 1);
      const std::vector<double> plain_expected = ReferenceSeededDistances(graph, nodes, values, open);
      std::vector<double> plain(n);
      ASSERT_TRUE(fields.SeededDistances(nodes, values, plain.data(), nullptr, &workspace));
      size_t reached = 0;
      for (uint32_t v = 0; v < n; ++v) {
        ASSERT_TRUE(SameDistance(gated[v], expected[v]))
            << "gated, node " << v << ": " << gated[v] << " vs " << expected[v];
        ASSERT_TRUE(SameDistance(plain[v], plain_expected[v]))
            << "plain, node " << v << ": " << plain[v] << " vs " << plain_expected[v];
        reached += std::isfinite(gated[v]) ? 1 : 0;
      }
      EXPECT_GT(reached, num_seeds) << "spread " << spread << ", " << num_seeds << " seeds";
    }
  }
}

}  // namespace
}  // namespace sgplan::plan
