// Plans on an updated scene, on a generated building the planner was never tuned on: after each kind of change
// (a closed passage, a blocked region, a crowded region) the planner's optimum equals our oracle on the updated
// graph, a closed passage is never crossed, blocking every way to the goal is INFEASIBLE with a reason, and
// undoing the change gives back the original optimum; a planner that starts from the loaded scene's h_LTL instead
// of precomputing (MissionPlannerOptions::lower_bounds) gives the oracle optimum after every cost-raising update.
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "core/scene/scene_edits.h"

namespace sgplan::plan {
namespace {

using scene::EntityIndex;
using scene::NodeIndex;
using scene::SceneEdits;
using scene::SceneGraph;

// A two-floor building (seed 41) and "reach one object, then enter a room on the other floor".
struct Problem {
  SceneGraph loaded;
  ltl::FormulaStore store;
  ltl::Dfa dfa;
  std::vector<std::string> props;
  std::string goal_object;
};

const Problem& GetProblem() {
  static const Problem* problem = [] {
    auto p = std::make_unique<Problem>();
    auto built = scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(40000, 2, 41));
    EXPECT_TRUE(built.ok()) << built.status();
    p->loaded = *std::move(built);
    const auto objects = p->loaded.objects();
    const auto rooms = p->loaded.rooms();
    p->goal_object = absl::StrCat("reach(object_", p->loaded.entity(objects[objects.size() / 3]).id, ")");
    const std::string room = absl::StrCat("enter(room_", p->loaded.entity(rooms[rooms.size() - 2]).id, ")");
    auto compiled =
        ltl::CompileMission(p->store, ltl::Syntax::kInfix, absl::StrCat("F (", p->goal_object, " & F ", room, ")"));
    EXPECT_TRUE(compiled.ok()) << compiled.status();
    p->dfa = compiled->dfa;
    p->props = compiled->propositions;
    return p.release();
  }();
  return *problem;
}

NodeIndex Start() { return static_cast<NodeIndex>(GetProblem().loaded.num_nodes() / 5); }

struct Solved {
  PlanOutcome plan;
  OracleResult oracle;
};

// The planner's optimum and the oracle's on `graph`, from Start().
Solved Solve(const SceneGraph& graph) {
  const Problem& p = GetProblem();
  auto labeling = scene::ComputeLabeling(graph, p.props);
  EXPECT_TRUE(labeling.ok()) << labeling.status();
  auto planner = MissionPlanner::Create(graph, *labeling, p.props, p.dfa, nullptr);
  EXPECT_TRUE(planner.ok()) << planner.status();
  auto outcome = (*planner)->Plan(Start(), PlanOptions{}, nullptr);
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  return {*outcome, (*planner)->SolveWithOracle(Start())};
}

void ExpectOracleOptimum(const Solved& s) {
  ASSERT_TRUE(s.oracle.error.empty()) << s.oracle.error;
  if (!s.oracle.feasible) {
    EXPECT_EQ(s.plan.status, search::SearchStatus::kInfeasible);
    return;
  }
  ASSERT_EQ(s.plan.status, search::SearchStatus::kOptimal) << s.plan.reason;
  EXPECT_NEAR(s.plan.best.cost, s.oracle.cost, 1e-9 * s.oracle.cost);
}

// The rooms of the first step of the optimal path that goes from one room into another.
std::pair<EntityIndex, EntityIndex> FirstPassage(const SceneGraph& g, const PlanOutcome& plan) {
  const std::vector<Waypoint>& path = plan.best.path;
  for (size_t i = 1; i < path.size(); ++i) {
    const EntityIndex a = g.node_room(path[i - 1].node), b = g.node_room(path[i].node);
    if (a != b && a != scene::kNoEntity && b != scene::kNoEntity) return {a, b};
  }
  return {scene::kNoEntity, scene::kNoEntity};
}

TEST(SceneUpdatePlansTest, AClosedPassageIsNeverCrossedAndReopeningItRestoresTheOptimum) {
  const Problem& p = GetProblem();
  const Solved before = Solve(p.loaded);
  ExpectOracleOptimum(before);
  const auto [a, b] = FirstPassage(p.loaded, before.plan);
  ASSERT_NE(a, scene::kNoEntity) << "the optimal path crosses no passage";
  SceneEdits edits(p.loaded.num_nodes());
  edits.SetPassageClosed(a, b, true);
  const SceneGraph closed = scene::ApplySceneEdits(p.loaded, edits);
  const Solved after = Solve(closed);
  ExpectOracleOptimum(after);
  if (after.plan.status == search::SearchStatus::kOptimal) {
    EXPECT_GT(after.plan.best.cost, before.plan.best.cost - 1e-9);
    for (size_t i = 1; i < after.plan.best.path.size(); ++i) {
      const EntityIndex from = closed.node_room(after.plan.best.path[i - 1].node);
      const EntityIndex to = closed.node_room(after.plan.best.path[i].node);
      EXPECT_FALSE((from == a && to == b) || (from == b && to == a)) << "step " << i << " crosses the closed passage";
    }
  }
  edits.SetPassageClosed(a, b, false);
  const Solved reopened = Solve(scene::ApplySceneEdits(p.loaded, edits));
  ASSERT_EQ(reopened.plan.status, search::SearchStatus::kOptimal);
  EXPECT_DOUBLE_EQ(reopened.plan.best.cost, before.plan.best.cost);
}

TEST(SceneUpdatePlansTest, ABlockedOrCrowdedRegionOnThePathGivesTheOracleOptimumOfTheUpdatedScene) {
  const Problem& p = GetProblem();
  const Solved before = Solve(p.loaded);
  ASSERT_EQ(before.plan.status, search::SearchStatus::kOptimal);
  const std::vector<Waypoint>& path = before.plan.best.path;
  ASSERT_GT(path.size(), 10u);
  scene::FloorRegion region;
  const NodeIndex middle = path[path.size() / 2].node;
  region.floor = p.loaded.node_floor(middle);
  region.centre = p.loaded.position(middle).head<2>();
  region.radius = 1.0;
  const std::vector<NodeIndex> inside = scene::NodesInRegion(p.loaded, region);
  ASSERT_FALSE(inside.empty());
  for (const bool block : {true, false}) {
    SCOPED_TRACE(block ? "blocked" : "crowded");
    SceneEdits edits(p.loaded.num_nodes());
    if (block) {
      edits.Block(inside, true);
    } else {
      edits.SetCostFactor(inside, 4.0);
    }
    const Solved after = Solve(scene::ApplySceneEdits(p.loaded, edits));
    ExpectOracleOptimum(after);
    if (after.plan.status == search::SearchStatus::kOptimal) {
      EXPECT_GT(after.plan.best.cost, before.plan.best.cost);
    }
  }
}

TEST(SceneUpdatePlansTest, BlockingEveryWayToTheGoalIsInfeasibleWithAReason) {
  const Problem& p = GetProblem();
  auto labeling = scene::ComputeLabeling(p.loaded, p.props);
  ASSERT_TRUE(labeling.ok());
  size_t goal = 0;
  while (p.props[goal] != p.goal_object) ++goal;
  SceneEdits edits(p.loaded.num_nodes());
  edits.Block(labeling->proposition_nodes[goal], true);  // no node where the object is reached can be entered
  const Solved after = Solve(scene::ApplySceneEdits(p.loaded, edits));
  EXPECT_FALSE(after.oracle.feasible);
  EXPECT_EQ(after.plan.status, search::SearchStatus::kInfeasible);
  EXPECT_FALSE(after.plan.reason.empty());
}

// The edits each kind of cost-raising update makes along the loaded optimum, and all of them at once.
std::vector<std::pair<std::string, SceneEdits>> CostRaisingEdits(const SceneGraph& g, const PlanOutcome& plan) {
  const std::vector<Waypoint>& path = plan.best.path;
  scene::FloorRegion disk;
  const NodeIndex middle = path[path.size() / 2].node;
  disk.floor = g.node_floor(middle);
  disk.centre = g.position(middle).head<2>();
  disk.radius = 1.0;
  const std::vector<NodeIndex> inside = scene::NodesInRegion(g, disk);
  const auto [a, b] = FirstPassage(g, plan);
  std::vector<std::pair<std::string, SceneEdits>> out;
  out.emplace_back("closed passage", SceneEdits(g.num_nodes()));
  out.back().second.SetPassageClosed(a, b, true);
  out.emplace_back("blocked disk", SceneEdits(g.num_nodes()));
  out.back().second.Block(inside, true);
  out.emplace_back("crowded disk", SceneEdits(g.num_nodes()));
  out.back().second.SetCostFactor(inside, 3.0);
  out.emplace_back("all three", SceneEdits(g.num_nodes()));
  out.back().second.SetPassageClosed(a, b, true);
  out.back().second.SetCostFactor(inside, 3.0);
  out.back().second.Block(std::span(inside).first(inside.size() / 2), true);
  return out;
}

TEST(SceneUpdatePlansTest, PlannersStartedFromTheLoadedScenesBoundsGiveTheOracleOptimumAfterCostRaisingUpdates) {
  const Problem& p = GetProblem();
  auto labeling = scene::ComputeLabeling(p.loaded, p.props);
  ASSERT_TRUE(labeling.ok());
  auto loaded_planner = MissionPlanner::Create(p.loaded, *labeling, p.props, p.dfa, nullptr);
  ASSERT_TRUE(loaded_planner.ok()) << loaded_planner.status();
  auto before = (*loaded_planner)->Plan(Start(), PlanOptions{}, nullptr);
  ASSERT_TRUE(before.ok() && before->status == search::SearchStatus::kOptimal);
  for (auto& [what, edits] : CostRaisingEdits(p.loaded, *before)) {
    SCOPED_TRACE(what);
    ASSERT_TRUE(edits.CostsAtLeast(SceneEdits(p.loaded.num_nodes())));
    const SceneGraph updated = scene::ApplySceneEdits(p.loaded, edits);
    MissionPlannerOptions options;
    options.lower_bounds = (*loaded_planner)->shared_ltl_heuristic();
    auto planner = MissionPlanner::Create(updated, *labeling, p.props, p.dfa, nullptr, options);
    ASSERT_TRUE(planner.ok()) << planner.status();
    EXPECT_TRUE((*planner)->preprocess_stats().inherited_lower_bounds);
    EXPECT_EQ((*planner)->preprocess_stats().fields_computed, 0u);
    const NodeIndex n = static_cast<NodeIndex>(updated.num_nodes());
    for (const NodeIndex start : {Start(), n / 3, n / 2, 2 * n / 3, n - 1}) {
      SCOPED_TRACE(absl::StrCat("start ", start));
      auto outcome = (*planner)->Plan(start, PlanOptions{}, nullptr);
      ASSERT_TRUE(outcome.ok()) << outcome.status();
      ExpectOracleOptimum({*outcome, (*planner)->SolveWithOracle(start)});
    }
  }
}

}  // namespace
}  // namespace sgplan::plan
