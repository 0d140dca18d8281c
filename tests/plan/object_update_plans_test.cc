// Plans after objects moved, came or went, on a generated building the planner was never tuned on (seed 47): for
// "reach an object, then enter a room on the other floor", moving the object to several places gives our oracle's
// optimum of the updated scene each time, with the path reaching it at its new place; removing it makes the
// mission infeasible with a reason naming the removal; a mission over an added object gets the oracle optimum.
#include <algorithm>
#include <memory>
#include <string>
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
using scene::ObjectEdit;
using scene::SceneEdits;
using scene::SceneGraph;

struct Building {
  SceneGraph loaded;
  EntityIndex object = scene::kNoEntity;  // the mission's object
  uint64_t room_id = 0;                   // the mission's room, on the other floor
};

const Building& GetBuilding() {
  static const Building* building = [] {
    auto b = std::make_unique<Building>();
    auto built = scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(30000, 2, 47));
    EXPECT_TRUE(built.ok()) << built.status();
    b->loaded = *std::move(built);
    b->object = b->loaded.objects()[b->loaded.objects().size() / 4];
    b->room_id = b->loaded.entity(b->loaded.rooms()[b->loaded.rooms().size() - 2]).id;
    return b.release();
  }();
  return *building;
}

struct Solved {
  PlanOutcome plan;
  OracleResult oracle;
  scene::Labeling labeling;
  size_t reach = 0;  // the reach proposition's index
};

// Planner and oracle for `formula` on `graph` from node 0, labels as a mission carried to that version has them.
Solved Solve(const SceneGraph& graph, const std::string& formula) {
  ltl::FormulaStore store;
  auto compiled = ltl::CompileMission(store, ltl::Syntax::kInfix, formula);
  EXPECT_TRUE(compiled.ok()) << compiled.status();
  auto labeling = scene::ComputeLabeling(graph, compiled->propositions, scene::RemovedObjects::kHoldNowhere);
  EXPECT_TRUE(labeling.ok()) << labeling.status();
  auto planner = MissionPlanner::Create(graph, *labeling, compiled->propositions, compiled->dfa, nullptr);
  EXPECT_TRUE(planner.ok()) << planner.status();
  auto outcome = (*planner)->Plan(0, PlanOptions{}, nullptr);
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  const auto reach = std::find_if(compiled->propositions.begin(), compiled->propositions.end(),
                                  [](const std::string& p) { return p.starts_with("reach("); });
  EXPECT_NE(reach, compiled->propositions.end());
  return {*outcome, (*planner)->SolveWithOracle(0), *std::move(labeling),
          static_cast<size_t>(reach - compiled->propositions.begin())};
}

std::string Mission(uint64_t object_id) {
  return absl::StrCat("F (reach(object_", object_id, ") & F enter(room_", GetBuilding().room_id, "))");
}

void ExpectOracleOptimum(const Solved& s) {
  ASSERT_TRUE(s.oracle.error.empty()) << s.oracle.error;
  ASSERT_TRUE(s.oracle.feasible);
  ASSERT_EQ(s.plan.status, search::SearchStatus::kOptimal) << s.plan.reason;
  EXPECT_NEAR(s.plan.best.cost, s.oracle.cost, 1e-9 * s.oracle.cost);
}

bool PathReaches(const Solved& s) {
  for (const Waypoint& w : s.plan.best.path) {
    if ((s.labeling.MaskOf(w.node) >> s.reach & 1) != 0) return true;
  }
  return false;
}

TEST(ObjectUpdatePlansTest, AMovedObjectIsReachedAtItsNewPlaceAtTheOracleOptimum) {
  const Building& b = GetBuilding();
  const scene::Entity& object = b.loaded.entity(b.object);
  const Solved before = Solve(b.loaded, Mission(object.id));
  ExpectOracleOptimum(before);
  // Three places on the object's floor, spread over its nodes.
  const EntityIndex floor = b.loaded.node_floor(b.loaded.members(object.parent).front());
  const auto nodes = b.loaded.members(floor);
  for (const size_t k : {nodes.size() / 7, nodes.size() / 2, nodes.size() - nodes.size() / 9}) {
    const NodeIndex to = nodes[k];
    if (b.loaded.node_room(to) == scene::kNoEntity) continue;
    SCOPED_TRACE(absl::StrCat("moved onto node ", to));
    ObjectEdit moved{b.object, true, object};
    moved.entity.centre = b.loaded.position(to);
    moved.entity.parent = b.loaded.node_room(to);
    SceneEdits edits(b.loaded.num_nodes());
    edits.SetObject(object.id, moved);
    const SceneGraph version = scene::ApplySceneEdits(b.loaded, edits);
    const Solved after = Solve(version, Mission(object.id));
    ExpectOracleOptimum(after);
    EXPECT_TRUE(PathReaches(after)) << "the path reaches the object where it now is";
    const std::vector<NodeIndex>& reach = after.labeling.proposition_nodes[after.reach];
    EXPECT_NE(std::find(reach.begin(), reach.end(), to), reach.end());
    EXPECT_NE(after.plan.best.cost, before.plan.best.cost);
  }
}

TEST(ObjectUpdatePlansTest, ARemovedObjectMakesItsMissionInfeasibleWithAReasonNamingTheRemoval) {
  const Building& b = GetBuilding();
  const scene::Entity& object = b.loaded.entity(b.object);
  SceneEdits edits(b.loaded.num_nodes());
  edits.SetObject(object.id, ObjectEdit{b.object, false, object});
  const Solved after = Solve(scene::ApplySceneEdits(b.loaded, edits), Mission(object.id));
  EXPECT_FALSE(after.oracle.feasible);
  EXPECT_EQ(after.plan.status, search::SearchStatus::kInfeasible);
  EXPECT_NE(after.plan.reason.find(absl::StrCat("a scene update removed object ", object.id)), std::string::npos)
      << after.plan.reason;
}

TEST(ObjectUpdatePlansTest, AMissionOverAnAddedObjectGetsTheOracleOptimum) {
  const Building& b = GetBuilding();
  const EntityIndex floor = b.loaded.floors().back();
  const auto nodes = b.loaded.members(floor);
  const NodeIndex at = nodes[nodes.size() / 3];
  ObjectEdit added{scene::kNoEntity, true, {}};
  added.entity.id = 777001;
  added.entity.kind = scene::EntityKind::kObject;
  added.entity.kind_name = "object";
  added.entity.name = "delivery box";
  added.entity.centre = b.loaded.position(at);
  added.entity.size = {0.5, 0.5, 0.5};
  added.entity.parent = b.loaded.node_room(at) != scene::kNoEntity ? b.loaded.node_room(at) : floor;
  SceneEdits edits(b.loaded.num_nodes());
  edits.SetObject(added.entity.id, added);
  const Solved s = Solve(scene::ApplySceneEdits(b.loaded, edits), Mission(added.entity.id));
  ExpectOracleOptimum(s);
  EXPECT_TRUE(PathReaches(s));
}

}  // namespace
}  // namespace sgplan::plan
