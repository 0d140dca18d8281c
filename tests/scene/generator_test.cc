// Generator: deterministic per seed, different across seeds, connected, sized by parameters, with rooms,
// doors, stairs and objects with affordances; the demo scene; parameter errors.
#include "core/scene/generator.h"

#include <gtest/gtest.h>

#include <set>

#include "core/scene/attribute_hierarchy.h"
#include "core/scene/labeling.h"
#include "core/scene/native_format.h"

namespace sgplan::scene {
namespace {

std::string Bytes(const SceneGraph& g) { return *SerializeScene(g, NativeEncoding::kBinary); }

TEST(Generator, SameSeedGivesTheSameBuilding) {
  GeneratorParams p;
  p.seed = 99;
  p.floors = 3;
  absl::StatusOr<SceneGraph> a = GenerateBuilding(p), b = GenerateBuilding(p);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(Bytes(*a), Bytes(*b));
  p.seed = 100;
  absl::StatusOr<SceneGraph> c = GenerateBuilding(p);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(Bytes(*a), Bytes(*c));
}

TEST(Generator, FixedSeedGivesAPinnedBuilding) {
  // Pins the PRNG and layout so a platform or refactoring change that alters generated scenes is noticed.
  absl::StatusOr<SceneGraph> demo = DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  EXPECT_EQ(demo->num_nodes(), 18917u);
  EXPECT_EQ(demo->num_edges(), 144360u);
  EXPECT_EQ(demo->objects().size(), 25u);
}

TEST(Generator, BuildingsAreConnectedWithStairsBetweenFloors) {
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    GeneratorParams p;
    p.seed = seed;
    p.floors = 3;
    p.rooms_per_floor = 7;
    absl::StatusOr<SceneGraph> g = GenerateBuilding(p);
    ASSERT_TRUE(g.ok()) << g.status();
    EXPECT_EQ(g->CountConnectedComponents(), 1u) << "seed " << seed;
    EXPECT_EQ(g->floors().size(), 3u);
    EXPECT_EQ(g->rooms().size(), 3u * 8u);  // 7 rooms + a corridor per floor
    // Every room has a free cell and is connected to some room (through a door).
    for (EntityIndex r : g->rooms()) {
      EXPECT_FALSE(g->members(r).empty()) << g->entity(r).name;
      EXPECT_FALSE(g->connected(r).empty()) << g->entity(r).name;
    }
    // Stairs: edges between floors.
    size_t cross_floor = 0;
    for (NodeIndex n = 0; n < g->num_nodes(); ++n) {
      for (NodeIndex t : g->out_targets(n)) cross_floor += g->node_floor(n) != g->node_floor(t);
    }
    EXPECT_EQ(cross_floor, 2u * 2u);
  }
}

TEST(Generator, RoomsAndObjectsHaveCategoriesAndAffordances) {
  absl::StatusOr<SceneGraph> g = DemoScene();
  ASSERT_TRUE(g.ok());
  std::set<std::string> room_names;
  for (EntityIndex r : g->rooms()) room_names.insert(g->entity(r).name);
  EXPECT_TRUE(room_names.count("corridor"));
  EXPECT_GE(room_names.size(), 4u);
  ASSERT_FALSE(g->objects().empty());
  for (EntityIndex o : g->objects()) {
    EXPECT_FALSE(g->entity(o).affordances.empty());
    EXPECT_EQ(g->entity(g->entity(o).parent).kind, EntityKind::kRoom);
    EXPECT_FALSE(g->members(o).empty()) << "object " << g->entity(o).id << " cannot be reached";
  }
  EXPECT_TRUE(g->has_grid());
  EXPECT_EQ(g->grid_floors().size(), 2u);
  // Every proposition of the scene can be labelled.
  std::vector<std::string> props;
  for (EntityIndex r : g->rooms()) props.push_back("enter(room_" + std::to_string(g->entity(r).id) + ")");
  for (EntityIndex o : g->objects()) props.push_back("reach(object_" + std::to_string(g->entity(o).id) + ")");
  ASSERT_LE(props.size(), 64u);
  absl::StatusOr<Labeling> l = ComputeLabeling(*g, std::span<const std::string>(props));
  ASSERT_TRUE(l.ok()) << l.status();
  EXPECT_LT(l->num_labels(), 200u);
}

TEST(Generator, DemoSceneIsSmall) {
  absl::StatusOr<SceneGraph> g = DemoScene();
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->floors().size(), 2u);
  EXPECT_GT(g->num_nodes(), 10000u);
  EXPECT_LT(g->num_nodes(), 40000u);
  EXPECT_LT(BuildAttributeHierarchy(*g).bytes, 4000u);
}

TEST(Generator, ForNodeCountHitsTheRequestedSize) {
  for (uint64_t n : {1000ull, 30000ull, 300000ull}) {
    absl::StatusOr<SceneGraph> g = GenerateBuilding(GeneratorParams::ForNodeCount(n, 2, 5));
    ASSERT_TRUE(g.ok()) << g.status();
    EXPECT_GT(g->num_nodes(), n / 2) << n;
    EXPECT_LT(g->num_nodes(), n * 2) << n;
  }
}

TEST(Generator, BadParametersNameTheParameter) {
  GeneratorParams p;
  p.floors = 0;
  EXPECT_NE(GenerateBuilding(p).status().message().find("floors"), std::string::npos);
  p = GeneratorParams();
  p.room_cells = 3;
  EXPECT_NE(GenerateBuilding(p).status().message().find("room_cells"), std::string::npos);
  p = GeneratorParams();
  p.resolution = -1;
  EXPECT_NE(GenerateBuilding(p).status().message().find("resolution"), std::string::npos);
  p = GeneratorParams();
  p.rooms_per_floor = 100000;
  p.room_cells = 4000;
  EXPECT_EQ(GenerateBuilding(p).status().code(), absl::StatusCode::kInvalidArgument);  // too many cells
}

}  // namespace
}  // namespace sgplan::scene
