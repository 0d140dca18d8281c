// Spark-DSG import: the shared Hydra file's counts, names and symbols; the mapping on small hand-written graphs
// (edge costs, rooms, adjacency, reach, clearance); and each malformed input's error naming the node or edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/scene/labeling.h"
#include "core/scene/native_format.h"
#include "core/scene/scene_loader.h"
#include "core/scene/spark_dsg_import.h"

namespace sgplan::scene {
namespace {

constexpr uint64_t Symbol(char category, uint64_t index) { return (static_cast<uint64_t>(category) << 56) | index; }

std::filesystem::path SharedDsgDir() { return std::filesystem::path(SGPLAN_SHARED_DIR) / "data" / "spark-dsg"; }

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A small Spark-DSG JSON written the way the library writes it.
class DsgText {
 public:
  DsgText& Place(uint64_t index, double x, double y, double z, double clearance = 1.0) {
    nodes_.push_back(absl::StrCat(R"({"id":)", Symbol('p', index), R"(,"layer":3,"attributes":{"type":)",
                                  R"("PlaceNodeAttributes","position":[)", x, ",", y, ",", z, R"(],"distance":)",
                                  clearance, R"(,"name":"","semantic_label":0}})"));
    return *this;
  }
  DsgText& Room(uint64_t index, double x, double y, double z = 1) {
    nodes_.push_back(absl::StrCat(R"({"id":)", Symbol('R', index), R"(,"layer":4,"attributes":{"type":)",
                                  R"("RoomNodeAttributes","position":[)", x, ",", y, ",", z, R"(],"name":"R()", index,
                                  ")\",\"semantic_label\":21}}"));
    return *this;
  }
  // Newer Spark-DSG: a floors layer (5) under the buildings (then layer 6).
  DsgText& Floor(uint64_t index, double z) {
    nodes_.push_back(absl::StrCat(R"({"id":)", Symbol('F', index), R"(,"layer":5,"attributes":{"type":)",
                                  R"("FloorNodeAttributes","position":[0,0,)", z, R"(],"floor_z":)", z,
                                  R"(,"name":"","semantic_label":0}})"));
    return *this;
  }
  DsgText& Object(uint64_t index, int label, const std::string& lo, const std::string& hi) {
    nodes_.push_back(absl::StrCat(R"({"id":)", Symbol('O', index), R"(,"layer":2,"attributes":{"type":)",
                                  R"("ObjectNodeAttributes","position":[0,0,0],"semantic_label":)", label,
                                  R"(,"name":"O()", index, ")\",\"bounding_box\":{\"type\":\"AABB\",\"min\":[", lo,
                                  R"(],"max":[)", hi, "]}}}"));
    return *this;
  }
  DsgText& Raw(const std::string& node) {
    nodes_.push_back(node);
    return *this;
  }
  DsgText& Edge(uint64_t source, uint64_t target, double weight = -2.5) {
    edges_.push_back(absl::StrCat(R"({"source":)", source, R"(,"target":)", target,
                                  R"(,"info":{"type":"EdgeAttributes","weight":)", weight, R"(,"weighted":true}})"));
    return *this;
  }
  std::string Json() const {
    return absl::StrCat(R"({"directed":false,"edges":[)", absl::StrJoin(edges_, ","),
                        R"(],"layer_ids":[2,3,4,5],"mesh_edges":[],"multigraph":false,"nodes":[)",
                        absl::StrJoin(nodes_, ","), "]}");
  }

