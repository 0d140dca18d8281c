// GetSceneMap's core (core/scene/scene_map.h, convex_outline.h): floor bounds and heights, room outlines that
// contain their nodes within a bounded number of points, label anchors inside their rooms, objects on their floors,
// a free-space raster that marks exactly the cells with nodes and stays bounded on a 500 000-node building; option
// errors name the option, an interrupt stops it.
#include "core/scene/scene_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "core/scene/generator.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

const SceneGraph& Demo() {
  static const SceneGraph* demo = new SceneGraph(std::move(*DemoScene()));
  return *demo;
}

SceneMap MapOf(const SceneGraph& graph, SceneMapOptions options = {}) {
  absl::StatusOr<SceneMap> map = BuildSceneMap(graph, options);
  EXPECT_TRUE(map.ok()) << map.status();
  return map.ok() ? *std::move(map) : SceneMap{};
}

double SignedArea(const Polygon2d& polygon) {
  double twice = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return twice / 2;
}

// A one-floor scene without grid form: a round room of `n` nodes on a circle of radius 5 around (10, 20), and its
// centre node.
SceneGraph RoundRoomScene(int n) {
  SceneGraphBuilder builder;
  EntitySpec floor;
  floor.entity.kind = EntityKind::kFloor;
  floor.entity.id = 1;
  floor.entity.name = "ground";
  const EntityIndex floor_index = builder.AddEntity(floor);
  EntitySpec room;
  room.entity.kind = EntityKind::kRoom;
  room.entity.id = 2;
  room.entity.name = "rotunda";
  room.parent_id = 1;
  const EntityIndex room_index = builder.AddEntity(room);
  const NodeIndex centre = builder.AddNode(Eigen::Vector3d(10, 20, 1.5), floor_index, room_index);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    const NodeIndex node =
        builder.AddNode(Eigen::Vector3d(10 + 5 * std::cos(a), 20 + 5 * std::sin(a), 1.5), floor_index, room_index);
    builder.AddUndirectedEdge(centre, node, 5.0);
  }
  absl::StatusOr<SceneGraph> graph = std::move(builder).Build();
  EXPECT_TRUE(graph.ok()) << graph.status();
  return std::move(*graph);
}

TEST(ConvexOutline, HullOfASquareWithInnerPointsIsItsFourCornersCounterClockwise) {
  const Polygon2d hull = ConvexHull({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 0}, {0.5, 1.5}});
  ASSERT_EQ(hull.size(), 4u);  // (1, 0) is collinear on an edge: not a vertex
  EXPECT_GT(SignedArea(hull), 0);
  EXPECT_DOUBLE_EQ(SignedArea(hull), 4.0);
}

TEST(ConvexOutline, CollinearPointsGiveTheirTwoEnds) {
  const Polygon2d hull = ConvexHull({{0, 0}, {1, 1}, {3, 3}, {2, 2}});
  ASSERT_EQ(hull.size(), 2u);
  EXPECT_TRUE(ConvexPolygonContains(hull, {1.5, 1.5}, 1e-9));
  EXPECT_FALSE(ConvexPolygonContains(hull, {1.5, 1.0}, 1e-9));
}

TEST(ConvexOutline, BoundedOutlineHasAtMostItsPointsAndContainsTheHull) {
  std::vector<Eigen::Vector2d> circle;
  for (int i = 0; i < 500; ++i) circle.emplace_back(std::cos(i * 0.0125663706), std::sin(i * 0.0125663706));
  const Polygon2d hull = ConvexHull(circle);
  ASSERT_EQ(hull.size(), 500u);
  for (size_t max_points : {3u, 4u, 8u, 32u}) {
    const Polygon2d outline = BoundedOutline(hull, max_points);
    EXPECT_LE(outline.size(), max_points);
    EXPECT_GE(outline.size(), 3u);
    EXPECT_GT(SignedArea(outline), 0);
    for (const Eigen::Vector2d& p : circle) ASSERT_TRUE(ConvexPolygonContains(outline, p, 1e-9)) << max_points;
    // Not much bigger than the circle: a regular polygon around it.
    EXPECT_LT(SignedArea(outline), std::numbers::pi / std::pow(std::cos(std::numbers::pi / max_points), 2) + 1e-6);
  }
  EXPECT_EQ(BoundedOutline(hull, 1000).size(), 500u);  // small enough: the hull itself
}

