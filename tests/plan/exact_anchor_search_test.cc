// A search over h_LTL tables that are exact on every reachable automaton state runs the anchor alone, in every
// configuration: its own order goes straight down to the optimum, and an h_LLM queue could only add expansions.
// The guide here says "nothing left to do" in every room and state (h_LLM = 0), the worst a guide can mislead:
// with the tables over their budget the same planner does run that queue, so the check can tell. So does a planner
// whose tables are inherited from an earlier scene version, which are exact only where nothing changed.
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/guide/guide_table.h"
#include "core/plan/mission_planner.h"
#include "tests/plan/generated_mission.h"

namespace sgplan::plan {
namespace {

using Problem = testing::GeneratedMission;

// Any order, three objects on a generated two-floor building.
std::unique_ptr<Problem> MakeProblem() {
  return testing::MakeGeneratedMission(scene::GeneratorParams::ForNodeCount(30000, 2, 5), [](const auto& scene) {
    const auto objects = scene.objects();
    auto reach = [&](size_t i) { return absl::StrCat("F reach(object_", scene.entity(objects[i]).id, ")"); };
    return absl::StrCat(reach(0), " & ", reach(objects.size() / 2), " & ", reach(objects.size() - 1));
  });
}

guide::GuideTable NothingLeftEverywhere(const Problem& p) {
  guide::GuideTable table;
  for (scene::EntityIndex room : p.scene.rooms()) {
    for (uint32_t q = 0; q < p.dfa.num_states(); ++q) {
      table.Set(static_cast<int64_t>(p.scene.entity(room).id), static_cast<int32_t>(q), guide::Guide{});
    }
  }
  return table;
}

absl::StatusOr<PlanOutcome> Search(MissionPlanner& planner, scene::NodeIndex start, PlannerConfig config) {
  PlanOptions options;
  options.config = config;
  options.walk_cost_to_go = false;
  return planner.Plan(start, options, nullptr);
}

TEST(ExactAnchorSearchTest, OnExactTablesAllSearchesWithTheAnchorAloneAsAStarDoes) {
  const auto p = MakeProblem();
  const guide::GuideTable guide = NothingLeftEverywhere(*p);
  auto planner = MissionPlanner::Create(p->scene, p->labeling, p->props, p->dfa, &guide, MissionPlannerOptions{});
  ASSERT_TRUE(planner.ok()) << planner.status();
  ASSERT_TRUE((*planner)->ltl_heuristic().ExactOnEveryReachableState());
  int feasible = 0;
  for (scene::NodeIndex start = 0; start < p->scene.num_nodes(); start += p->scene.num_nodes() / 4) {
    const OracleResult oracle = (*planner)->SolveWithOracle(start);
    if (!oracle.feasible) continue;
    ++feasible;
    auto all = Search(**planner, start, PlannerConfig::kAll);
    auto astar = Search(**planner, start, PlannerConfig::kAStar);
    ASSERT_TRUE(all.ok() && astar.ok());
    EXPECT_EQ(all->status, search::SearchStatus::kOptimal) << "start " << start;
    EXPECT_NEAR(all->best.cost, oracle.cost, 1e-9 * oracle.cost) << "start " << start;
    EXPECT_EQ(all->stats.queue_expansions.size(), 1u) << "start " << start << ": the anchor alone";
    EXPECT_EQ(all->stats.expansions, astar->stats.expansions) << "start " << start;
    EXPECT_LT(all->stats.expansions, oracle.settled / 20) << "start " << start;
  }
  EXPECT_GE(feasible, 3);
}

TEST(ExactAnchorSearchTest, WithoutExactTablesAllRunsItsLlmQueue) {
  const auto p = MakeProblem();
  const guide::GuideTable guide = NothingLeftEverywhere(*p);
  MissionPlannerOptions no_tables;
  no_tables.ltl.product_fields_max_bytes = 0;
  auto planner = MissionPlanner::Create(p->scene, p->labeling, p->props, p->dfa, &guide, no_tables);
  ASSERT_TRUE(planner.ok()) << planner.status();
  ASSERT_FALSE((*planner)->ltl_heuristic().ExactOnEveryReachableState());
  const OracleResult oracle = (*planner)->SolveWithOracle(0);
  ASSERT_TRUE(oracle.feasible);
  auto all = Search(**planner, 0, PlannerConfig::kAll);
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_NEAR(all->best.cost, oracle.cost, 1e-9 * oracle.cost);
  ASSERT_GT(all->stats.queue_expansions.size(), 1u);
  uint64_t inadmissible = 0;
  for (size_t q = 1; q < all->stats.queue_expansions.size(); ++q) inadmissible += all->stats.queue_expansions[q];
  EXPECT_GT(inadmissible, 0u);
}

// Bounds inherited from a planner of an earlier scene version (MissionPlannerOptions::lower_bounds) are exact
// only where nothing changed: a search over them keeps its h_LLM queue, as over any bound that is not exact.
TEST(ExactAnchorSearchTest, OverInheritedBoundsAllRunsItsLlmQueue) {
  const auto p = MakeProblem();
  const guide::GuideTable guide = NothingLeftEverywhere(*p);
  auto built = MissionPlanner::Create(p->scene, p->labeling, p->props, p->dfa, &guide, MissionPlannerOptions{});
  ASSERT_TRUE(built.ok()) << built.status();
  ASSERT_TRUE((*built)->ltl_heuristic().ExactOnEveryReachableState());
  MissionPlannerOptions inherit;
  inherit.lower_bounds = (*built)->shared_ltl_heuristic();
  auto planner = MissionPlanner::Create(p->scene, p->labeling, p->props, p->dfa, &guide, inherit);
  ASSERT_TRUE(planner.ok()) << planner.status();
  ASSERT_TRUE((*planner)->preprocess_stats().inherited_lower_bounds);
  const OracleResult oracle = (*planner)->SolveWithOracle(0);
  ASSERT_TRUE(oracle.feasible);
  auto all = Search(**planner, 0, PlannerConfig::kAll);
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_NEAR(all->best.cost, oracle.cost, 1e-9 * oracle.cost);
  EXPECT_EQ(all->stats.queue_expansions.size(), 2u) << "the anchor and occupancy/llm (no fields: no level)";
}

}  // namespace
}  // namespace sgplan::plan
