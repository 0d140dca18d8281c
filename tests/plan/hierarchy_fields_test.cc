// Distance fields are built only where a plan may need them: a planner whose h_LTL tables are exact on every
// reachable automaton state by construction builds none (no label abstraction, no hierarchy level), and every plan
// is still the oracle's optimum, walked or searched on the exact tables alone; a planner without such tables builds
// the propositions' and the levels' fields up front, as before, and plans the same optima.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/plan/mission_planner.h"
#include "tests/plan/generated_mission.h"

namespace sgplan::plan {
namespace {

using Problem = testing::GeneratedMission;

// A generated two-floor building and "visit two objects in order": the first object, then the last, far apart.
std::unique_ptr<Problem> MakeProblem() {
  return testing::MakeGeneratedMission(scene::GeneratorParams::ForNodeCount(30000, 2, 11), [](const auto& scene) {
    const auto objects = scene.objects();
    return absl::StrCat("F (reach(object_", scene.entity(objects.front()).id, ") & F reach(object_",
                        scene.entity(objects.back()).id, "))");
  });
}

std::unique_ptr<MissionPlanner> Create(const Problem& p, const MissionPlannerOptions& options) {
  auto planner = MissionPlanner::Create(p.scene, p.labeling, p.props, p.dfa, nullptr, options);
  EXPECT_TRUE(planner.ok()) << planner.status();
  return planner.ok() ? *std::move(planner) : nullptr;
}

// Plans from a spread of starts, walked and searched, and checks each against the oracle.
void ExpectOracleOptima(MissionPlanner& planner, const Problem& p) {
  int feasible = 0;
  for (scene::NodeIndex start = 0; start < p.scene.num_nodes(); start += p.scene.num_nodes() / 5) {
    const OracleResult oracle = planner.SolveWithOracle(start);
    if (!oracle.feasible) continue;
    ++feasible;
    for (const bool walk : {true, false}) {
      PlanOptions options;
      options.walk_cost_to_go = walk;
      auto outcome = planner.Plan(start, options, nullptr);
      ASSERT_TRUE(outcome.ok()) << outcome.status();
      EXPECT_EQ(outcome->status, search::SearchStatus::kOptimal) << "start " << start << " walk " << walk;
      EXPECT_NEAR(outcome->best.cost, oracle.cost, 1e-9 * oracle.cost) << "start " << start << " walk " << walk;
    }
  }
  EXPECT_GE(feasible, 3);
}

TEST(HierarchyFieldsTest, ExactTablesLeaveEveryDistanceFieldUnbuilt) {
  const auto p = MakeProblem();
  const auto planner = Create(*p, MissionPlannerOptions{});
  ASSERT_NE(planner, nullptr);
  ASSERT_TRUE(planner->ltl_heuristic().ExactOnEveryReachableState());
  EXPECT_FALSE(planner->ltl_heuristic().has_label_abstraction());
  // Neither the two propositions' fields nor the rooms' and floors' they lie in.
  EXPECT_EQ(planner->preprocess_stats().fields_computed, 0u);
  ExpectOracleOptima(*planner, *p);
  EXPECT_EQ(planner->preprocess_stats().fields_computed, 0u);  // no plan built one either, walked or searched
}

TEST(HierarchyFieldsTest, WithoutExactTablesTheLevelsFieldsAreBuiltUpFront) {
  const auto p = MakeProblem();
  MissionPlannerOptions no_tables;
  no_tables.ltl.product_fields_max_bytes = 0;  // the label abstraction alone: plans search
  const auto planner = Create(*p, no_tables);
  ASSERT_NE(planner, nullptr);
  // Two propositions, at least one room and one floor each (the objects are on different floors).
  EXPECT_GE(planner->preprocess_stats().fields_computed, 2u + 2u + 2u);
  ExpectOracleOptima(*planner, *p);
}

}  // namespace
}  // namespace sgplan::plan
