// SceneGraphBuilder: a valid graph's layout and lookups, and each validation error naming its entity.
#include "core/scene/scene_graph_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sgplan::scene {
namespace {

EntitySpec Spec(EntityKind kind, uint64_t id, const char* name, uint64_t parent = 0) {
  EntitySpec s;
  s.entity.kind = kind;
  s.entity.id = id;
  s.entity.name = name;
  s.parent_id = parent;
  return s;
}

// Floor 1 with rooms 2 and 3 (connected), object 4 in room 2, custom "affordance" 5; nodes 0..3 in a square.
SceneGraphBuilder SmallBuilder() {
  SceneGraphBuilder b;
  b.set_name("small");
  b.set_default_reach_distance(0.5);
  const EntityIndex floor = b.AddEntity(Spec(EntityKind::kFloor, 1, "ground"));
  EntitySpec room2 = Spec(EntityKind::kRoom, 2, "kitchen", 1);
  room2.connected_ids = {3};
  const EntityIndex r2 = b.AddEntity(room2);
  const EntityIndex r3 = b.AddEntity(Spec(EntityKind::kRoom, 3, "hall", 1));
  EntitySpec object = Spec(EntityKind::kObject, 4, "sink", 2);
  object.member_nodes = {1, 0};
  object.entity.affordances = {"wash"};
  b.AddEntity(object);
  EntitySpec custom = Spec(EntityKind::kCustom, 5, "washable", 4);
  custom.entity.kind_name = "affordance";
  b.AddEntity(custom);
  b.AddNode({0, 0, 0}, floor, r2);
  b.AddNode({1, 0, 0}, floor, r2);
  b.AddNode({1, 1, 0}, floor, r3);
  b.AddNode({0, 1, 0}, floor, kNoEntity);
  b.AddUndirectedEdge(0, 1, 1.0);
  b.AddUndirectedEdge(1, 2, 1.0);
  b.AddEdge(3, 0, 2.0);
  return b;
}

TEST(SceneGraphBuilder, BuildsCsrMembersAndLookups) {
  absl::StatusOr<SceneGraph> g = SmallBuilder().Build();
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->num_nodes(), 4u);
  EXPECT_EQ(g->num_edges(), 5u);
  ASSERT_EQ(g->out_targets(1).size(), 2u);
  EXPECT_EQ(g->out_targets(1)[0], 0u);  // insertion order kept
  EXPECT_EQ(g->out_targets(1)[1], 2u);
  EXPECT_EQ(g->out_targets(0).size(), 1u);
  EXPECT_EQ(g->out_targets(3)[0], 0u);
  EXPECT_DOUBLE_EQ(g->out_costs(3)[0], 2.0);
  EXPECT_TRUE(g->out_targets(2).size() == 1u);
  EXPECT_EQ(g->floors().size(), 1u);
  EXPECT_EQ(g->rooms().size(), 2u);
  EXPECT_EQ(g->objects().size(), 1u);
  EXPECT_EQ(g->customs().size(), 1u);
  const EntityIndex floor = *g->FindEntity(1);
  EXPECT_EQ(g->members(floor).size(), 4u);
  EXPECT_EQ(g->members(*g->FindEntity(2)).size(), 2u);
  EXPECT_EQ(g->members(*g->FindEntity(4)).size(), 2u);
  EXPECT_EQ(g->members(*g->FindEntity(4))[0], 0u);  // sorted
  // Connections are made symmetric.
  ASSERT_EQ(g->connected(*g->FindEntity(3)).size(), 1u);
  EXPECT_EQ(g->entity(g->connected(*g->FindEntity(3))[0]).id, 2u);
  EXPECT_EQ(g->children(floor).size(), 2u);
  EXPECT_EQ(g->node_room(3), kNoEntity);
  EXPECT_EQ(g->entity(*g->FindEntity(5)).kind_name, "affordance");
  EXPECT_EQ(g->entity(*g->FindEntity(4)).kind_name, "object");
  // Find / Get.
  EXPECT_NE(g->FindObject(4), nullptr);
  EXPECT_EQ(g->FindRoom(4), nullptr);
  EXPECT_EQ(g->GetRoom(4).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(g->GetFloor(77).status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(g->GetFloor(77).status().message().find("77"), std::string::npos);
  EXPECT_TRUE(g->GetRoom(2).ok());
  EXPECT_FALSE(g->has_grid());
  EXPECT_FALSE(g->CellOfNode(0));
  EXPECT_EQ(g->NodeAtCell(0, 0, 1).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(g->CountConnectedComponents(), 1u);
  EXPECT_EQ(*g->NearestNode({0.9, 1.2, 0.1}), 2u);
  EXPECT_GT(g->MemoryBytes(), 0u);
}

// Runs Build on a mutated SmallBuilder and expects InvalidArgument mentioning `needle`.
void ExpectError(void (*mutate)(SceneGraphBuilder&), const std::string& needle) {
  SceneGraphBuilder b = SmallBuilder();
  mutate(b);
  absl::StatusOr<SceneGraph> g = std::move(b).Build();
  ASSERT_FALSE(g.ok()) << "expected an error about " << needle;
  EXPECT_EQ(g.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(g.status().message().find(needle), std::string::npos) << g.status();
}

TEST(SceneGraphBuilder, DanglingEdgeNamesTheEdge) {
  ExpectError([](SceneGraphBuilder& b) { b.AddEdge(2, 9, 1.0); }, "edge 5 (2 -> 9): dangling, target 9");
}

TEST(SceneGraphBuilder, NonPositiveOrNonFiniteCostIsRefused) {
  ExpectError([](SceneGraphBuilder& b) { b.AddEdge(2, 3, 0.0); }, "edge 5 (2 -> 3): cost 0");
  ExpectError([](SceneGraphBuilder& b) { b.AddEdge(2, 3, -1.0); }, "cost -1");
  ExpectError([](SceneGraphBuilder& b) { b.AddEdge(2, 3, std::nan("")); }, "cost nan");
  ExpectError([](SceneGraphBuilder& b) { b.AddEdge(2, 3, std::numeric_limits<double>::infinity()); }, "cost inf");
}

TEST(SceneGraphBuilder, NanPositionNamesTheNode) {
  ExpectError([](SceneGraphBuilder& b) { b.AddNode({std::nan(""), 0, 0}, 0, kNoEntity); }, "node 4: position");
}

TEST(SceneGraphBuilder, DuplicateIdNamesBothEntities) {
  ExpectError([](SceneGraphBuilder& b) { b.AddEntity(Spec(EntityKind::kObject, 3, "chair", 2)); },
              "duplicate entity id 3: room 3 ('hall') and object 3 ('chair')");
}

TEST(SceneGraphBuilder, MissingParentIsRefused) {
  ExpectError([](SceneGraphBuilder& b) { b.AddEntity(Spec(EntityKind::kObject, 9, "chair", 42)); },
              "object 9 ('chair'): parent 42 does not exist");
  ExpectError([](SceneGraphBuilder& b) { b.AddEntity(Spec(EntityKind::kRoom, 9, "attic")); },
              "room 9 ('attic'): missing parent");
}

TEST(SceneGraphBuilder, ParentCycleIsRefused) {
  ExpectError(
      [](SceneGraphBuilder& b) {
        b.AddEntity(Spec(EntityKind::kCustom, 10, "a", 11));
        b.AddEntity(Spec(EntityKind::kCustom, 11, "b", 10));
      },
      "parent cycle");
}

TEST(SceneGraphBuilder, NodeInNoFloorIsRefused) {
  ExpectError([](SceneGraphBuilder& b) { b.AddNode({0, 0, 0}, kNoEntity, kNoEntity); }, "node 4 is in no floor");
  ExpectError([](SceneGraphBuilder& b) { b.AddNode({0, 0, 0}, 1, kNoEntity); }, "node 4: floor index 1 is not a floor");
}

TEST(SceneGraphBuilder, UnknownConnectedRoomIsRefused) {
  ExpectError(
      [](SceneGraphBuilder& b) {
        EntitySpec s = Spec(EntityKind::kRoom, 9, "den", 1);
        s.connected_ids = {99};
        b.AddEntity(s);
      },
      "room 9 ('den'): connected room 99 does not exist");
}

TEST(SceneGraphBuilder, MemberNodeOutOfRangeIsRefused) {
  ExpectError(
      [](SceneGraphBuilder& b) {
        EntitySpec s = Spec(EntityKind::kObject, 9, "lamp", 2);
        s.member_nodes = {17};
        b.AddEntity(s);
      },
      "object 9 ('lamp'): member node 17");
}

}  // namespace
}  // namespace sgplan::scene
