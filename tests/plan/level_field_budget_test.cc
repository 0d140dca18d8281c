// The room and floor levels' distance fields are built within MissionPlannerOptions::level_fields_max_bytes:
// - under the default budget a search over a small building runs its room and floor queues;
// - with the budget one byte short of those fields (|V| * 16 bytes each: distance, first edge, label stretch) the
//   planner leaves both levels out, says how many fields it left out, and builds that many fewer;
// - with the budget exactly their size it builds them all;
// - the optimum is the oracle's either way.
// h_LTL's tables are off here: over exact tables a search needs no level, and none is built.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/plan/mission_planner.h"
#include "tests/plan/generated_mission.h"

namespace sgplan::plan {
namespace {

using Problem = testing::GeneratedMission;

constexpr size_t kLevelFieldBytesPerNode = 16;

// Two objects, first and last of a generated two-floor building: their rooms and floors are the levels' targets.
std::unique_ptr<Problem> MakeProblem() {
  return testing::MakeGeneratedMission(scene::GeneratorParams::ForNodeCount(20000, 2, 4), [](const auto& scene) {
    const auto objects = scene.objects();
    auto reach = [&](size_t i) { return absl::StrCat("F reach(object_", scene.entity(objects[i]).id, ")"); };
    return absl::StrCat(reach(0), " & ", reach(objects.size() - 1));
  });
}

std::unique_ptr<MissionPlanner> CreateWithLevelBudget(const Problem& p, size_t level_bytes) {
  MissionPlannerOptions options;
  options.ltl.product_fields_max_bytes = 0;
  options.level_fields_max_bytes = level_bytes;
  auto planner = MissionPlanner::Create(p.scene, p.labeling, p.props, p.dfa, nullptr, options);
  EXPECT_TRUE(planner.ok()) << planner.status();
  return planner.ok() ? *std::move(planner) : nullptr;
}

bool HasQueueOfLevel(const PlanOutcome& outcome, const std::string& level) {
  const auto& names = outcome.best.queue_names;
  return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return absl::StartsWith(n, level); });
}

PlanOutcome PlanOptimum(MissionPlanner& planner, scene::NodeIndex start) {
  PlanOptions options;
  options.config = PlannerConfig::kNoLlm;
  options.walk_cost_to_go = false;  // a walk runs no queue: search, to see the levels' queues
  auto outcome = planner.Plan(start, options, nullptr);
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  return outcome.ok() ? *std::move(outcome) : PlanOutcome{};
}

TEST(LevelFieldBudgetTest, TheDefaultBudgetKeepsTheRoomAndFloorLevelsOfASmallBuilding) {
  const auto p = MakeProblem();
  auto planner = CreateWithLevelBudget(*p, MissionPlannerOptions{}.level_fields_max_bytes);
  ASSERT_NE(planner, nullptr);
  EXPECT_EQ(planner->preprocess_stats().level_fields_left_out, 0u);
  const PlanOutcome outcome = PlanOptimum(*planner, 0);
  ASSERT_EQ(outcome.status, search::SearchStatus::kOptimal) << outcome.reason;
  EXPECT_TRUE(HasQueueOfLevel(outcome, "room/"));
  EXPECT_TRUE(HasQueueOfLevel(outcome, "floor/"));
}

TEST(LevelFieldBudgetTest, ABudgetOneByteShortLeavesBothLevelsOutAndTheOptimumStays) {
  const auto p = MakeProblem();
  auto none = CreateWithLevelBudget(*p, 0);
  ASSERT_NE(none, nullptr);
  const size_t left_out = none->preprocess_stats().level_fields_left_out;
  ASSERT_GE(left_out, 3u) << "two rooms and two floors, some possibly shared";
  const size_t exact_bytes = left_out * p->scene.num_nodes() * kLevelFieldBytesPerNode;

  auto short_by_one = CreateWithLevelBudget(*p, exact_bytes - 1);
  auto exact = CreateWithLevelBudget(*p, exact_bytes);
  ASSERT_NE(short_by_one, nullptr);
  ASSERT_NE(exact, nullptr);
  EXPECT_EQ(short_by_one->preprocess_stats().level_fields_left_out, left_out);
  EXPECT_EQ(exact->preprocess_stats().level_fields_left_out, 0u);
  EXPECT_EQ(exact->preprocess_stats().fields_computed, short_by_one->preprocess_stats().fields_computed + left_out);

  for (scene::NodeIndex start = 0; start < p->scene.num_nodes(); start += p->scene.num_nodes() / 3) {
    const OracleResult oracle = exact->SolveWithOracle(start);
    if (!oracle.feasible) continue;
    const PlanOutcome without = PlanOptimum(*short_by_one, start);
    const PlanOutcome with = PlanOptimum(*exact, start);
    ASSERT_EQ(without.status, search::SearchStatus::kOptimal) << "start " << start << ": " << without.reason;
    ASSERT_EQ(with.status, search::SearchStatus::kOptimal) << "start " << start << ": " << with.reason;
    EXPECT_NEAR(without.best.cost, oracle.cost, 1e-9 * oracle.cost) << "start " << start;
    EXPECT_NEAR(with.best.cost, oracle.cost, 1e-9 * oracle.cost) << "start " << start;
    EXPECT_FALSE(HasQueueOfLevel(without, "room/") || HasQueueOfLevel(without, "floor/")) << "start " << start;
    EXPECT_TRUE(HasQueueOfLevel(with, "room/") && HasQueueOfLevel(with, "floor/")) << "start " << start;
  }
}

}  // namespace
}  // namespace sgplan::plan