TEST(SceneMap, FloorBoundsAreTheBoxOfTheFloorsNodes) {
  const SceneGraph& g = Demo();
  const SceneMap map = MapOf(g);
  ASSERT_EQ(map.floors.size(), g.floors().size());
  for (const FloorMap& floor : map.floors) {
    Eigen::Vector2d min = Eigen::Vector2d::Constant(1e300), max = -min;
    for (NodeIndex n : g.members(floor.floor)) {
      min = min.cwiseMin(g.position(n).head<2>());
      max = max.cwiseMax(g.position(n).head<2>());
    }
    EXPECT_EQ(floor.min, min);
    EXPECT_EQ(floor.max, max);
    EXPECT_EQ(floor.num_nodes, g.members(floor.floor).size());
    EXPECT_LT(floor.min.x(), floor.max.x());
  }
}

TEST(SceneMap, APointAtAFloorsHeightSnapsToThatFloor) {
  const SceneGraph& g = Demo();
  const SceneMap map = MapOf(g);
  ASSERT_GE(map.floors.size(), 2u);
  for (const FloorMap& floor : map.floors) {
    ASSERT_FALSE(floor.rooms.empty());
    const Eigen::Vector2d anchor = floor.rooms.front().label_anchor;
    const std::optional<NodeIndex> n = g.NearestNode(Eigen::Vector3d(anchor.x(), anchor.y(), floor.z));
    ASSERT_TRUE(n.has_value());
    EXPECT_EQ(g.node_floor(*n), floor.floor);
    EXPECT_EQ(g.position(*n).head<2>(), anchor);
  }
}

void ExpectOutlinesContainTheirNodes(const SceneGraph& g, const SceneMap& map, size_t max_points) {
  size_t rooms = 0;
  for (const FloorMap& floor : map.floors) {
    for (const RoomOutline& room : floor.rooms) {
      ++rooms;
      EXPECT_LE(room.outline.size(), max_points) << g.entity(room.room).name;
      EXPECT_GT(SignedArea(room.outline), 0) << g.entity(room.room).name;
      size_t on_floor = 0;
      for (NodeIndex n : g.members(room.room)) {
        if (g.node_floor(n) != floor.floor) continue;
        ++on_floor;
        ASSERT_TRUE(ConvexPolygonContains(room.outline, g.position(n).head<2>(), 1e-9))
            << "room " << g.entity(room.room).id << " node " << n;
      }
      EXPECT_EQ(room.num_nodes, on_floor);
    }
  }
  EXPECT_EQ(rooms, g.rooms().size());
}

TEST(SceneMap, EveryRoomOutlineContainsItsNodes) {
  ExpectOutlinesContainTheirNodes(Demo(), MapOf(Demo()), 32);
  SceneMapOptions few;
  few.max_outline_points = 4;
  ExpectOutlinesContainTheirNodes(Demo(), MapOf(Demo(), few), 4);
}

TEST(SceneMap, ARoundRoomIsOutlinedWithinItsPointBound) {
  const SceneGraph g = RoundRoomScene(400);
  SceneMapOptions options;
  options.max_outline_points = 12;
  const SceneMap map = MapOf(g, options);
  ASSERT_EQ(map.floors.size(), 1u);
  ASSERT_EQ(map.floors[0].rooms.size(), 1u);
  EXPECT_EQ(map.floors[0].rooms[0].outline.size(), 12u);
  ExpectOutlinesContainTheirNodes(g, map, 12);
  EXPECT_DOUBLE_EQ(map.floors[0].z, 1.5);                                   // no grid: the mean height of its nodes
  EXPECT_EQ(map.floors[0].rooms[0].label_anchor, Eigen::Vector2d(10, 20));  // the centre node
}

TEST(SceneMap, LabelAnchorsAreNodesOfTheirRooms) {
  const SceneGraph& g = Demo();
  for (const FloorMap& floor : MapOf(g).floors) {
    for (const RoomOutline& room : floor.rooms) {
      bool found = false;
      for (NodeIndex n : g.members(room.room)) found |= g.position(n).head<2>() == room.label_anchor;
      EXPECT_TRUE(found) << g.entity(room.room).name;
    }
  }
}

TEST(SceneMap, EveryObjectIsOnceOnItsFloorWithItsRoom) {
  const SceneGraph& g = Demo();
  std::set<EntityIndex> seen;
  for (const FloorMap& floor : MapOf(g).floors) {
    for (const ObjectMark& object : floor.objects) {
      EXPECT_TRUE(seen.insert(object.object).second);
      EXPECT_EQ(object.room, g.entity(object.object).parent);
      EXPECT_EQ(g.entity(object.room).parent, floor.floor);
      EXPECT_EQ(object.position, g.entity(object.object).centre.head<2>());
    }
  }
  EXPECT_EQ(seen.size(), g.objects().size());
}

