// AMRA* on a synthetic grid mission: every configuration ends at the Dijkstra oracle's optimum, the stream of
// solutions is valid, monotone and within its proven bounds, h_LTL is consistent on every edge, and
// cancellation, infeasibility and time limits end the search with the matching status.
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"

#include "core/plan/dijkstra_oracle.h"
#include "core/plan/distance_fields.h"
#include "core/plan/llm_heuristic.h"
#include "core/plan/ltl_heuristic.h"
#include "core/plan/path_validator.h"
#include "core/plan/planner_config.h"
#include "core/plan/product_domain.h"
#include "core/search/amra_star.h"
#include "tests/plan/synthetic_scene.h"

namespace sgplan::plan {
namespace {

using testing::MakeGridScene;
using testing::Rect;
using testing::SyntheticScene;

// 40 x 60 grid; a wall down the middle with two gaps; a (top right), b (bottom left), c (a band next to the
// lower gap that the mission forbids).
SyntheticScene MissionScene(bool wall_off_b = false) {
  std::vector<Rect> walls = {{0, 30, 14, 30}, {17, 30, 30, 30}, {34, 30, 39, 30}};
  if (wall_off_b) {
    walls.push_back({28, 0, 28, 12});
    walls.push_back({28, 12, 39, 12});
  }
  const std::vector<Rect> regions = {{2, 50, 6, 56}, {33, 2, 37, 8}, {29, 26, 33, 34}};
  return MakeGridScene(40, 60, walls, regions);
}

struct Fixture {
  SyntheticScene scene;
  ProductGraph graph;
  AutomatonTable automaton;
  std::unique_ptr<DistanceFields> fields;
  std::vector<int> prop_fields;
  std::unique_ptr<LtlHeuristic> ltl;
  std::unique_ptr<LlmHeuristic> llm;
  std::unique_ptr<ProductDomain> domain;
  std::vector<Eigen::Vector3d> positions;

  explicit Fixture(SyntheticScene s, LabelDistance mode = LabelDistance::kPerProposition, bool product_fields = true)
      : scene(std::move(s)) {
    graph = scene.Graph();
    EXPECT_TRUE(graph.Validate().ok());
    automaton = testing::SequenceAvoidTable(scene);
    fields = std::make_unique<DistanceFields>(graph);
    for (const auto& nodes : scene.prop_nodes) prop_fields.push_back(fields->AddSource(nodes));
    LtlHeuristicOptions options;
    options.product_fields = product_fields;
    // Cell centres 0.1 apart, as the edge costs assume: straight lines are exact lower bounds.
    positions.resize(graph.num_nodes());
    for (int r = 0; r < scene.rows; ++r) {
      for (int c = 0; c < scene.cols; ++c) {
        if (scene.cell_node[r * scene.cols + c] >= 0) positions[scene.Node(r, c)] = {0.1 * r, 0.1 * c, 0.0};
      }
    }
    options.position = [this](uint32_t v) { return positions[v]; };
    ltl = *LtlHeuristic::Build(graph, automaton, scene.label_mask, prop_fields, mode, *fields, options);
    // Guide costs per (quadrant, q): a made-up but informative guess.
    std::vector<double> guide(4 * automaton.num_states, std::nan(""));
    for (int room = 0; room < 4; ++room) {
      guide[room * 4 + 0] = 9.0 - room;
      guide[room * 4 + 1] = 4.0 + room;
    }
    llm = std::make_unique<LlmHeuristic>(scene.node_room, guide, automaton, ltl.get());
    std::vector<HierarchyLevel> levels(2);
    levels[0].name = "object";
    levels[0].member.assign(graph.num_nodes(), 0);
    for (int p = 0; p < 2; ++p) {
      for (uint32_t v : scene.prop_nodes[p]) levels[0].member[v] = 1;
      levels[0].targets.push_back(prop_fields[p]);
    }
    levels[1].name = "room";
    std::vector<std::vector<uint32_t>> rooms(4);
    for (uint32_t v = 0; v < graph.num_nodes(); ++v) rooms[scene.node_room[v]].push_back(v);
    for (auto& r : rooms) levels[1].targets.push_back(fields->AddSource(std::move(r)));
    domain = std::make_unique<ProductDomain>(graph, automaton, *fields, std::move(levels));
  }

