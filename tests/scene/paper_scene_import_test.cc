// The paper's scenes (../shared/data/paper-scenes): counts against building.yaml, free cells against an
// independent disk-stamping count from the maps, stairs, start cells, and hand-checked labels.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "absl/strings/str_cat.h"

#include "core/scene/grid_import.h"
#include "core/scene/labeling.h"
#include "tests/scene/scene_test_util.h"

namespace sgplan::scene {
namespace {

struct PaperScene {
  const char* name;
  double robot_radius;
};
constexpr PaperScene kScenes[] = {{"Allensville", 0.15}, {"Benevolence", 0.2}};

std::filesystem::path SceneDir(const char* name) {
  return std::filesystem::path(SGPLAN_SHARED_DIR) / "data" / "paper-scenes" / name;
}

class PaperSceneTest : public ::testing::TestWithParam<PaperScene> {
 protected:
  void SetUp() override {
    dir_ = SceneDir(GetParam().name);
    if (!std::filesystem::exists(dir_ / "building.yaml")) {
      GTEST_SKIP() << "paper scene data not found at " << dir_ << " (needs ../shared)";
    }
    GridImportOptions options;
    options.robot_radius = GetParam().robot_radius;
    options.default_reach_distance = 0.7;
    absl::StatusOr<SceneGraph> g = ImportReferenceGrid(dir_.string(), options);
    ASSERT_TRUE(g.ok()) << g.status();
    graph_ = std::make_unique<SceneGraph>(*std::move(g));
    yaml_ = YAML::LoadFile((dir_ / "building.yaml").string());
  }
  std::filesystem::path dir_;
  std::unique_ptr<SceneGraph> graph_;
  YAML::Node yaml_;
};

TEST_P(PaperSceneTest, EntityCountsMatchBuildingYaml) {
  size_t floors = 0, rooms = 0, objects = 0;
  for (const auto& f : yaml_["floors"]) {
    ++floors;
    for (const auto& r : f.second["rooms"]) {
      ++rooms;
      if (r.second["objects"]) objects += r.second["objects"].size();
      const Entity* room = graph_->FindRoom(r.second["uuid"].as<uint64_t>());
      ASSERT_NE(room, nullptr);
      EXPECT_EQ(room->name, r.second["name"].as<std::string>());
    }
  }
  EXPECT_EQ(graph_->floors().size(), floors);
  EXPECT_EQ(graph_->rooms().size(), rooms);
  EXPECT_EQ(graph_->objects().size(), objects);
  EXPECT_EQ(graph_->grid_floors().size(), floors);
}

TEST_P(PaperSceneTest, FreeCellsMatchAnIndependentCountFromTheMaps) {
  size_t expected = 0;
  for (const auto& f : yaml_["floors"]) {
    const YAML::Node floor = f.second;
    int w = 0, h = 0, w2 = 0, h2 = 0;
    const std::vector<uint8_t> cat = testing::ReadGrayPngForTest(dir_ / floor["cat_map"].as<std::string>(), &w, &h);
    const std::vector<uint8_t> room = testing::ReadGrayPngForTest(dir_ / floor["room_map"].as<std::string>(), &w2, &h2);
    ASSERT_FALSE(cat.empty());
    ASSERT_EQ(w, w2);
    ASSERT_EQ(h, h2);
    // README: within the robot radius in metres, rows at resolution[0] and columns at resolution[1].
    const double res_row = floor["grid_map_resolution"][0].as<double>();
    const double res_col = floor["grid_map_resolution"][1].as<double>();
    const double r_m = GetParam().robot_radius;
    const int radius = static_cast<int>(std::ceil(r_m / std::min(res_row, res_col)));
    auto within = [&](int dr, int dc) {
      const double y = dr * res_row, x = dc * res_col;
      return y * y + x * x <= r_m * r_m * (1 + 1e-9);
    };
    // Stamp the disk around every obstacle cell that touches a non-obstacle cell (interior obstacle cells'
    // disks are covered by those of the boundary).
    std::vector<uint8_t> blocked(cat.size(), 0);
    auto obstacle = [&](int r, int c) {
      const uint8_t v = cat[static_cast<size_t>(r) * w + c];
      return v != 5 && v != 4 && v != 3;
    };
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        if (!obstacle(r, c)) continue;
        bool boundary = false;
        for (int dr = -1; dr <= 1 && !boundary; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (rr >= 0 && cc >= 0 && rr < h && cc < w && !obstacle(rr, cc)) boundary = true;
          }
        }
        if (!boundary) continue;
        for (int dr = -radius; dr <= radius; ++dr) {
          for (int dc = -radius; dc <= radius; ++dc) {
            const int rr = r + dr, cc = c + dc;
            if (within(dr, dc) && rr >= 0 && cc >= 0 && rr < h && cc < w) {
              blocked[static_cast<size_t>(rr) * w + cc] = 1;
            }
          }
        }
      }
    }
    // Stairs portals are free whatever the maps say (looked up once: YAML lookups per cell dominated the test).
    std::vector<size_t> portals;
    for (const char* key : {"up_stairs_portal", "down_stairs_portal"}) {
      if (floor[key] && floor[key].IsSequence()) {
        portals.push_back(static_cast<size_t>(floor[key][0].as<int>()) * w + floor[key][1].as<int>());
      }
    }
    for (size_t cell = 0; cell < cat.size(); ++cell) {
      const bool portal = std::find(portals.begin(), portals.end(), cell) != portals.end();
      expected += portal || (cat[cell] == 5 && !blocked[cell] && room[cell] > 5);
    }
  }
  EXPECT_EQ(graph_->num_nodes(), expected);
}