 private:
  std::vector<std::string> nodes_;
  std::vector<std::string> edges_;
};

// Two rooms: places p0-p1 in R(0), p2 in R(1); a chain p0-p1-p2; a chair box next to p2.
DsgText TwoRooms() {
  DsgText t;
  t.Place(0, 0, 0, 1).Place(1, 3, 4, 1).Place(2, 3, 8, 1).Room(0, 1, 2).Room(1, 3, 8);
  t.Object(7, 5, "3.2,8.2,0.5", "3.6,8.6,1.2");
  t.Edge(Symbol('p', 0), Symbol('p', 1)).Edge(Symbol('p', 1), Symbol('p', 2));
  t.Edge(Symbol('R', 0), Symbol('p', 0)).Edge(Symbol('R', 0), Symbol('p', 1)).Edge(Symbol('R', 1), Symbol('p', 2));
  return t;
}

absl::StatusOr<SceneGraph> Import(const DsgText& text, SparkDsgImportOptions options = {}) {
  return ImportSparkDsg(text.Json(), "test.json", options);
}

const Entity* EntityNamed(const SceneGraph& graph, std::span<const EntityIndex> kind, const std::string& name) {
  for (EntityIndex e : kind) {
    if (graph.entity(e).name == name) return &graph.entity(e);
  }
  return nullptr;
}

class SharedSparkDsgTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(SharedDsgDir() / "apartment_igx_dsg.json")) {
      GTEST_SKIP() << "Spark-DSG data not found at " << SharedDsgDir() << " (needs ../shared)";
    }
  }
  static std::string Path() { return (SharedDsgDir() / "apartment_igx_dsg.json").string(); }
  static SparkDsgImportOptions WithLabels() {
    SparkDsgImportOptions options;
    auto labels = ParseLabelSpace(ReadFile(SharedDsgDir() / "uhumans2_apartment_label_space.yaml"), "labels");
    EXPECT_TRUE(labels.ok()) << labels.status();
    if (labels.ok()) options.label_names = *labels;
    return options;
  }
};

TEST_F(SharedSparkDsgTest, CountsPlacesRoomsObjectsDroppedEdgesAndComponentsAsTheReadmeStates) {
  absl::StatusOr<SceneGraph> graph = ImportSparkDsgFile(Path(), {});
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->num_nodes(), 437u);
  EXPECT_EQ(graph->rooms().size(), 4u);
  EXPECT_EQ(graph->objects().size(), 27u);
  EXPECT_EQ(graph->floors().size(), 1u);
  EXPECT_EQ(graph->num_edges(), 2u * 1087u);
  EXPECT_EQ(graph->import_report().dropped_edges, 6u);
  EXPECT_EQ(graph->import_report().dropped_nodes, 0u);
  EXPECT_EQ(graph->CountConnectedComponents(), 4u);
  size_t roomless = 0;
  for (NodeIndex n = 0; n < graph->num_nodes(); ++n) roomless += graph->node_room(n) == kNoEntity;
  EXPECT_EQ(roomless, 437u - 423u);  // 423 room-place edges, one per roomed place
}

TEST_F(SharedSparkDsgTest, NamesObjectsFromTheLabelSpaceAndRoomsByTheirSymbols) {
  absl::StatusOr<SceneGraph> graph = ImportSparkDsgFile(Path(), WithLabels());
  ASSERT_TRUE(graph.ok()) << graph.status();
  std::set<std::string> object_names, room_names;
  for (EntityIndex e : graph->objects()) object_names.insert(graph->entity(e).name);
  for (EntityIndex e : graph->rooms()) room_names.insert(graph->entity(e).name);
  EXPECT_TRUE(object_names.contains("chair"));
  EXPECT_TRUE(object_names.contains("couch"));
  EXPECT_FALSE(object_names.contains("O(0)"));
  EXPECT_EQ(room_names, (std::set<std::string>{"R(0)", "R(1)", "R(2)", "R(3)"}));
}

TEST_F(SharedSparkDsgTest, WithoutALabelSpaceObjectsKeepTheGraphsOwnNames) {
  absl::StatusOr<SceneGraph> graph = ImportSparkDsgFile(Path(), {});
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_NE(EntityNamed(*graph, graph->objects(), "O(0)"), nullptr);
}