  ValidatorInputs Validator() const {
    ValidatorInputs in;
    in.edge_offsets = scene.offsets;
    in.edge_targets = scene.targets;
    in.edge_costs = scene.costs;
    in.node_mask = [this](uint32_t v) { return scene.node_mask[v]; };
    in.next = testing::SequenceAvoidNext;
    in.accepting = [](uint32_t q) { return q == 2; };
    in.initial = 0;
    return in;
  }

  search::StateId Start(uint32_t node) const {
    return domain->Encode(node, automaton.Next(automaton.initial, graph.node_label[node]));
  }

  // A search without the LLM queue that starts very inflated and decays slowly, so it streams a first solution
  // long before it could prove it optimal: the point at which the stop tests cancel or run out of time.
  search::SearchOptions SlowlyDecayingSearch() const {
    search::SearchOptions opt;
    opt.anchor_heuristic = ltl.get();
    opt.queues = QueuesFor(PlannerConfig::kNoLlm, *domain, ltl.get(), nullptr);
    opt.w1 = 50;
    opt.w1_decay = 0.9;
    return opt;
  }
};

TEST(AmraStarSyntheticTest, EveryConfigurationReachesTheOracleOptimumWithAValidMonotoneStream) {
  Fixture f(MissionScene());
  const uint32_t start = f.scene.Node(20, 3);
  const OracleResult oracle = SolveWithDijkstra(f.graph, f.automaton, start);
  ASSERT_TRUE(oracle.feasible);
  ASSERT_TRUE(ValidatePath(f.Validator(), oracle.path_nodes, oracle.cost, oracle.path_states).ok());
  for (PlannerConfig config : kAllPlannerConfigs) {
    SCOPED_TRACE(std::string(PlannerConfigName(config)));
    search::SearchOptions opt;
    opt.anchor_heuristic = f.ltl.get();
    opt.queues = QueuesFor(config, *f.domain, f.ltl.get(), f.llm.get());
    search::AmraStar amra(*f.domain, opt);
    std::vector<search::SearchSolution> stream;
    auto result = amra.Run(f.Start(start), [&](const search::SearchSolution& s) { stream.push_back(s); });
    ASSERT_TRUE(result.ok()) << result.status();
    EXPECT_EQ(result->status, search::SearchStatus::kOptimal);
    ASSERT_FALSE(stream.empty());
    EXPECT_NEAR(stream.back().cost, oracle.cost, 1e-9 * oracle.cost);
    EXPECT_EQ(stream.back().bound, 1.0);
    for (size_t i = 0; i < stream.size(); ++i) {
      const auto path = f.domain->ToNodePath(stream[i].states, stream[i].actions);
      EXPECT_TRUE(ValidatePath(f.Validator(), path.nodes, stream[i].cost, path.states).ok())
          << ValidatePath(f.Validator(), path.nodes, stream[i].cost, path.states);
      EXPECT_LE(stream[i].cost, stream[i].bound * oracle.cost * (1 + 1e-12));
      if (i > 0) {
        EXPECT_LE(stream[i].cost, stream[i - 1].cost);
      }
    }
    if (config != PlannerConfig::kAStar) {
      EXPECT_GT(result->stats.queue_expansions.size(), 1u);
    }
  }
}

TEST(AmraStarSyntheticTest, LtlHeuristicIsConsistentOnEveryEdgeAndAdmissibleAtTheStart) {
  for (const auto& [mode, product_fields] :
       std::vector<std::pair<LabelDistance, bool>>{{LabelDistance::kPerProposition, true},
                                                   {LabelDistance::kPerLabel, true},
                                                   {LabelDistance::kEuclidean, true},
                                                   {LabelDistance::kPerProposition, false},
                                                   {LabelDistance::kEuclidean, false}}) {
    SCOPED_TRACE(absl::StrCat("label distance ", static_cast<int>(mode), ", per-state fields ", product_fields));
    Fixture f(MissionScene(), mode, product_fields);
    size_t checked = 0;
    for (uint32_t v = 0; v < f.graph.num_nodes(); ++v) {
      for (uint32_t q = 0; q < f.automaton.num_states; ++q) {
        if (f.automaton.dead[q]) continue;
        const double h = f.ltl->NodeValue(v, q);
        if (f.automaton.accepting[q]) {
          EXPECT_EQ(h, 0.0);
        }
        for (uint64_t e = f.graph.edge_offsets[v]; e < f.graph.edge_offsets[v + 1]; ++e) {
          const uint32_t t = f.graph.edge_targets[e];
          const uint32_t tq = f.automaton.Next(q, f.graph.node_label[t]);
          if (f.automaton.dead[tq]) continue;
          ASSERT_LE(h, f.graph.edge_costs[e] + f.ltl->NodeValue(t, tq)) << "node " << v << " q " << q;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 10000u);
    const uint32_t start = f.scene.Node(20, 3);
    const OracleResult oracle = SolveWithDijkstra(f.graph, f.automaton, start);
    const double h0 = f.ltl->Value(f.Start(start));
    EXPECT_LE(h0, oracle.cost);
    EXPECT_GT(h0, 0.5 * oracle.cost);  // informative, not trivially zero
  }
}

TEST(AmraStarSyntheticTest, EuclideanLabelDistancesBoundGeodesicOnesFromBelow) {
  // The label abstraction alone: with the per-state fields both reach the same (tighter) values.
  Fixture geodesic(MissionScene(), LabelDistance::kPerProposition, false);
  Fixture euclidean(MissionScene(), LabelDistance::kEuclidean, false);
  size_t weaker = 0;
  for (uint32_t v = 0; v < geodesic.graph.num_nodes(); ++v) {
    for (uint32_t q = 0; q < geodesic.automaton.num_states; ++q) {
      if (geodesic.automaton.dead[q]) continue;
      const double g = geodesic.ltl->NodeValue(v, q), e = euclidean.ltl->NodeValue(v, q);
      ASSERT_LE(e, g * (1 + 1e-12)) << "node " << v << " q " << q;
      weaker += e < g * (1 - 1e-9);
    }
  }
  EXPECT_GT(weaker, 0u);  // the wall makes straight lines shorter somewhere
}

TEST(AmraStarSyntheticTest, PerLabelDistancesAreAtLeastAsStrongAsPerProposition) {
  Fixture by_prop(MissionScene(), LabelDistance::kPerProposition);
  Fixture by_label(MissionScene(), LabelDistance::kPerLabel);
  for (uint32_t v = 0; v < by_prop.graph.num_nodes(); v += 7) {
    for (uint32_t q = 0; q < 3; ++q) EXPECT_GE(by_label.ltl->NodeValue(v, q), by_prop.ltl->NodeValue(v, q) - 1e-9);
  }
}

TEST(AmraStarSyntheticTest, WalledOffGoalIsInfeasible) {
  Fixture f(MissionScene(/*wall_off_b=*/true));
  const uint32_t start = f.scene.Node(20, 3);
  EXPECT_FALSE(SolveWithDijkstra(f.graph, f.automaton, start).feasible);
  search::SearchOptions opt;
  opt.anchor_heuristic = f.ltl.get();
  opt.queues = QueuesFor(PlannerConfig::kAll, *f.domain, f.ltl.get(), f.llm.get());
  search::AmraStar amra(*f.domain, opt);
  auto result = amra.Run(f.Start(start), nullptr);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->status, search::SearchStatus::kInfeasible);
  EXPECT_FALSE(result->has_solution);
}

// The interruption tests need a first solution that is not yet proven optimal: with h_LTL's exact per-state tables
// the first one is, so they search with the straight-line label abstraction alone.
TEST(AmraStarSyntheticTest, CancellationFromTheCallbackStopsWithTheBestSolution) {
  Fixture f(MissionScene(), LabelDistance::kEuclidean, /*product_fields=*/false);
  std::atomic<bool> cancel{false};
  const common::Interrupt stop(&cancel, 0);
  search::AmraStar amra(*f.domain, f.SlowlyDecayingSearch());
  int calls = 0;
  auto result = amra.Run(
      f.Start(f.scene.Node(20, 3)),
      [&](const search::SearchSolution&) {
        ++calls;
        cancel = true;
      },
      &stop);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->status, search::SearchStatus::kCancelled);
  EXPECT_TRUE(result->has_solution);
  EXPECT_EQ(calls, 1);
}

TEST(AmraStarSyntheticTest, ADeadlineStopsTheSearchByItselfEvenWhenTheCancelFlagArrivesWithIt) {
  // A caller's deadline is the search's own: once it passed, the next poll stops the search as TIME_LIMIT with
  // the best solution so far, although the cancellation the same deadline raises elsewhere arrived with it.
  Fixture f(MissionScene(), LabelDistance::kEuclidean, /*product_fields=*/false);
  std::atomic<bool> cancel{false};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  const common::Interrupt stop(&cancel, 0, deadline);
  search::AmraStar amra(*f.domain, f.SlowlyDecayingSearch());
  std::vector<double> streamed;
  auto result = amra.Run(
      f.Start(f.scene.Node(20, 3)),
      [&](const search::SearchSolution& s) {
        streamed.push_back(s.cost);
        std::this_thread::sleep_until(deadline + std::chrono::milliseconds(1));
        cancel = true;
      },
      &stop);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->status, search::SearchStatus::kTimeLimit);
  ASSERT_TRUE(result->has_solution);
  ASSERT_EQ(streamed.size(), 1u);
  EXPECT_EQ(result->best.cost, streamed.front());
  EXPECT_GT(result->best.bound, 1.0);
}

TEST(AmraStarSyntheticTest, TheTablesGoToTheCallerWholeAndAreFreedWhenItSays) {
  Fixture f(MissionScene());
  search::SearchOptions opt;
  opt.anchor_heuristic = f.ltl.get();
  opt.queues = QueuesFor(PlannerConfig::kAll, *f.domain, f.ltl.get(), f.llm.get());
  search::AmraStar amra(*f.domain, opt);
  auto result = amra.Run(f.Start(f.scene.Node(20, 3)), nullptr);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result->status, search::SearchStatus::kOptimal);
  ASSERT_GT(result->stats.states_stored, 0u);

