// Scene edits on a generated building: blocking isolates exactly the blocked nodes, closing a passage removes every
// edge between the two rooms both ways and nothing else, a cost factor scales the edges at the larger factor of
// their ends, undoing every edit gives back the graph as loaded, edge for edge, and CostsAtLeast holds exactly when
// no edge got cheaper.
#include "core/scene/scene_edits.h"

#include <algorithm>
#include <optional>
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

TEST(SceneEditsTest, CostsAtLeastHoldsForMoreBlockedClosedOrCrowdedAndFailsForAnyUndoing) {
  const SceneGraph& g = Building();
  const auto [a, b] = SomePassage(g);
  const std::vector<NodeIndex> some = {1, 2, 3};
  SceneEdits base(g.num_nodes());
  base.Block(some, true);
  base.SetPassageClosed(a, b, true);
  base.SetCostFactor(std::vector<NodeIndex>{10, 11}, 2.0);
  EXPECT_TRUE(base.CostsAtLeast(SceneEdits(g.num_nodes()))) << "every edit costs at least the loaded graph";
  EXPECT_TRUE(base.CostsAtLeast(base));

  SceneEdits more = base;
  more.Block(std::vector<NodeIndex>{7}, true);
  more.SetCostFactor(std::vector<NodeIndex>{10}, 5.0);
  EXPECT_TRUE(more.CostsAtLeast(base));
  EXPECT_FALSE(base.CostsAtLeast(more));

  SceneEdits unblocked = base;
  unblocked.Block(std::vector<NodeIndex>{2}, false);
  EXPECT_FALSE(unblocked.CostsAtLeast(base));
  SceneEdits opened = base;
  opened.SetPassageClosed(a, b, false);
  EXPECT_FALSE(opened.CostsAtLeast(base));
  SceneEdits cheaper = base;
  cheaper.SetCostFactor(std::vector<NodeIndex>{11}, 1.5);
  EXPECT_FALSE(cheaper.CostsAtLeast(base));
  EXPECT_FALSE(base.CostsAtLeast(SceneEdits(g.num_nodes() + 1))) << "edits of another graph";
}

TEST(SceneEditsTest, AVersionKeepsEveryNodeEntityAndCellOfTheLoadedGraph) {
  const SceneGraph& g = Building();
  SceneEdits edits(g.num_nodes());
  edits.Block(std::vector<NodeIndex>{5, 6, 7}, true);
  const SceneGraph v = ApplySceneEdits(g, edits);
  EXPECT_EQ(v.name(), g.name());
  EXPECT_EQ(v.default_reach_distance(), g.default_reach_distance());
  EXPECT_EQ(v.import_report().dropped_edges, g.import_report().dropped_edges);
  EXPECT_EQ(v.import_report().dropped_nodes, g.import_report().dropped_nodes);
  ASSERT_EQ(v.num_nodes(), g.num_nodes());
  EXPECT_EQ(v.has_node_external_ids(), g.has_node_external_ids());
  size_t cells = 0;
  for (NodeIndex n = 0; n < g.num_nodes(); ++n) {
    ASSERT_EQ(v.position(n), g.position(n)) << "node " << n;
    ASSERT_EQ(v.node_floor(n), g.node_floor(n)) << "node " << n;
    ASSERT_EQ(v.node_room(n), g.node_room(n)) << "node " << n;
    ASSERT_EQ(v.FindNodeExternalId(n), g.FindNodeExternalId(n)) << "node " << n;
    const auto cell = g.CellOfNode(n);
    ASSERT_EQ(v.CellOfNode(n).has_value(), cell.has_value()) << "node " << n;
    if (!cell) continue;
    ++cells;
    ASSERT_EQ(v.CellOfNode(n)->row, cell->row);
    ASSERT_EQ(v.CellOfNode(n)->col, cell->col);
    ASSERT_EQ(v.CellOfNode(n)->grid_floor, cell->grid_floor);
    const uint64_t floor_id = g.entity(g.node_floor(n)).id;
    ASSERT_EQ(v.NodeAtCell(cell->row, cell->col, floor_id).value_or(~0u), n);
  }
  EXPECT_GT(cells, 0u) << "a grid building: the cells are compared";
  ASSERT_EQ(v.num_entities(), g.num_entities());
  for (EntityIndex e = 0; e < static_cast<EntityIndex>(g.num_entities()); ++e) {
    EXPECT_EQ(v.entity(e).id, g.entity(e).id);
    EXPECT_EQ(v.entity(e).name, g.entity(e).name);
    EXPECT_EQ(v.FindEntity(g.entity(e).id), std::optional<EntityIndex>(e));
    EXPECT_TRUE(std::ranges::equal(v.members(e), g.members(e))) << "entity " << e;
    EXPECT_TRUE(std::ranges::equal(v.children(e), g.children(e))) << "entity " << e;
    EXPECT_TRUE(std::ranges::equal(v.connected(e), g.connected(e))) << "entity " << e << ": no passage was closed";
  }
  EXPECT_TRUE(std::ranges::equal(v.floors(), g.floors()));
  EXPECT_TRUE(std::ranges::equal(v.rooms(), g.rooms()));
  EXPECT_TRUE(std::ranges::equal(v.objects(), g.objects()));
  EXPECT_TRUE(std::ranges::equal(v.customs(), g.customs()));
}

}  // namespace
}  // namespace sgplan::scene
