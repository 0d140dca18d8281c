// An infeasible mission names what the scene never offers: a room (or floor) without nodes, an object no node is
// within reach of — whether the start's own label already dooms the mission or the search explores every pair.
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "core/plan/mission_planner.h"
#include "core/plan/unreachable_goals.h"
#include "core/scene/labeling.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::plan {
namespace {

using ::testing::HasSubstr;

// A corridor of four nodes in room 2 'hall' on floor 1; room 3 'storage' has no node; object 4 'box' lies 100 m
// away from every node.
scene::SceneGraph Corridor() {
  scene::SceneGraphBuilder b;
  b.set_default_reach_distance(0.5);
  auto spec = [](scene::EntityKind kind, uint64_t id, std::string name, uint64_t parent) {
    scene::EntitySpec s;
    s.entity.kind = kind;
    s.entity.id = id;
    s.entity.name = std::move(name);
    s.parent_id = parent;
    return s;
  };
  const scene::EntityIndex floor = b.AddEntity(spec(scene::EntityKind::kFloor, 1, "ground", 0));
  const scene::EntityIndex hall = b.AddEntity(spec(scene::EntityKind::kRoom, 2, "hall", 1));
  b.AddEntity(spec(scene::EntityKind::kRoom, 3, "storage", 1));
  scene::EntitySpec box = spec(scene::EntityKind::kObject, 4, "box", 2);
  box.entity.centre = {100, 0, 0};
  box.entity.size = {0.2, 0.2, 0.2};
  b.AddEntity(box);
  scene::NodeIndex previous = b.AddNode({0, 0, 0}, floor, hall);
  for (int i = 1; i < 4; ++i) {
    const scene::NodeIndex next = b.AddNode({0.1 * i, 0, 0}, floor, hall);
    b.AddUndirectedEdge(previous, next, 0.1);
    previous = next;
  }
  absl::StatusOr<scene::SceneGraph> graph = std::move(b).Build();
  EXPECT_TRUE(graph.ok()) << graph.status();
  return *std::move(graph);
}

std::string InfeasibleReason(const scene::SceneGraph& graph, const std::string& formula) {
  ltl::FormulaStore store;
  absl::StatusOr<ltl::FormulaId> parsed = ltl::ParseFormula(ltl::Syntax::kInfix, formula, store);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  const std::vector<std::string> propositions = store.Atoms(*parsed);
  absl::StatusOr<scene::Labeling> labeling = scene::ComputeLabeling(graph, propositions);
  EXPECT_TRUE(labeling.ok()) << labeling.status();
  absl::StatusOr<ltl::Dfa> dfa = ltl::BuildDfa(store, *parsed, propositions);
  EXPECT_TRUE(dfa.ok()) << dfa.status();
  auto planner = MissionPlanner::Create(graph, *labeling, propositions, *dfa, nullptr);
  EXPECT_TRUE(planner.ok()) << planner.status();
  absl::StatusOr<PlanOutcome> outcome = (*planner)->Plan(0, {}, nullptr);
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_EQ(outcome->status, search::SearchStatus::kInfeasible);
  return outcome->reason;
}

TEST(InfeasibleReason, NamesARoomWithoutNodes) {
  const std::string reason = InfeasibleReason(Corridor(), "F enter(room_3)");
  EXPECT_THAT(reason, HasSubstr("enter(room_3) holds at no node: room 3 ('storage') has no node")) << reason;
}

TEST(InfeasibleReason, NamesAnObjectNoNodeIsWithinReachOf) {
  const std::string reason = InfeasibleReason(Corridor(), "F enter(room_2) & F reach(object_4)");
  EXPECT_THAT(reason, HasSubstr("reach(object_4) holds at no node: no node lies within the reach distance of "
                                "object 4 ('box')"))
      << reason;
}

TEST(InfeasibleReason, PropositionsThatHoldSomewhereAreNotNamed) {
  const scene::SceneGraph graph = Corridor();
  const std::vector<std::string> propositions = {"enter(room_2)", "enter(floor_1)"};
  absl::StatusOr<scene::Labeling> labeling = scene::ComputeLabeling(graph, propositions);
  ASSERT_TRUE(labeling.ok());
  EXPECT_EQ(DescribePropositionsHoldingNowhere(graph, *labeling, propositions), "");
}

}  // namespace
}  // namespace sgplan::plan