  search::SearchTables tables = amra.TakeTables();
  EXPECT_EQ(tables.slots.size(), result->stats.states_stored);
  EXPECT_TRUE(tables.slot_of.ok());
  EXPECT_EQ(tables.MemoryBytes(), result->stats.memory_bytes);
  // Every stored state is found through the state table the caller now holds; the search keeps nothing.
  for (uint32_t i = 0; i < tables.slots.size(); ++i) EXPECT_EQ(tables.slot_of[tables.slots[i].state], i + 1);
  uint64_t left = 0;
  amra.ForEachStored([&](search::StateId, double) { ++left; });
  EXPECT_EQ(left, 0u);

  tables.Release();
  EXPECT_FALSE(tables.slot_of.ok());
  EXPECT_EQ(tables.MemoryBytes(), 0u);
}

TEST(AmraStarSyntheticTest, ExpansionLimitEndsWithTimeLimitStatus) {
  Fixture f(MissionScene());
  search::SearchOptions opt;
  opt.anchor_heuristic = f.ltl.get();
  opt.w1 = 1.0;
  opt.max_expansions = 50;
  search::AmraStar amra(*f.domain, opt);
  auto result = amra.Run(f.Start(f.scene.Node(20, 3)), nullptr);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->status, search::SearchStatus::kTimeLimit);
  EXPECT_LE(result->stats.expansions, 50u + 16u);
}

TEST(AmraStarSyntheticTest, InvalidOptionsAreRejectedNamingTheField) {
  Fixture f(MissionScene());
  search::SearchOptions opt;
  opt.anchor_heuristic = f.ltl.get();
  opt.w1 = 0.5;
  search::AmraStar amra(*f.domain, opt);
  auto result = amra.Run(0, nullptr);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("w1"), std::string::npos);
}

}  // namespace
}  // namespace sgplan::plan