TEST_F(SharedSparkDsgTest, KeepsEveryPlacesNodeSymbolAndEachEntitysSymbol) {
  absl::StatusOr<SceneGraph> graph = ImportSparkDsgFile(Path(), {});
  ASSERT_TRUE(graph.ok()) << graph.status();
  ASSERT_TRUE(graph->has_node_external_ids());
  std::set<uint64_t> symbols;
  for (NodeIndex n = 0; n < graph->num_nodes(); ++n) {
    const uint64_t symbol = graph->FindNodeExternalId(n).value();
    EXPECT_EQ(FormatNodeSymbol(symbol).substr(0, 2), "p(");
    symbols.insert(symbol);
  }
  EXPECT_EQ(symbols.size(), graph->num_nodes());
  const Entity* room = EntityNamed(*graph, graph->rooms(), "R(2)");
  ASSERT_NE(room, nullptr);
  EXPECT_EQ(FormatNodeSymbol(static_cast<uint64_t>(room->external_id)), "R(2)");
}

TEST_F(SharedSparkDsgTest, RobotRadiusDropsThePlacesWithLessClearanceAndCountsThem) {
  SparkDsgImportOptions options;
  options.robot_radius = 0.5;
  absl::StatusOr<SceneGraph> graph = ImportSparkDsgFile(Path(), options);
  ASSERT_TRUE(graph.ok()) << graph.status();
  // Independent count of the file's place clearances.
  absl::StatusOr<DsgFile> file = ParseSparkDsgJson(ReadFile(Path()), "file");
  ASSERT_TRUE(file.ok());
  size_t narrow = 0;
  for (const DsgNode& node : file->nodes) narrow += node.kind == DsgNodeKind::kPlace && node.distance < 0.5;
  ASSERT_GT(narrow, 0u);
  EXPECT_EQ(graph->import_report().dropped_nodes, narrow);
  EXPECT_EQ(graph->num_nodes(), 437u - narrow);
}

TEST_F(SharedSparkDsgTest, LoaderDetectsTheFormatByContent) {
  EXPECT_TRUE(IsSparkDsgPath(Path()));
  absl::StatusOr<SceneGraph> graph = LoadSceneFromPath(Path(), {});
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->num_nodes(), 437u);
}

TEST(SparkDsgMappingTest, EdgeCostIsTheDistanceBetweenPlacesNotTheFilesWeight) {
  absl::StatusOr<SceneGraph> graph = Import(TwoRooms());
  ASSERT_TRUE(graph.ok()) << graph.status();
  ASSERT_EQ(graph->num_nodes(), 3u);
  ASSERT_EQ(graph->out_costs(0).size(), 1u);
  EXPECT_DOUBLE_EQ(graph->out_costs(0)[0], 5.0);
  EXPECT_DOUBLE_EQ(graph->out_costs(2)[0], 4.0);
}

TEST(SparkDsgMappingTest, RoomsTakeThePlacesOfRoomPlaceEdgesAndConnectAcrossPlaceEdges) {
  absl::StatusOr<SceneGraph> graph = Import(TwoRooms());
  ASSERT_TRUE(graph.ok()) << graph.status();
  ASSERT_EQ(graph->rooms().size(), 2u);
  const EntityIndex r0 = graph->rooms()[0], r1 = graph->rooms()[1];
  EXPECT_EQ(graph->members(r0).size(), 2u);
  EXPECT_EQ(graph->members(r1).size(), 1u);
  ASSERT_EQ(graph->connected(r0).size(), 1u);
  EXPECT_EQ(graph->connected(r0)[0], r1);
}

