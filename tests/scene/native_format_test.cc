// Native format: binary and JSON round trips are lossless (core -> message -> core compares equal field by
// field, and re-serialising gives identical bytes); malformed input gives errors naming the source.
#include "core/scene/native_format.h"

#include <gtest/gtest.h>

#include "core/scene/generator.h"
#include "core/scene/scene_graph_builder.h"
#include "tests/scene/scene_test_util.h"

namespace sgplan::scene {
namespace {

void ExpectSameGraph(const SceneGraph& a, const SceneGraph& b) {
  ASSERT_EQ(a.name(), b.name());
  ASSERT_EQ(a.default_reach_distance(), b.default_reach_distance());
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_edges(), b.num_edges());
  ASSERT_EQ(a.num_entities(), b.num_entities());
  for (NodeIndex n = 0; n < a.num_nodes(); ++n) {
    ASSERT_EQ(a.position(n), b.position(n)) << n;  // bit-exact doubles
    ASSERT_EQ(a.node_floor(n), b.node_floor(n));
    ASSERT_EQ(a.node_room(n), b.node_room(n));
  }
  ASSERT_TRUE(std::equal(a.edge_offsets().begin(), a.edge_offsets().end(), b.edge_offsets().begin()));
  ASSERT_TRUE(std::equal(a.edge_targets().begin(), a.edge_targets().end(), b.edge_targets().begin()));
  ASSERT_TRUE(std::equal(a.edge_costs().begin(), a.edge_costs().end(), b.edge_costs().begin()));
  for (EntityIndex e = 0; e < static_cast<EntityIndex>(a.num_entities()); ++e) {
    const Entity &x = a.entity(e), &y = b.entity(e);
    ASSERT_EQ(x.id, y.id);
    ASSERT_EQ(x.kind, y.kind);
    ASSERT_EQ(x.kind_name, y.kind_name);
    ASSERT_EQ(x.name, y.name);
    ASSERT_EQ(x.parent, y.parent);
    ASSERT_EQ(x.centre, y.centre);
    ASSERT_EQ(x.size, y.size);
    ASSERT_EQ(x.affordances, y.affordances);
    ASSERT_EQ(x.properties, y.properties);
    ASSERT_EQ(x.external_id, y.external_id);
    ASSERT_TRUE(std::ranges::equal(a.members(e), b.members(e)));
    ASSERT_TRUE(std::ranges::equal(a.connected(e), b.connected(e)));
  }
  ASSERT_EQ(a.grid_floors().size(), b.grid_floors().size());
  for (size_t g = 0; g < a.grid_floors().size(); ++g) {
    const GridFloor &x = a.grid_floors()[g], &y = b.grid_floors()[g];
    ASSERT_EQ(x.floor, y.floor);
    ASSERT_EQ(x.rows, y.rows);
    ASSERT_EQ(x.cols, y.cols);
    ASSERT_EQ(x.origin, y.origin);
    ASSERT_EQ(x.resolution, y.resolution);
    ASSERT_EQ(x.ground_z, y.ground_z);
    ASSERT_EQ(x.cell_node, y.cell_node);
    ASSERT_EQ(x.cell_status, y.cell_status);
    ASSERT_EQ(x.footprint_entity, y.footprint_entity);
    ASSERT_EQ(x.footprint_offsets, y.footprint_offsets);
    ASSERT_EQ(x.footprint_cells, y.footprint_cells);
  }
}

// A non-grid scene with awkward values: custom kinds, properties, external ids, directed edges.
SceneGraph HandMadeScene() {
  SceneGraphBuilder b;
  b.set_name("hand \"made\" \u00e9");
  b.set_default_reach_distance(0.123456789012345678);
  EntitySpec floor;
  floor.entity.kind = EntityKind::kFloor;
  floor.entity.id = 10;
  floor.entity.external_id = 0;
  const EntityIndex f = b.AddEntity(floor);
  EntitySpec room;
  room.entity.kind = EntityKind::kRoom;
  room.entity.id = 11;
  room.entity.name = "living room";
  room.entity.centre = {0.1, 0.2, 1.0 / 3.0};
  room.parent_id = 10;
  const EntityIndex r = b.AddEntity(room);
  EntitySpec object;
  object.entity.kind = EntityKind::kObject;
  object.entity.id = 12;
  object.entity.name = "sofa";
  object.entity.affordances = {"sit on", "lie on"};
  object.entity.properties = {{"material", "leather"}, {"colour", "red"}};
  object.parent_id = 11;
  object.member_nodes = {2};
  b.AddEntity(object);
  EntitySpec custom;
  custom.entity.kind = EntityKind::kCustom;
  custom.entity.kind_name = "affordance";
  custom.entity.id = 13;
  custom.entity.name = "sit";
  custom.entity.external_id = -7;
  custom.member_nodes = {0, 2};
  b.AddEntity(custom);
  b.AddNode({0.1, 0.2, 0.3}, f, r);
  b.AddNode({1e-300, -2.5, 1e10}, f, kNoEntity);
  b.AddNode({3.0, 4.0, 0.0}, f, r);
  b.AddEdge(0, 1, 0.7);
  b.AddUndirectedEdge(1, 2, std::sqrt(2.0));
  b.AddEdge(0, 2, 1e-9);
  absl::StatusOr<SceneGraph> g = std::move(b).Build();
  EXPECT_TRUE(g.ok()) << g.status();
  return *std::move(g);
}

class NativeRoundTrip : public ::testing::TestWithParam<NativeEncoding> {};

TEST_P(NativeRoundTrip, HandMadeSceneIsLossless) {
  const SceneGraph g = HandMadeScene();
  absl::StatusOr<std::string> bytes = SerializeScene(g, GetParam());
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  absl::StatusOr<SceneGraph> back = ParseScene(*bytes, GetParam(), "test");
  ASSERT_TRUE(back.ok()) << back.status();
  ExpectSameGraph(g, *back);
  // Byte equality on the deterministic binary form: JSON prints map entries in the map's own iteration order,
  // which protobuf does not fix between two messages.
  EXPECT_EQ(*SerializeScene(*back, NativeEncoding::kBinary), *SerializeScene(g, NativeEncoding::kBinary));
}

TEST_P(NativeRoundTrip, GeneratedGridSceneIsLosslessThroughAFile) {
  GeneratorParams p = DemoSceneParams();
  p.room_cells = 16;
  p.rooms_per_floor = 3;
  absl::StatusOr<SceneGraph> g = GenerateBuilding(p);
  ASSERT_TRUE(g.ok()) << g.status();
  const auto path = testing::MakeTempDir("native") / (GetParam() == NativeEncoding::kJson ? "scene.json" : "scene.pb");
  ASSERT_TRUE(WriteSceneFile(*g, path.string()).ok());
  absl::StatusOr<SceneGraph> back = ReadSceneFile(path.string());
  ASSERT_TRUE(back.ok()) << back.status();
  ExpectSameGraph(*g, *back);
}

INSTANTIATE_TEST_SUITE_P(Encodings, NativeRoundTrip, ::testing::Values(NativeEncoding::kBinary, NativeEncoding::kJson),
                         [](const auto& info) { return info.param == NativeEncoding::kJson ? "Json" : "Binary"; });

TEST(NativeFormat, ZeroCostMeansEuclideanAndBidirectionalAddsBothDirections) {
  sgplan::v1::SceneGraph m;
  auto* floor = m.add_entities();
  floor->set_id(1);
  floor->set_kind(sgplan::v1::ENTITY_KIND_FLOOR);
  for (double x : {0.0, 3.0}) {
    auto* node = m.add_nodes();
    node->mutable_position()->set_x(x);
    node->mutable_position()->set_y(x == 0 ? 0.0 : 4.0);
    node->set_floor_id(1);
  }
  auto* edge = m.add_edges();
  edge->set_source(0);
  edge->set_target(1);
  edge->set_bidirectional(true);
  absl::StatusOr<SceneGraph> g = FromProto(m);
  ASSERT_TRUE(g.ok()) << g.status();
  ASSERT_EQ(g->num_edges(), 2u);
  EXPECT_DOUBLE_EQ(g->out_costs(0)[0], 5.0);
  EXPECT_EQ(g->out_targets(1)[0], 0u);
}

TEST(NativeFormat, AGivenReachDistanceReplacesTheMessagesAndZeroKeepsIt) {
  sgplan::v1::SceneGraph m;
  auto* floor = m.add_entities();
  floor->set_id(1);
  floor->set_kind(sgplan::v1::ENTITY_KIND_FLOOR);
  auto* node = m.add_nodes();
  node->set_floor_id(1);
  m.set_default_reach_distance(0.7);
  absl::StatusOr<SceneGraph> kept = FromProto(m);
  ASSERT_TRUE(kept.ok()) << kept.status();
  EXPECT_DOUBLE_EQ(kept->default_reach_distance(), 0.7);
  absl::StatusOr<SceneGraph> replaced = FromProto(m, 1.25);
  ASSERT_TRUE(replaced.ok()) << replaced.status();
  EXPECT_DOUBLE_EQ(replaced->default_reach_distance(), 1.25);
  EXPECT_DOUBLE_EQ(m.default_reach_distance(), 0.7);  // the message is left as it was
}

TEST(NativeFormat, MalformedInputNamesTheSource) {
  absl::Status bin = ParseScene("\xff\xff\xff garbage", NativeEncoding::kBinary, "upload.pb").status();
  EXPECT_EQ(bin.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bin.message().find("upload.pb"), std::string::npos);
  absl::Status json = ParseScene("{\"nodes\": [", NativeEncoding::kJson, "upload.json").status();
  EXPECT_EQ(json.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(json.message().find("upload.json"), std::string::npos);
  EXPECT_EQ(ReadSceneFile("/nonexistent/scene.pb").status().code(), absl::StatusCode::kNotFound);
}

TEST(NativeFormat, InvalidContentGivesTheModelsErrors) {
  sgplan::v1::SceneGraph m;
  auto* floor = m.add_entities();
  floor->set_id(1);
  floor->set_kind(sgplan::v1::ENTITY_KIND_FLOOR);
  m.add_nodes()->set_floor_id(1);
  auto* edge = m.add_edges();
  edge->set_source(0);
  edge->set_target(3);
  edge->set_cost(1.0);
  absl::Status s = FromProto(m).status();
  EXPECT_NE(s.message().find("dangling"), std::string::npos) << s;
  m.mutable_edges()->Clear();
  m.add_nodes()->set_floor_id(99);
  s = FromProto(m).status();
  EXPECT_NE(s.message().find("node 1: floor_id 99"), std::string::npos) << s;
  m.mutable_nodes(1)->set_floor_id(1);
  m.add_entities()->set_id(5);  // kind unspecified
  s = FromProto(m).status();
  EXPECT_NE(s.message().find("entities[1] (id 5): kind"), std::string::npos) << s;
  // A grid whose status bytes do not match its size.
  m.mutable_entities()->RemoveLast();
  auto* grid = m.add_grid_floors();
  grid->set_floor_id(1);
  grid->set_rows(1000000);
  grid->set_cols(1000000);
  s = FromProto(m).status();
  EXPECT_NE(s.message().find("grid_floors[0]"), std::string::npos) << s;
}

}  // namespace
}  // namespace sgplan::scene