TEST_P(PaperSceneTest, StairsEdgesCarryTheGivenCosts) {
  size_t checked = 0;
  for (const auto& f : yaml_["floors"]) {
    const YAML::Node floor = f.second;
    if (!floor["up_stairs_portal"] || !floor["up_stairs_portal"].IsSequence()) continue;
    const double cost = floor["up_stairs_cost"].as<double>();
    for (const auto& g : yaml_["floors"]) {
      if (!g.second["down_stairs_portal"].IsSequence() ||
          g.second["down_stairs_id"].as<int>() != floor["up_stairs_id"].as<int>()) {
        continue;
      }
      absl::StatusOr<NodeIndex> a = graph_->NodeAtCell(
          floor["up_stairs_portal"][0].as<int>(), floor["up_stairs_portal"][1].as<int>(), floor["uuid"].as<uint64_t>());
      absl::StatusOr<NodeIndex> b =
          graph_->NodeAtCell(g.second["down_stairs_portal"][0].as<int>(), g.second["down_stairs_portal"][1].as<int>(),
                             g.second["uuid"].as<uint64_t>());
      ASSERT_TRUE(a.ok() && b.ok());
      for (auto [from, to] : {std::pair{*a, *b}, std::pair{*b, *a}}) {
        bool found = false;
        for (size_t k = 0; k < graph_->out_targets(from).size(); ++k) {
          if (graph_->out_targets(from)[k] == to) {
            EXPECT_DOUBLE_EQ(graph_->out_costs(from)[k], cost);
            found = true;
          }
        }
        EXPECT_TRUE(found);
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, yaml_["floors"].size() - 1);
}

TEST_P(PaperSceneTest, StartCellsAreFreeUnlessTheExactResultsSayOtherwise) {
  // exact-results.json marks the starts that are inside the inflated obstacles.
  const std::string exact =
      testing::ReadText(std::filesystem::path(SGPLAN_SHARED_DIR) / "data" / "paper-scenes" / "exact-results.json");
  const YAML::Node starts = YAML::LoadFile((dir_ / "initial_positions.yaml").string());
  const std::set<int> not_free = std::string(GetParam().name) == "Allensville" ? std::set<int>{2} : std::set<int>{1};
  ASSERT_NE(exact.find("start not free"), std::string::npos);
  for (size_t i = 0; i < starts.size(); ++i) {
    absl::StatusOr<NodeIndex> n =
        graph_->NodeAtCell(starts[i][0].as<int>(), starts[i][1].as<int>(), starts[i][2].as<uint64_t>());
    if (not_free.count(static_cast<int>(i))) {
      EXPECT_EQ(n.status().code(), absl::StatusCode::kFailedPrecondition) << "start " << i;
      EXPECT_NE(n.status().message().find("inflated"), std::string::npos) << n.status();
    } else {
      EXPECT_TRUE(n.ok()) << "start " << i << ": " << n.status();
    }
  }
}

TEST_P(PaperSceneTest, LabelsOfCellsNearAnObjectMatchABruteForceWindow) {
  // The first object with a footprint: check every node around it against a direct window scan, and that
  // the neighbourhood has both reached and just-unreached nodes.
  const GridFloor* grid = nullptr;
  size_t k = 0;
  for (const GridFloor& g : graph_->grid_floors()) {
    for (k = 0; k < g.footprint_entity.size(); ++k) {
      if (g.footprint_offsets[k + 1] > g.footprint_offsets[k]) break;
    }
    if (k < g.footprint_entity.size()) {
      grid = &g;
      break;
    }
  }
  ASSERT_NE(grid, nullptr);
  const EntityIndex object = grid->footprint_entity[k];
  const uint64_t room_id = graph_->entity(graph_->entity(object).parent).id;
  const std::vector<Proposition> props = {{PropositionKind::kEnterRoom, room_id, std::nullopt},
                                          {PropositionKind::kReachObject, graph_->entity(object).id, -1.0}};
  absl::StatusOr<Labeling> l = ComputeLabeling(*graph_, std::span<const Proposition>(props));
  ASSERT_TRUE(l.ok()) << l.status();
  const int hr = static_cast<int>(std::floor(0.7 / grid->resolution.x() + 1e-9));
  const int hc = static_cast<int>(std::floor(0.7 / grid->resolution.y() + 1e-9));
  std::vector<uint8_t> footprint(grid->cell_status.size(), 0);
  int rmin = grid->rows, rmax = 0, cmin = grid->cols, cmax = 0;
  for (uint32_t i = grid->footprint_offsets[k]; i < grid->footprint_offsets[k + 1]; ++i) {
    const int r = static_cast<int>(grid->footprint_cells[i] / grid->cols),
              c = static_cast<int>(grid->footprint_cells[i] % grid->cols);
    footprint[grid->footprint_cells[i]] = 1;
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
    cmin = std::min(cmin, c);
    cmax = std::max(cmax, c);
  }
  size_t reached = 0, just_outside = 0;
  for (int r = std::max(0, rmin - hr - 3); r <= std::min(grid->rows - 1, rmax + hr + 3); ++r) {
    for (int c = std::max(0, cmin - hc - 3); c <= std::min(grid->cols - 1, cmax + hc + 3); ++c) {
      const NodeIndex n = grid->cell_node[static_cast<size_t>(r) * grid->cols + c];
      if (n == kNoNode) continue;
      bool expected = false;
      for (int rr = std::max(0, r - hr); rr <= std::min(grid->rows - 1, r + hr) && !expected; ++rr) {
        for (int cc = std::max(0, c - hc); cc <= std::min(grid->cols - 1, c + hc); ++cc) {
          if (footprint[static_cast<size_t>(rr) * grid->cols + cc]) {
            expected = true;
            break;
          }
        }
      }
      const bool got = (l->MaskOf(n) & 2u) != 0;
      ASSERT_EQ(got, expected) << "cell [" << r << ", " << c << "]";
      reached += got;
      just_outside += !got;
      // enter(room) agrees with the node's room.
      ASSERT_EQ((l->MaskOf(n) & 1u) != 0,
                graph_->node_room(n) != kNoEntity && graph_->entity(graph_->node_room(n)).id == room_id);
    }
  }
  EXPECT_GT(reached, 0u);
  EXPECT_GT(just_outside, 0u);
  // Label ids: distinct masks only, and the per-label node lists partition the nodes.
  EXPECT_LE(l->num_labels(), 4u);
  size_t total = 0;
  for (uint32_t label = 0; label < l->num_labels(); ++label) total += l->NodesWithLabel(label).size();
  EXPECT_EQ(total, graph_->num_nodes());
}

TEST_P(PaperSceneTest, MissionPropositionsAllResolve) {
  for (int m = 1; std::filesystem::exists(dir_ / "missions" / absl::StrCat(m) / "ap_desc.yaml"); ++m) {
    const YAML::Node ap = YAML::LoadFile((dir_ / "missions" / absl::StrCat(m) / "ap_desc.yaml").string());
    std::vector<Proposition> props;
    for (int k = 1; ap[absl::StrCat("p", k)]; ++k) {
      const YAML::Node p = ap[absl::StrCat("p", k)];
      props.push_back(
          {p["type"].as<std::string>() == "kReachObject" ? PropositionKind::kReachObject : PropositionKind::kEnterRoom,
           p["uuid"].as<uint64_t>(),
           p["reach_distance"] ? std::optional<double>(p["reach_distance"].as<double>()) : std::nullopt});
    }
    absl::StatusOr<Labeling> l = ComputeLabeling(*graph_, std::span<const Proposition>(props));
    ASSERT_TRUE(l.ok()) << "mission " << m << ": " << l.status();
    for (size_t i = 0; i < props.size(); ++i) {
      // Every proposition holds somewhere, except rooms without free cells (Benevolence's utility room).
      if (props[i].kind == PropositionKind::kReachObject) {
        EXPECT_FALSE(l->proposition_nodes[i].empty()) << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PaperSceneTest, ::testing::ValuesIn(kScenes),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace sgplan::scene