// The raster's cells holding at least one of the floor's nodes.
std::set<size_t> CellsWithNodes(const SceneGraph& g, const FloorMap& floor) {
  std::set<size_t> cells;
  const FreeSpaceRaster& r = floor.free_space;
  for (NodeIndex n : g.members(floor.floor)) {
    const Eigen::Vector2d c = (g.position(n).head<2>() - r.origin) / r.cell_size;
    EXPECT_GE(c.x(), 0);
    EXPECT_GE(c.y(), 0);
    EXPECT_LT(c.x(), r.width);
    EXPECT_LT(c.y(), r.height);
    cells.insert(static_cast<size_t>(std::floor(c.y())) * r.width + static_cast<size_t>(std::floor(c.x())));
  }
  return cells;
}

TEST(SceneMap, RasterMarksExactlyTheCellsWithNodes) {
  const SceneGraph& g = Demo();
  for (const FloorMap& floor : MapOf(g).floors) {
    const FreeSpaceRaster& r = floor.free_space;
    ASSERT_EQ(r.cells.size(), static_cast<size_t>(r.width) * r.height);
    // The demo's grid is 0.1 m: no raster cell is finer than a grid cell.
    EXPECT_GE(r.cell_size, 0.1 - 1e-12);
    const std::set<size_t> expected = CellsWithNodes(g, floor);
    std::set<size_t> marked;
    for (size_t i = 0; i < r.cells.size(); ++i) {
      if (r.cells[i] != 0) marked.insert(i);
    }
    EXPECT_EQ(marked, expected);
    EXPECT_LT(marked.size(), r.cells.size());  // walls and the outside are not free
  }
}

TEST(SceneMap, RasterStaysWithinItsBoundOnAHalfMillionNodeBuilding) {
  absl::StatusOr<SceneGraph> big = GenerateBuilding(GeneratorParams::ForNodeCount(500000, 2, /*seed=*/3));
  ASSERT_TRUE(big.ok()) << big.status();
  ASSERT_GT(big->num_nodes(), 400000u);
  const auto start = std::chrono::steady_clock::now();
  const SceneMap map = MapOf(*big);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("scene map of %zu nodes: %.3f s\n", big->num_nodes(), seconds);
  size_t bytes = 0;
  for (const FloorMap& floor : map.floors) {
    const FreeSpaceRaster& r = floor.free_space;
    EXPECT_LE(r.cells.size(), SceneMapOptions{}.max_raster_cells);
    EXPECT_GT(r.cells.size(), SceneMapOptions{}.max_raster_cells / 4);  // not needlessly coarse either
    EXPECT_EQ(r.cells.size(), static_cast<size_t>(r.width) * r.height);
    bytes += r.cells.size();
    for (const RoomOutline& room : floor.rooms) bytes += room.outline.size() * 16;
  }
  EXPECT_LT(bytes, 2u << 20);
  EXPECT_LT(seconds, 2.0);  // the RPC's budget is well under a second; this leaves room for a loaded machine
  ExpectOutlinesContainTheirNodes(*big, map, 32);
  SceneMapOptions small;
  small.max_raster_cells = 1000;
  for (const FloorMap& floor : MapOf(*big, small).floors) {
    EXPECT_LE(floor.free_space.cells.size(), 1000u);
    EXPECT_EQ(CellsWithNodes(*big, floor).size(),
              static_cast<size_t>(std::count(floor.free_space.cells.begin(), floor.free_space.cells.end(), 1)));
  }
}

TEST(SceneMap, OptionsOutOfRangeAreInvalidArgumentNamingThem) {
  SceneMapOptions options;
  options.max_raster_cells = 0;
  absl::StatusOr<SceneMap> map = BuildSceneMap(Demo(), options);
  EXPECT_EQ(map.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(map.status().message().find("max_raster_cells"), std::string::npos) << map.status();
  options = {};
  options.max_outline_points = 3;
  map = BuildSceneMap(Demo(), options);
  EXPECT_EQ(map.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(map.status().message().find("max_outline_points"), std::string::npos) << map.status();
}

TEST(SceneMap, ACancelledInterruptStopsIt) {
  std::atomic<bool> cancel{true};
  const common::Interrupt stop(&cancel, 0);
  absl::StatusOr<SceneMap> map = BuildSceneMap(Demo(), {}, &stop);
  EXPECT_EQ(map.status().code(), absl::StatusCode::kCancelled) << map.status();
}

}  // namespace
}  // namespace sgplan::scene
