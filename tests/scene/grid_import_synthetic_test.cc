// The reference-grid importer on a small synthetic building whose every cell is known: statuses, inflation,
// rooms, stairs, positions, reach labels, and each malformed input's specific error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "absl/strings/str_replace.h"
#include "core/scene/grid_import.h"
#include "core/scene/labeling.h"
#include "tests/scene/scene_test_util.h"

namespace sgplan::scene {
namespace {

using testing::SyntheticBuilding;
using testing::WriteSyntheticBuilding;
using testing::WriteSyntheticFiles;

GridImportOptions Options() {
  GridImportOptions o;
  o.robot_radius = 0.1;  // one cell: orthogonal neighbours of obstacles are inflated
  o.default_reach_distance = 0.3;
  return o;
}

TEST(GridImportSynthetic, CellStatusesFollowTheReadmeRules) {
  const SyntheticBuilding b = WriteSyntheticBuilding("statuses");
  absl::StatusOr<SceneGraph> g = ImportReferenceGrid(b.dir.string(), Options());
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->CellStatusAt(0, 0, 0), CellStatus::kObstacle);   // border wall
  EXPECT_EQ(g->CellStatusAt(1, 5, 0), CellStatus::kInflated);   // next to the wall
  EXPECT_EQ(g->CellStatusAt(2, 2, 0), CellStatus::kFree);       // two cells from the walls
  EXPECT_EQ(g->CellStatusAt(5, 5, 0), CellStatus::kObstacle);   // object footprint
  EXPECT_EQ(g->CellStatusAt(4, 5, 0), CellStatus::kInflated);   // next to the object
  EXPECT_EQ(g->CellStatusAt(4, 4, 0), CellStatus::kFree);       // diagonal to the object
  EXPECT_EQ(g->CellStatusAt(10, 15, 0), CellStatus::kFree);     // the middle of the door
  EXPECT_EQ(g->CellStatusAt(9, 15, 0), CellStatus::kInflated);  // door cell next to the wall
  EXPECT_EQ(g->CellStatusAt(17, 25, 0), CellStatus::kFree);     // stairs portal is free
  EXPECT_EQ(g->CellStatusAt(17, 24, 0), CellStatus::kFree);     // stairs do not inflate
  EXPECT_EQ(g->CellStatusAt(-1, 0, 0), CellStatus::kOutside);
  // Floors can be named by unique id (200) or by map id (1).
  EXPECT_EQ(g->CellStatusAt(17, 25, 200), CellStatus::kFree);
  EXPECT_EQ(g->CellStatusAt(17, 25, 1), CellStatus::kFree);
}

TEST(GridImportSynthetic, FreeCellCountMatchesBruteForceDiskCheck) {
  const SyntheticBuilding b = WriteSyntheticBuilding("count");
  absl::StatusOr<SceneGraph> g = ImportReferenceGrid(b.dir.string(), Options());
  ASSERT_TRUE(g.ok()) << g.status();
  size_t expected = 0;
  const int rows = SyntheticBuilding::kRows, cols = SyntheticBuilding::kCols;
  for (int f = 0; f < 2; ++f) {
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const bool portal = r == 17 && c == 25;
        bool free = b.cats[f][r * cols + c] == 5 && b.rooms[f][r * cols + c] > 5;
        for (int dr = -1; dr <= 1 && free; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (dr * dr + dc * dc > 1 || rr < 0 || cc < 0 || rr >= rows || cc >= cols) continue;
            const uint8_t v = b.cats[f][rr * cols + cc];
            if (v != 5 && v != 4 && v != 3) free = false;
          }
        }
        expected += free || portal;
      }
    }
  }
  EXPECT_EQ(g->num_nodes(), expected);
}