// Floors from the graph's floors layer, lowest first: rooms by their room-floor edge, else by height; places in no
// room (the stairs) by height; the building above the floors is not a floor of its own.
TEST(SparkDsgMappingTest, AFloorsLayerGivesTheFloorsAndRoomsAndPlacesLandOnThem) {
  DsgText text;
  text.Floor(1, 3.3).Floor(0, 0.0);
  text.Raw(absl::StrCat(R"({"id":)", Symbol('B', 0), R"(,"layer":6,"attributes":{"type":"SemanticNodeAttributes",)",
                        R"("position":[0,0,0],"name":"","semantic_label":0}})"));
  text.Room(0, 0, 0, 1.0).Room(1, 0, 0, 4.3).Room(2, 5, 0, 4.5);
  text.Place(0, 0, 0, 1.0).Place(1, 0, 0, 4.3).Place(2, 1, 0, 2.0).Place(3, 5, 0, 4.5);
  text.Edge(Symbol('R', 0), Symbol('F', 0)).Edge(Symbol('R', 1), Symbol('F', 1));
  text.Edge(Symbol('F', 0), Symbol('B', 0)).Edge(Symbol('F', 1), Symbol('B', 0));
  text.Edge(Symbol('R', 0), Symbol('p', 0)).Edge(Symbol('R', 1), Symbol('p', 1)).Edge(Symbol('R', 2), Symbol('p', 3));
  text.Edge(Symbol('p', 0), Symbol('p', 2)).Edge(Symbol('p', 2), Symbol('p', 1)).Edge(Symbol('p', 1), Symbol('p', 3));
  absl::StatusOr<SceneGraph> graph = Import(text);
  ASSERT_TRUE(graph.ok()) << graph.status();
  ASSERT_EQ(graph->floors().size(), 2u);
  const EntityIndex ground = graph->floors()[0], upper = graph->floors()[1];
  EXPECT_EQ(graph->entity(ground).name, "F(0)");
  EXPECT_EQ(graph->entity(upper).name, "F(1)");
  auto floor_of_place = [&](uint64_t index) {
    for (NodeIndex n = 0; n < graph->num_nodes(); ++n) {
      if (graph->FindNodeExternalId(n) == Symbol('p', index)) return graph->node_floor(n);
    }
    return kNoEntity;
  };
  EXPECT_EQ(floor_of_place(0), ground);
  EXPECT_EQ(floor_of_place(1), upper);
  EXPECT_EQ(floor_of_place(2), ground);  // the stairs' place, in no room, at 2.0 m
  EXPECT_EQ(floor_of_place(3), upper);   // R(2) has no room-floor edge: its height puts it upstairs
  const Entity* r2 = EntityNamed(*graph, graph->rooms(), "R(2)");
  ASSERT_NE(r2, nullptr);
  EXPECT_EQ(r2->parent, upper);
}

TEST(SparkDsgMappingTest, RoomRoomEdgesConnectRoomsWithoutACrossingPlaceEdge) {
  DsgText text;
  text.Place(0, 0, 0, 1).Place(1, 9, 0, 1).Room(0, 0, 0).Room(1, 9, 0);
  text.Edge(Symbol('R', 0), Symbol('p', 0)).Edge(Symbol('R', 1), Symbol('p', 1)).Edge(Symbol('R', 0), Symbol('R', 1));
  absl::StatusOr<SceneGraph> graph = Import(text);
  ASSERT_TRUE(graph.ok()) << graph.status();
  ASSERT_EQ(graph->connected(graph->rooms()[0]).size(), 1u);
  EXPECT_EQ(graph->CountConnectedComponents(), 2u);
}

TEST(SparkDsgMappingTest, ReachHoldsAtLinkedPlacesAndWithinTheReachDistanceOfTheBoxIn3d) {
  DsgText text = TwoRooms();
  text.Place(3, 3.4, 8.4, 4.0);  // right above the chair: 2.8 m over the box's top
  text.Edge(Symbol('O', 7), Symbol('p', 0));
  SparkDsgImportOptions options;
  options.default_reach_distance = 1.0;
  absl::StatusOr<SceneGraph> graph = Import(text, options);
  ASSERT_TRUE(graph.ok()) << graph.status();
  ASSERT_EQ(graph->objects().size(), 1u);
  const Entity& chair = graph->entity(graph->objects()[0]);
  const std::vector<std::string> props = {absl::StrCat("reach(object_", chair.id, ")")};
  absl::StatusOr<Labeling> labeling = ComputeLabeling(*graph, props);
  ASSERT_TRUE(labeling.ok()) << labeling.status();
  // p0 (linked by an edge), p2 (0.37 m from the box); not p1 (far) nor p3 (above, out of reach in 3-D).
  EXPECT_EQ(labeling->proposition_nodes[0], (std::vector<NodeIndex>{0, 2}));
}

