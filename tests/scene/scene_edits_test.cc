// Scene edits on a generated building: blocking isolates exactly the blocked nodes, closing a passage removes every
// edge between the two rooms both ways and nothing else, a cost factor scales the edges at the larger factor of
// their ends, and undoing every edit gives back the graph as loaded, edge for edge.
#include "core/scene/scene_edits.h"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "core/scene/generator.h"

namespace sgplan::scene {
namespace {

const SceneGraph& Building() {
  static const SceneGraph* graph = [] {
    auto built = GenerateBuilding(GeneratorParams::ForNodeCount(20000, 2, 31));
    EXPECT_TRUE(built.ok()) << built.status();
    return new SceneGraph(*std::move(built));
  }();
  return *graph;
}

// Two rooms with an edge between them: the ends of the first edge that leaves a room for another.
std::pair<EntityIndex, EntityIndex> SomePassage(const SceneGraph& g) {
  for (NodeIndex n = 0; n < g.num_nodes(); ++n) {
    for (NodeIndex m : g.out_targets(n)) {
      if (g.node_room(n) != kNoEntity && g.node_room(m) != kNoEntity && g.node_room(n) != g.node_room(m)) {
        return {g.node_room(n), g.node_room(m)};
      }
    }
  }
  ADD_FAILURE() << "no passage between rooms";
  return {kNoEntity, kNoEntity};
}

bool SameEdges(const SceneGraph& a, const SceneGraph& b) {
  return std::ranges::equal(a.edge_offsets(), b.edge_offsets()) &&
         std::ranges::equal(a.edge_targets(), b.edge_targets()) && std::ranges::equal(a.edge_costs(), b.edge_costs());
}

TEST(SceneEditsTest, ABlockedNodeLosesEveryEdgeAndNoOtherNodeDoes) {
  const SceneGraph& g = Building();
  const NodeIndex blocked = static_cast<NodeIndex>(g.num_nodes() / 3);
  ASSERT_FALSE(g.out_targets(blocked).empty());
  SceneEdits edits(g.num_nodes());
  const std::vector<NodeIndex> one = {blocked};
  edits.Block(one, true);
  EditTotals totals;
  const SceneGraph edited = ApplySceneEdits(g, edits, &totals);
  EXPECT_EQ(totals.nodes_blocked, 1u);
  EXPECT_EQ(totals.edges_removed, 2 * g.out_targets(blocked).size());  // out-edges and the reverse in-edges
  EXPECT_TRUE(edited.out_targets(blocked).empty());
  for (NodeIndex n = 0; n < g.num_nodes(); ++n) {
    for (NodeIndex m : edited.out_targets(n)) ASSERT_NE(m, blocked) << "edge " << n << " -> " << m;
  }
  EXPECT_EQ(edited.num_nodes(), g.num_nodes());
  EXPECT_EQ(edited.num_entities(), g.num_entities());
}

TEST(SceneEditsTest, AClosedPassageRemovesEveryEdgeBetweenTheRoomsBothWaysAndNothingElse) {
  const SceneGraph& g = Building();
  const auto [a, b] = SomePassage(g);
  ASSERT_TRUE(RoomsShareAnEdge(g, a, b));
  SceneEdits edits(g.num_nodes());
  edits.SetPassageClosed(b, a, true);  // either order names the passage
  EditTotals totals;
  const SceneGraph edited = ApplySceneEdits(g, edits, &totals);
  EXPECT_GT(totals.edges_removed, 0u);
  EXPECT_EQ(edited.num_edges() + totals.edges_removed, g.num_edges());
  EXPECT_FALSE(RoomsShareAnEdge(edited, a, b));
  EXPECT_EQ(std::ranges::count(edited.connected(a), b), 0);
  EXPECT_EQ(std::ranges::count(edited.connected(b), a), 0);
}

TEST(SceneEditsTest, ACostFactorScalesEdgesByTheLargerFactorOfTheirEnds) {
  const SceneGraph& g = Building();
  FloorRegion region;
  region.floor = g.floors()[0];
  region.centre = g.position(g.members(region.floor)[g.members(region.floor).size() / 2]).head<2>();
  region.radius = 2.0;
  const std::vector<NodeIndex> inside = NodesInRegion(g, region);
  ASSERT_GT(inside.size(), 3u);
  SceneEdits edits(g.num_nodes());
  edits.SetCostFactor(inside, 3.0);
  EditTotals totals;
  const SceneGraph edited = ApplySceneEdits(g, edits, &totals);
  ASSERT_EQ(edited.num_edges(), g.num_edges());
  EXPECT_GT(totals.edges_scaled, 0u);
  for (NodeIndex n = 0; n < g.num_nodes(); ++n) {
    for (size_t i = 0; i < g.out_targets(n).size(); ++i) {
      const NodeIndex m = g.out_targets(n)[i];
      const bool scaled = std::ranges::binary_search(inside, n) || std::ranges::binary_search(inside, m);
      ASSERT_DOUBLE_EQ(edited.out_costs(n)[i], g.out_costs(n)[i] * (scaled ? 3.0 : 1.0)) << n << " -> " << m;
    }
  }
}

TEST(SceneEditsTest, UndoingEveryEditGivesBackTheGraphAsLoaded) {
  const SceneGraph& g = Building();
  const auto [a, b] = SomePassage(g);
  FloorRegion region;
  region.floor = g.floors()[1];
  region.is_disk = false;
  const Eigen::Vector2d p = g.position(g.members(region.floor)[10]).head<2>();
  region.min = p.array() - 1.5;
  region.max = p.array() + 1.5;
  const std::vector<NodeIndex> inside = NodesInRegion(g, region);
  ASSERT_FALSE(inside.empty());
  SceneEdits edits(g.num_nodes());
  edits.Block(inside, true);
  edits.SetPassageClosed(a, b, true);
  edits.SetCostFactor(inside, 2.5);
  ASSERT_FALSE(SameEdges(ApplySceneEdits(g, edits), g));
  edits.Block(inside, false);
  edits.SetPassageClosed(a, b, false);
  edits.SetCostFactor(inside, 1.0);
  const SceneGraph restored = ApplySceneEdits(g, edits);
  EXPECT_TRUE(SameEdges(restored, g));
  EXPECT_TRUE(std::ranges::equal(restored.connected(a), g.connected(a)));
}

}  // namespace
}  // namespace sgplan::scene