// Rows 0.1 m apart, columns 0.05 m, robot radius 0.1 m: an obstacle inflates one row up and down but two columns
// left and right ((dr 0.1)^2 + (dc 0.05)^2 <= 0.1^2). Floor 1 is the 20 x 30 office inside a one-cell border wall,
// with a stairs portal at (17, 25): free are rows 2..17 and columns 3..26, 16 x 24 = 384 cells (one rule per axis
// in cells, the larger resolution's, would give columns 2..27: 416).
TEST(GridImportSynthetic, InflationFollowsEachAxisResolutionInMetres) {
  SyntheticBuilding b = WriteSyntheticBuilding("anisotropic");
  const std::string floor1 = "ground_z: 3.0";
  const size_t at = b.yaml.rfind("grid_map_resolution: [0.1, 0.1]", b.yaml.find(floor1));
  ASSERT_NE(at, std::string::npos);
  b.yaml.replace(at, std::string("grid_map_resolution: [0.1, 0.1]").size(), "grid_map_resolution: [0.1, 0.05]");
  WriteSyntheticFiles(b);
  absl::StatusOr<SceneGraph> g = ImportReferenceGrid(b.dir.string(), Options());
  ASSERT_TRUE(g.ok()) << g.status();
  size_t free = 0;
  for (int r = 0; r < SyntheticBuilding::kRows; ++r) {
    for (int c = 0; c < SyntheticBuilding::kCols; ++c) free += g->CellStatusAt(r, c, 1) == CellStatus::kFree;
  }
  EXPECT_EQ(free, 384u);
  EXPECT_EQ(g->CellStatusAt(2, 2, 1), CellStatus::kInflated);   // two columns (0.1 m) from the wall
  EXPECT_EQ(g->CellStatusAt(2, 3, 1), CellStatus::kFree);       // three columns (0.15 m)
  EXPECT_EQ(g->CellStatusAt(1, 10, 1), CellStatus::kInflated);  // one row (0.1 m)
  EXPECT_EQ(g->CellStatusAt(2, 10, 1), CellStatus::kFree);      // two rows (0.2 m)
}