TEST(SparkDsgMappingTest, ObjectsAreNamedFromTheLabelSpaceWhenGiven) {
  SparkDsgImportOptions options;
  options.label_names = {{5, "chair"}};
  absl::StatusOr<SceneGraph> graph = Import(TwoRooms(), options);
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->entity(graph->objects()[0]).name, "chair");
  // The object's room is the room of its nearest place (it has no object-place edge).
  EXPECT_EQ(graph->entity(graph->entity(graph->objects()[0]).parent).name, "R(1)");
}

TEST(SparkDsgMappingTest, DanglingEdgesAreCountedAndSkipped) {
  DsgText text = TwoRooms();
  text.Edge(Symbol('O', 7), Symbol('p', 99)).Edge(Symbol('p', 98), Symbol('p', 0));
  absl::StatusOr<SceneGraph> graph = Import(text);
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->import_report().dropped_edges, 2u);
  EXPECT_EQ(graph->num_edges(), 4u);
}

TEST(SparkDsgMappingTest, AgentPosesAreNotPartOfTheSceneAndTheirEdgesAreNotDangling) {
  DsgText text = TwoRooms();
  text.Raw(absl::StrCat(R"({"id":)", Symbol('a', 0), R"(,"layer":2,"attributes":{"type":"AgentNodeAttributes",)",
                        R"("position":[0,0,0]}})"));
  text.Edge(Symbol('a', 0), Symbol('p', 0));
  absl::StatusOr<SceneGraph> graph = Import(text);
  ASSERT_TRUE(graph.ok()) << graph.status();
  EXPECT_EQ(graph->num_nodes(), 3u);
  EXPECT_EQ(graph->import_report().dropped_edges, 0u);
}

TEST(SparkDsgMappingTest, NativeRoundTripKeepsNodeSymbols) {
  absl::StatusOr<SceneGraph> graph = Import(TwoRooms());
  ASSERT_TRUE(graph.ok()) << graph.status();
  absl::StatusOr<std::string> bytes = SerializeScene(*graph, NativeEncoding::kBinary);
  ASSERT_TRUE(bytes.ok());
  absl::StatusOr<SceneGraph> back = ParseScene(*bytes, NativeEncoding::kBinary, "round trip");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->FindNodeExternalId(2), Symbol('p', 2));
}

TEST(SparkDsgSymbolTest, PrintsNodeSymbolsAsSparkDsgDoes) {
  EXPECT_EQ(FormatNodeSymbol(Symbol('p', 12)), "p(12)");
  EXPECT_EQ(FormatNodeSymbol(8070450532247929308u), "p(476)");
  EXPECT_EQ(FormatNodeSymbol(42), "42");
}

TEST(SparkDsgDetectionTest, TellsSparkDsgFromNativeJson) {
  EXPECT_TRUE(LooksLikeSparkDsgJson(TwoRooms().Json()));
  EXPECT_FALSE(LooksLikeSparkDsgJson(R"({"name":"x","nodes":[],"edges":[],"entities":[]})"));
  EXPECT_FALSE(LooksLikeSparkDsgJson("not json"));
}

// --- Malformed input: InvalidArgument naming the node or edge -------------------------------------------------

void ExpectInvalid(const std::string& json, const std::string& needle) {
  absl::StatusOr<SceneGraph> graph = ImportSparkDsg(json, "bad.json", {});
  ASSERT_FALSE(graph.ok()) << "accepted: " << json.substr(0, 200);
  EXPECT_EQ(graph.status().code(), absl::StatusCode::kInvalidArgument) << graph.status();
  EXPECT_NE(graph.status().message().find(needle), std::string::npos) << graph.status() << "\nwanted: " << needle;
  EXPECT_NE(graph.status().message().find("bad.json"), std::string::npos) << graph.status();
}

TEST(SparkDsgMalformedTest, DuplicateNodeIdNamesTheNodeAndBothPositions) {
  DsgText text = TwoRooms();
  text.Place(1, 5, 5, 1);
  ExpectInvalid(text.Json(), "node p(1) (nodes[6]) has the id of nodes[1]");
}

TEST(SparkDsgMalformedTest, NonFinitePositionNamesTheNode) {
  DsgText text = TwoRooms();
  text.Raw(absl::StrCat(R"({"id":)", Symbol('p', 4), R"(,"layer":3,"attributes":{"type":"PlaceNodeAttributes",)",
                        R"("position":[1,null,2],"distance":1}})"));
  ExpectInvalid(text.Json(), "node p(4) (nodes[6]): 'position' is not finite");
}

