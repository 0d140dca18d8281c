// Propositions and labeling on a hand-built (non-grid) scene: parsing, distinct label sets, per-label node
// lists, planar reach around member nodes or the centre, overrides, limits and errors.
#include "core/scene/labeling.h"

#include <gtest/gtest.h>

#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

TEST(Proposition, ParsesAndFormatsTheThreeForms) {
  absl::StatusOr<Proposition> p = ParseProposition(" enter( room_12 ) ");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->kind, PropositionKind::kEnterRoom);
  EXPECT_EQ(p->entity_id, 12u);
  EXPECT_EQ(FormatProposition(*ParseProposition("reach(object_7)")), "reach(object_7)");
  EXPECT_EQ(ParseProposition("enter(floor_3)")->kind, PropositionKind::kEnterFloor);
  for (const char* bad : {"enter(room_)", "enter(room_x)", "leave(room_1)", "reach(object_1", ""}) {
    absl::Status s = ParseProposition(bad).status();
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << bad;
  }
}

// A row of 10 nodes 1 m apart on floor 1; nodes 0..4 in room 2, 5..9 in room 3; object 4 (centre x = 7.2,
// no members) in room 3; object 5 with member node 1.
SceneGraph Row() {
  SceneGraphBuilder b;
  b.set_default_reach_distance(1.0);
  EntitySpec f;
  f.entity.kind = EntityKind::kFloor;
  f.entity.id = 1;
  const EntityIndex floor = b.AddEntity(f);
  EntityIndex rooms[2];
  for (int i = 0; i < 2; ++i) {
    EntitySpec r;
    r.entity.kind = EntityKind::kRoom;
    r.entity.id = 2 + i;
    r.parent_id = 1;
    rooms[i] = b.AddEntity(r);
  }
  EntitySpec o;
  o.entity.kind = EntityKind::kObject;
  o.entity.id = 4;
  o.entity.centre = {7.2, 0, 0};
  o.parent_id = 3;
  b.AddEntity(o);
  EntitySpec o2;
  o2.entity.kind = EntityKind::kObject;
  o2.entity.id = 5;
  o2.member_nodes = {1};
  o2.parent_id = 2;
  b.AddEntity(o2);
  for (int i = 0; i < 10; ++i) b.AddNode({static_cast<double>(i), 0, 0}, floor, rooms[i / 5]);
  for (NodeIndex i = 0; i + 1 < 10; ++i) b.AddUndirectedEdge(i, i + 1, 1.0);
  return *std::move(b).Build();
}

TEST(Labeling, DistinctMasksGetIdsAndNodeLists) {
  const SceneGraph g = Row();
  const std::vector<std::string> props = {"enter(room_2)", "reach(object_4)", "enter(floor_1)", "reach(object_5)"};
  absl::StatusOr<Labeling> l = ComputeLabeling(g, std::span<const std::string>(props));
  ASSERT_TRUE(l.ok()) << l.status();
  // Masks per node: room_2 on 0..4, reach(object_4) within 1 m of x = 7.2 -> nodes 7, 8; floor everywhere;
  // reach(object_5) within 1 m of node 1 -> nodes 0, 1, 2.
  const uint64_t expected[10] = {0b1101, 0b1101, 0b1101, 0b0101, 0b0101, 0b0100, 0b0100, 0b0110, 0b0110, 0b0100};
  for (NodeIndex n = 0; n < 10; ++n) EXPECT_EQ(l->MaskOf(n), expected[n]) << n;
  EXPECT_EQ(l->num_labels(), 4u);
  for (uint32_t a = 0; a < l->num_labels(); ++a) {
    for (uint32_t b = a + 1; b < l->num_labels(); ++b) EXPECT_NE(l->label_mask[a], l->label_mask[b]);
    for (NodeIndex n : l->NodesWithLabel(a)) EXPECT_EQ(l->node_label[n], a);
  }
  EXPECT_EQ(l->proposition_nodes[1], (std::vector<NodeIndex>{7, 8}));
  EXPECT_EQ(l->proposition_nodes[3], (std::vector<NodeIndex>{0, 1, 2}));
}

TEST(Labeling, ReachDistanceOverrideAndDefault) {
  const SceneGraph g = Row();
  std::vector<Proposition> props = {{PropositionKind::kReachObject, 4, 2.5},
                                    {PropositionKind::kReachObject, 4, -1.0},  // the reference's "default"
                                    {PropositionKind::kReachObject, 4, std::nullopt}};
  absl::StatusOr<Labeling> l = ComputeLabeling(g, std::span<const Proposition>(props));
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->proposition_nodes[0], (std::vector<NodeIndex>{5, 6, 7, 8, 9}));
  EXPECT_EQ(l->proposition_nodes[1], (std::vector<NodeIndex>{7, 8}));
  EXPECT_EQ(l->proposition_nodes[2], l->proposition_nodes[1]);
}

TEST(Labeling, ErrorsNameTheProposition) {
  const SceneGraph g = Row();
  const std::vector<std::string> unknown = {"enter(room_2)", "enter(room_77)"};
  absl::Status s = ComputeLabeling(g, std::span<const std::string>(unknown)).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(s.message().find("proposition 1 'enter(room_77)'"), std::string::npos) << s;
  const std::vector<std::string> wrong_kind = {"reach(object_2)"};
  EXPECT_EQ(ComputeLabeling(g, std::span<const std::string>(wrong_kind)).status().code(), absl::StatusCode::kNotFound);
  const std::vector<Proposition> many(65, Proposition{PropositionKind::kEnterFloor, 1, std::nullopt});
  EXPECT_EQ(ComputeLabeling(g, std::span<const Proposition>(many)).status().code(), absl::StatusCode::kInvalidArgument);
  const std::vector<Proposition> all64(64, Proposition{PropositionKind::kEnterFloor, 1, std::nullopt});
  absl::StatusOr<Labeling> l = ComputeLabeling(g, std::span<const Proposition>(all64));
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->MaskOf(3), ~uint64_t{0});
}

}  // namespace
}  // namespace sgplan::scene