TEST(GridImportSynthetic, EntitiesPositionsAndStairs) {
  const SyntheticBuilding b = WriteSyntheticBuilding("entities");
  absl::StatusOr<SceneGraph> g = ImportReferenceGrid(b.dir.string(), Options());
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_EQ(g->name(), "Synthetic");
  EXPECT_EQ(g->floors().size(), 2u);
  EXPECT_EQ(g->rooms().size(), 3u);
  EXPECT_EQ(g->objects().size(), 1u);
  const Entity* table = g->FindObject(103);
  ASSERT_NE(table, nullptr);
  EXPECT_EQ(table->name, "table");
  EXPECT_EQ(table->external_id, 1);
  EXPECT_EQ(table->affordances, (std::vector<std::string>{"place on", "sit at"}));
  ASSERT_EQ(table->properties.size(), 1u);
  EXPECT_EQ(table->properties[0].second, "wood");
  EXPECT_EQ(g->entity(table->parent).id, 101u);
  const EntityIndex kitchen = *g->FindEntity(101);
  ASSERT_EQ(g->connected(kitchen).size(), 1u);
  EXPECT_EQ(g->entity(g->connected(kitchen)[0]).id, 102u);
  EXPECT_FALSE(g->FindRoom(103));  // an object is not a room
  EXPECT_FALSE(g->GetRoom(999).ok());

  absl::StatusOr<NodeIndex> n = g->NodeAtCell(10, 10, 0);
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_NEAR(g->position(*n).x(), 10.5 * 0.1, 1e-12);
  EXPECT_NEAR(g->position(*n).y(), 10.5 * 0.1, 1e-12);
  EXPECT_EQ(g->entity(g->node_room(*n)).id, 101u);
  EXPECT_EQ(g->entity(g->node_floor(*n)).id, 100u);
  const std::optional<GridCell> cell = g->CellOfNode(*n);
  ASSERT_TRUE(cell);
  EXPECT_EQ(cell->row, 10);
  EXPECT_EQ(cell->col, 10);
  // 8-connected costs: straight 0.1, diagonal 0.1 * sqrt(2).
  for (size_t k = 0; k < g->out_targets(*n).size(); ++k) {
    const double d = (g->position(g->out_targets(*n)[k]) - g->position(*n)).norm();
    EXPECT_NEAR(g->out_costs(*n)[k], d, 1e-12);
  }
  EXPECT_EQ(g->out_targets(*n).size(), 8u);
  // Next to the door's inflated cells: 6 moves.
  EXPECT_EQ(g->out_targets(*g->NodeAtCell(10, 14, 0)).size(), 6u);

  absl::StatusOr<NodeIndex> up = g->NodeAtCell(17, 25, 0), down = g->NodeAtCell(17, 25, 1);
  ASSERT_TRUE(up.ok() && down.ok());
  auto cost_to = [&](NodeIndex a, NodeIndex b) {
    for (size_t k = 0; k < g->out_targets(a).size(); ++k) {
      if (g->out_targets(a)[k] == b) return g->out_costs(a)[k];
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(cost_to(*up, *down), 3.5);
  EXPECT_DOUBLE_EQ(cost_to(*down, *up), 3.5);
  EXPECT_EQ(g->CountConnectedComponents(), 1u);

  absl::StatusOr<NodeIndex> inflated = g->NodeAtCell(1, 5, 0);
  EXPECT_EQ(inflated.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(inflated.status().message().find("inflated"), std::string::npos);
  EXPECT_EQ(g->NodeAtCell(20, 0, 0).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(g->NodeAtCell(1, 1, 7).status().code(), absl::StatusCode::kNotFound);
  // Nearest node to a point inside the wall is a free cell of that floor.
  const std::optional<NodeIndex> near = g->NearestNode(Eigen::Vector3d(0.05, 0.05, 2.9));
  ASSERT_TRUE(near);
  EXPECT_EQ(g->entity(g->node_floor(*near)).id, 200u);
  EXPECT_EQ(g->CellOfNode(*near)->row, 2);
  EXPECT_EQ(g->CellOfNode(*near)->col, 2);
}

TEST(GridImportSynthetic, ReachUsesTheSquareWindowAroundTheFootprint) {
  const SyntheticBuilding b = WriteSyntheticBuilding("reach");
  absl::StatusOr<SceneGraph> g = ImportReferenceGrid(b.dir.string(), Options());
  ASSERT_TRUE(g.ok()) << g.status();
  const std::vector<std::string> props = {"reach(object_103)", "enter(room_101)", "enter(floor_200)"};
  absl::StatusOr<Labeling> l = ComputeLabeling(*g, std::span<const std::string>(props));
  ASSERT_TRUE(l.ok()) << l.status();
  auto mask_at = [&](int r, int c, int f) { return l->MaskOf(*g->NodeAtCell(r, c, f)); };
  // Window half-size floor(0.3 / 0.1) = 3 around the footprint rows 5..6, cols 5..6.
  EXPECT_EQ(mask_at(9, 9, 0), 0b011u);  // corner of the window: reached, in the kitchen
  EXPECT_EQ(mask_at(2, 2, 0), 0b011u);
  EXPECT_EQ(mask_at(10, 9, 0), 0b010u);  // one row further: not reached
  EXPECT_EQ(mask_at(9, 10, 0), 0b010u);
  EXPECT_EQ(mask_at(10, 20, 0), 0b000u);  // bedroom
  EXPECT_EQ(mask_at(10, 20, 1), 0b100u);  // floor 1
  // Per-proposition override: 0.5 m -> half-size 5.
  std::vector<Proposition> wide = {Proposition{PropositionKind::kReachObject, 103, 0.5}};
  absl::StatusOr<Labeling> lw = ComputeLabeling(*g, std::span<const Proposition>(wide));
  ASSERT_TRUE(lw.ok());
  EXPECT_EQ(lw->MaskOf(*g->NodeAtCell(11, 11, 0)), 1u);
  EXPECT_EQ(lw->MaskOf(*g->NodeAtCell(12, 11, 0)), 0u);
  // The object's member nodes are its reach set at the default distance.
  EXPECT_EQ(std::vector<NodeIndex>(g->members(*g->FindEntity(103)).begin(), g->members(*g->FindEntity(103)).end()),
            l->proposition_nodes[0]);
}

TEST(GridImportSynthetic, MissingMapNamesTheFile) {
  const SyntheticBuilding b = WriteSyntheticBuilding("missing");
  std::filesystem::remove(b.dir / "cat_maps" / "1.png");
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(s.message().find("cat_maps/1.png"), std::string::npos) << s;
}

TEST(GridImportSynthetic, SizeMismatchWithGridMapSizeIsRefused) {
  SyntheticBuilding b = WriteSyntheticBuilding("mismatch");
  b.yaml = absl::StrReplaceAll(
      b.yaml, {{"grid_map_size: [20, 30]\n    ground_z: 3.0", "grid_map_size: [20, 31]\n    ground_z: 3.0"}});
  WriteSyntheticFiles(b);
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("room_maps/1.png"), std::string::npos) << s;
  EXPECT_NE(s.message().find("grid_map_size"), std::string::npos) << s;
}

TEST(GridImportSynthetic, UnknownRoomIdInMapIsRefused) {
  SyntheticBuilding b = WriteSyntheticBuilding("unknown_room");
  b.rooms[1][5 * SyntheticBuilding::kCols + 5] = 5 + 42;
  WriteSyntheticFiles(b);
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("room id 42"), std::string::npos) << s;
  EXPECT_NE(s.message().find("room_maps/1.png"), std::string::npos) << s;
}

TEST(GridImportSynthetic, BadYamlNamesFileAndLine) {
  SyntheticBuilding b = WriteSyntheticBuilding("bad_yaml");
  b.yaml = absl::StrReplaceAll(b.yaml, {{"name: kitchen", "name: [kitchen"}});
  WriteSyntheticFiles(b);
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("building.yaml:"), std::string::npos) << s;
}

TEST(GridImportSynthetic, MissingFieldNamesTheEntity) {
  SyntheticBuilding b = WriteSyntheticBuilding("missing_field");
  b.yaml = absl::StrReplaceAll(b.yaml, {{"        uuid: 102\n", ""}});
  WriteSyntheticFiles(b);
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("room 2"), std::string::npos) << s;
  EXPECT_NE(s.message().find("'uuid'"), std::string::npos) << s;
}