TEST(SparkDsgMalformedTest, OverflowingPositionIsNotFinite) {
  DsgText text = TwoRooms();
  text.Raw(absl::StrCat(R"({"id":)", Symbol('p', 4), R"(,"layer":3,"attributes":{"type":"PlaceNodeAttributes",)",
                        R"("position":[1,1e999,2],"distance":1}})"));
  ExpectInvalid(text.Json(), "(in nodes[6]): [json.exception.out_of_range.406] number overflow");
}

TEST(SparkDsgMalformedTest, PlaceWithoutClearanceNamesTheNode) {
  DsgText text = TwoRooms();
  text.Raw(absl::StrCat(R"({"id":)", Symbol('p', 4), R"(,"layer":3,"attributes":{"type":"PlaceNodeAttributes",)",
                        R"("position":[1,1,2]}})"));
  ExpectInvalid(text.Json(), "node p(4) (nodes[6]): place has no finite clearance");
}

TEST(SparkDsgMalformedTest, EdgeWithoutTargetNamesTheEdge) {
  ExpectInvalid(R"({"directed":false,"edges":[{"source":1}],"layer_ids":[3],"nodes":[]})", "edges[0]");
}

TEST(SparkDsgMalformedTest, NoPlacesIsRefused) {
  DsgText text;
  text.Room(0, 0, 0);
  ExpectInvalid(text.Json(), "no places");
}

TEST(SparkDsgMalformedTest, RobotRadiusAbovePlacesClearanceIsRefusedWithTheCount) {
  SparkDsgImportOptions options;
  options.robot_radius = 2.0;
  absl::StatusOr<SceneGraph> graph = Import(TwoRooms(), options);
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(graph.status().message().find("drops all 3 places"), std::string::npos) << graph.status();
}

TEST(SparkDsgMalformedTest, JsonThatIsNotASceneGraphIsRefused) {
  ExpectInvalid(R"({"name":"a native scene?","entities":[]})", "not a Spark-DSG scene graph");
  ExpectInvalid(R"([1,2,3])", "not an object");
  ExpectInvalid(R"({"nodes":{"a":1},"edges":[]})", "'nodes' is not an array");
}

TEST(SparkDsgMalformedTest, BytesThatAreNotJsonNameTheByteOffset) {
  ExpectInvalid(R"({"nodes":[{"id":1,)", "not JSON");
  ExpectInvalid("", "not JSON");
}

TEST(SparkDsgMalformedTest, NestingDeeperThanTheLimitIsRefused) {
  const std::string deep =
      absl::StrCat(R"({"nodes":[],"edges":[],"x":)", std::string(100000, '['), std::string(100000, ']'), "}");
  ExpectInvalid(deep, "nests deeper than");
}

TEST(SparkDsgMalformedTest, InputOverTheSizeLimitIsRefusedBeforeParsing) {
  SparkDsgImportOptions options;
  options.limits.max_bytes = 100;
  absl::StatusOr<SceneGraph> graph = Import(TwoRooms(), options);
  ASSERT_FALSE(graph.ok());
  EXPECT_EQ(graph.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(graph.status().message().find("over the Spark-DSG limit"), std::string::npos) << graph.status();
}

TEST(SparkDsgLabelSpaceTest, MalformedLabelSpacesNameTheEntry) {
  EXPECT_EQ(ParseLabelSpace("label_names: [{label: 1, name: a}, {label: 1, name: b}]", "l").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_NE(ParseLabelSpace("label_names: [{name: a}]", "l").status().message().find("label_names[0]"),
            std::string::npos);
  EXPECT_NE(ParseLabelSpace("foo: 1", "l").status().message().find("no 'label_names'"), std::string::npos);
  EXPECT_EQ(ParseLabelSpace("label_names: [{label: 5, name: chair}]", "l")->at(5), "chair");
}

}  // namespace
}  // namespace sgplan::scene
