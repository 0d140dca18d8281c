// Objects moved, added and removed by scene edits, on a generated grid building: a moved object's footprint shifts
// by whole cells with its centre and its reach follows it; an added object takes the next entity index, its room,
// and the cells under its box; a removed one keeps its index but has no id, footprint or place in its room, and
// reach(it) is an error for a new mission and holds nowhere for one carried over; moving an object back and
// re-adding a removed one give back the graph's labels as loaded.
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "core/scene/scene_edits.h"

namespace sgplan::scene {
namespace {

const SceneGraph& Building() {
  static const SceneGraph* graph = [] {
    auto built = GenerateBuilding(GeneratorParams::ForNodeCount(20000, 2, 37));
    EXPECT_TRUE(built.ok()) << built.status();
    return new SceneGraph(*std::move(built));
  }();
  return *graph;
}

std::vector<uint32_t> FootprintOf(const SceneGraph& g, EntityIndex object) {
  std::vector<uint32_t> cells;
  for (const GridFloor& grid : g.grid_floors()) {
    for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
      if (grid.footprint_entity[k] != object) continue;
      cells.insert(cells.end(), grid.footprint_cells.begin() + grid.footprint_offsets[k],
                   grid.footprint_cells.begin() + grid.footprint_offsets[k + 1]);
    }
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

// The first object with a footprint, and its grid floor.
std::pair<EntityIndex, const GridFloor*> SomeGridObject(const SceneGraph& g) {
  for (const GridFloor& grid : g.grid_floors()) {
    if (!grid.footprint_entity.empty()) return {grid.footprint_entity.front(), &grid};
  }
  ADD_FAILURE() << "no object has a footprint";
  return {kNoEntity, nullptr};
}

std::vector<NodeIndex> ReachOf(const SceneGraph& g, uint64_t id, RemovedObjects removed = RemovedObjects::kError) {
  const std::vector<std::string> props = {absl::StrCat("reach(object_", id, ")")};
  absl::StatusOr<Labeling> labeling = ComputeLabeling(g, props, removed);
  EXPECT_TRUE(labeling.ok()) << labeling.status();
  return labeling.ok() ? labeling->proposition_nodes[0] : std::vector<NodeIndex>{};
}

// A node of the same floor some metres away from `from`, in a room.
NodeIndex NodeAway(const SceneGraph& g, EntityIndex floor, const Eigen::Vector3d& from, double metres) {
  for (NodeIndex n : g.members(floor)) {
    if (g.node_room(n) != kNoEntity && (g.position(n).head<2>() - from.head<2>()).norm() >= metres) return n;
  }
  ADD_FAILURE() << "no node " << metres << " m away";
  return 0;
}

ObjectEdit Moved(const SceneGraph& g, EntityIndex object, NodeIndex to) {
  ObjectEdit edit{object, true, g.entity(object)};
  edit.entity.centre = g.position(to);
  edit.entity.parent = g.node_room(to);
  return edit;
}

TEST(ObjectEditsTest, AMovedGridObjectsFootprintShiftsByWholeCellsAndItsReachFollows) {
  const SceneGraph& g = Building();
  const auto [object, grid] = SomeGridObject(g);
  ASSERT_NE(grid, nullptr);
  const Entity& loaded = g.entity(object);
  const NodeIndex to = NodeAway(g, grid->floor, loaded.centre, 8.0);
  SceneEdits edits(g.num_nodes());
  edits.SetObject(loaded.id, Moved(g, object, to));
  const SceneGraph v = ApplySceneEdits(g, edits);

  ASSERT_EQ(v.num_entities(), g.num_entities());
  EXPECT_EQ(v.FindEntity(loaded.id), std::optional<EntityIndex>(object));
  EXPECT_EQ(v.entity(object).centre, g.position(to));
  EXPECT_EQ(v.entity(object).parent, g.node_room(to));
  const auto in_new_room = v.children(g.node_room(to));
  EXPECT_NE(std::find(in_new_room.begin(), in_new_room.end(), object), in_new_room.end());
  if (loaded.parent != g.node_room(to)) {
    const auto in_old_room = v.children(loaded.parent);
    EXPECT_EQ(std::find(in_old_room.begin(), in_old_room.end(), object), in_old_room.end());
  }
  const Eigen::Vector3d shift = g.position(to) - loaded.centre;
  const long dr = std::lround(shift.x() / grid->resolution.x()), dc = std::lround(shift.y() / grid->resolution.y());
  std::vector<uint32_t> expected;
  for (uint32_t cell : FootprintOf(g, object)) {
    const long r = cell / grid->cols + dr, c = cell % grid->cols + dc;
    if (r >= 0 && c >= 0 && r < grid->rows && c < grid->cols)
      expected.push_back(static_cast<uint32_t>(r * grid->cols + c));
  }
  std::sort(expected.begin(), expected.end());
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(FootprintOf(v, object), expected);

  const std::vector<NodeIndex> before = ReachOf(g, loaded.id), after = ReachOf(v, loaded.id);
  ASSERT_FALSE(after.empty());
  EXPECT_NE(after, before);
  EXPECT_NE(std::find(after.begin(), after.end(), to), after.end()) << "the node it was moved onto reaches it";
  for (NodeIndex n : after) {
    EXPECT_LT((g.position(n).head<2>() - g.position(to).head<2>()).norm(), 8.0) << "node " << n;
  }
  // Every other object is where it was.
  for (EntityIndex other : g.objects()) {
    if (other == object) continue;
    EXPECT_EQ(FootprintOf(v, other), FootprintOf(g, other)) << "object " << g.entity(other).id;
    EXPECT_TRUE(std::ranges::equal(v.members(other), g.members(other)));
  }
}

TEST(ObjectEditsTest, AnAddedObjectTakesTheNextIndexItsRoomAndTheCellsUnderItsBox) {
  const SceneGraph& g = Building();
  const EntityIndex floor = g.floors().front();
  const NodeIndex at = NodeAway(g, floor, g.position(g.members(floor).front()), 5.0);
  ObjectEdit added{kNoEntity, true, {}};
  added.entity.id = 900001;
  added.entity.kind = EntityKind::kObject;
  added.entity.kind_name = "object";
  added.entity.name = "cart";
  added.entity.centre = g.position(at);
  added.entity.size = {0.6, 0.4, 1.0};
  added.entity.parent = g.node_room(at);
  SceneEdits edits(g.num_nodes());
  edits.SetObject(added.entity.id, added);
  const SceneGraph v = ApplySceneEdits(g, edits);

  ASSERT_EQ(v.num_entities(), g.num_entities() + 1);
  const EntityIndex index = static_cast<EntityIndex>(g.num_entities());
  EXPECT_EQ(v.FindEntity(EntityKind::kObject, 900001), std::optional<EntityIndex>(index));
  EXPECT_EQ(v.objects().size(), g.objects().size() + 1);
  const auto children = v.children(g.node_room(at));
  EXPECT_NE(std::find(children.begin(), children.end(), index), children.end());
  EXPECT_TRUE(v.connected(index).empty());
  const GridFloor& grid = g.grid_floors()[*g.GridFloorOf(floor)];
  const size_t cells = FootprintOf(v, index).size();
  // 0.6 m x 0.4 m over the grid's cells: the cells whose centres lie under the box.
  const double expected = (0.6 / grid.resolution.x()) * (0.4 / grid.resolution.y());
  EXPECT_GE(static_cast<double>(cells), 0.5 * expected);
  EXPECT_LE(static_cast<double>(cells), 2.0 * expected + 4);
  const std::vector<NodeIndex> reach = ReachOf(v, 900001);
  EXPECT_NE(std::find(reach.begin(), reach.end(), at), reach.end());
  EXPECT_EQ(ReachOf(v, g.entity(g.objects().front()).id), ReachOf(g, g.entity(g.objects().front()).id));
}

TEST(ObjectEditsTest, ARemovedObjectKeepsItsIndexButNoIdFootprintOrRoomAndHoldsNowhereOnlyWhenCarried) {
  const SceneGraph& g = Building();
  const auto [object, grid] = SomeGridObject(g);
  ASSERT_NE(grid, nullptr);
  const Entity& loaded = g.entity(object);
  SceneEdits edits(g.num_nodes());
  edits.SetObject(loaded.id, ObjectEdit{object, false, loaded});
  const SceneGraph v = ApplySceneEdits(g, edits);

  ASSERT_EQ(v.num_entities(), g.num_entities());
  EXPECT_TRUE(v.removed(object));
  EXPECT_FALSE(g.removed(object));
  EXPECT_TRUE(v.WasRemoved(loaded.id));
  EXPECT_FALSE(v.FindEntity(loaded.id).has_value());
  EXPECT_EQ(v.objects().size(), g.objects().size() - 1);
  EXPECT_TRUE(FootprintOf(v, object).empty());
  const auto children = v.children(loaded.parent);
  EXPECT_EQ(std::find(children.begin(), children.end(), object), children.end());

  const std::vector<std::string> props = {absl::StrCat("reach(object_", loaded.id, ")")};
  absl::StatusOr<Labeling> fresh = ComputeLabeling(v, props);
  EXPECT_TRUE(absl::IsNotFound(fresh.status())) << fresh.status();
  EXPECT_NE(fresh.status().message().find("a scene update removed it"), absl::string_view::npos) << fresh.status();
  EXPECT_TRUE(ReachOf(v, loaded.id, RemovedObjects::kHoldNowhere).empty());
  const std::vector<std::string> unknown = {"reach(object_987654321)"};
  EXPECT_TRUE(absl::IsNotFound(ComputeLabeling(v, unknown, RemovedObjects::kHoldNowhere).status()))
      << "an id that never was an object stays an error";
}

TEST(ObjectEditsTest, RestoringAMovedObjectAndReAddingARemovedOneGiveBackTheLoadedLabels) {
  const SceneGraph& g = Building();
  const auto [object, grid] = SomeGridObject(g);
  ASSERT_NE(grid, nullptr);
  const Entity& loaded = g.entity(object);
  SceneEdits edits(g.num_nodes());
  edits.SetObject(loaded.id, Moved(g, object, NodeAway(g, grid->floor, loaded.centre, 6.0)));
  edits.RestoreObject(loaded.id);
  EXPECT_FALSE(edits.HasObjectEdits());
  const SceneGraph restored = ApplySceneEdits(g, edits);
  EXPECT_EQ(ReachOf(restored, loaded.id), ReachOf(g, loaded.id));

  edits.SetObject(loaded.id, ObjectEdit{object, false, loaded});
  edits.SetObject(loaded.id, ObjectEdit{object, true, loaded});  // back at its index, at its centre
  EXPECT_TRUE(edits.AddedObjects().empty()) << "a loaded object is never listed as added";
  const SceneGraph again = ApplySceneEdits(g, edits);
  EXPECT_FALSE(again.removed(object));
  EXPECT_EQ(again.FindEntity(loaded.id), std::optional<EntityIndex>(object));
  EXPECT_EQ(FootprintOf(again, object), FootprintOf(g, object));
  EXPECT_EQ(ReachOf(again, loaded.id), ReachOf(g, loaded.id));
}

}  // namespace
}  // namespace sgplan::scene