TEST(GridImportSynthetic, TruncatedPngIsRefusedCleanly) {
  const SyntheticBuilding b = WriteSyntheticBuilding("truncated");
  const std::filesystem::path png = b.dir / "room_maps" / "0.png";
  const std::string bytes = testing::ReadText(png);
  testing::WriteText(png, bytes.substr(0, bytes.size() / 2));
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("room_maps/0.png"), std::string::npos) << s;
}

TEST(GridImportSynthetic, HugeGridMapSizeIsRefusedWithoutAllocating) {
  SyntheticBuilding b = WriteSyntheticBuilding("huge");
  b.yaml = absl::StrReplaceAll(
      b.yaml, {{"grid_map_size: [20, 30]\n    ground_z: 0.0", "grid_map_size: [40000, 25000]\n    ground_z: 0.0"}});
  WriteSyntheticFiles(b);
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("grid_map_size"), std::string::npos) << s;
  EXPECT_NE(s.message().find("floor 0"), std::string::npos) << s;
}

TEST(GridImportSynthetic, PngLargerThanGridMapSizeIsRefusedBeforeDecoding) {
  SyntheticBuilding b = WriteSyntheticBuilding("big_png");
  testing::WriteGrayPng(b.dir / "cat_maps" / "0.png", 3000, 2000, std::vector<uint8_t>(3000 * 2000, 5));
  absl::Status s = ImportReferenceGrid(b.dir.string(), Options()).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("cat_maps/0.png"), std::string::npos) << s;
}

TEST(GridImportSynthetic, UnknownPropositionIdIsNotFound) {
  const SyntheticBuilding b = WriteSyntheticBuilding("unknown_prop");
  absl::StatusOr<SceneGraph> g = ImportReferenceGrid(b.dir.string(), Options());
  ASSERT_TRUE(g.ok());
  const std::vector<std::string> props = {"enter(room_101)", "reach(object_555)"};
  absl::Status s = ComputeLabeling(*g, std::span<const std::string>(props)).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(s.message().find("reach(object_555)"), std::string::npos) << s;
  const std::vector<std::string> wrong_kind = {"enter(room_103)"};  // 103 is an object
  EXPECT_EQ(ComputeLabeling(*g, std::span<const std::string>(wrong_kind)).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace sgplan::scene
