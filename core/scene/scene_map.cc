#include "core/scene/scene_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::scene {
namespace {

absl::Status Stopped(const common::Interrupt* stop) {
  if (stop != nullptr && stop->Stopped()) return stop->ToStatus("part of the map", "GetSceneMap");
  return absl::OkStatus();
}

// Half a grid cell on grid floors (nodes are cell centres, the room reaches to the cells' edges), else nothing.
Eigen::Vector2d NodeHalfExtent(const SceneGraph& graph, EntityIndex floor) {
  if (auto g = graph.GridFloorOf(floor)) return 0.5 * graph.grid_floors()[*g].resolution;
  return Eigen::Vector2d::Zero();
}

// Cells of size s along an extent: enough that the nodes at both ends lie at least a quarter cell inside (an extent
// that is a whole number of cells, as a grid floor's is, gets a cell more and its nodes at the cells' centres).
uint32_t CellsAlong(double extent, double s) {
  const double cells = std::floor(extent / s) + 1;
  return static_cast<uint32_t>(cells * s - extent < 0.5 * s ? cells + 1 : cells);
}

double CellsAt(double ex, double ey, double s) {
  return static_cast<double>(CellsAlong(ex, s)) * static_cast<double>(CellsAlong(ey, s));
}

// The smallest cell size >= finest (about) whose raster of the extent has at most max_cells cells.
double CellSizeFor(double ex, double ey, uint32_t max_cells, double finest) {
  const double m = max_cells;
  double s = std::max({ex, ey, finest, 1e-3}) * 2.001;  // one cell, whatever the extent
  // CellsAlong(e, s) <= e / s + 1.5: solve (ex u + 1.5)(ey u + 1.5) = m for u = 1 / s.
  const double c = 2.25 - m;
  if (c < 0 && ex * ey > 0) {
    s = 2 * ex * ey / (-1.5 * (ex + ey) + std::sqrt(2.25 * (ex + ey) * (ex + ey) - 4 * ex * ey * c));
  } else if (m > 1.5 && ex + ey > 0) {  // a line: the other side is one cell
    s = (ex + ey) / (m - 1.5);
  }
  s = std::max(s, finest);
  while (CellsAt(ex, ey, s) > m) s *= 1.001;  // rounding, and the bound's slack at tiny budgets
  return s;
}

FloorMap FloorBoundsAndHeight(const SceneGraph& graph, EntityIndex floor) {
  FloorMap map;
  map.floor = floor;
  const auto nodes = graph.members(floor);
  map.num_nodes = nodes.size();
  map.min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  map.max = -map.min;
  double z_sum = 0;
  for (NodeIndex n : nodes) {
    const Eigen::Vector3d& p = graph.position(n);
    map.min = map.min.cwiseMin(p.head<2>());
    map.max = map.max.cwiseMax(p.head<2>());
    z_sum += p.z();
  }
  const auto grid = graph.GridFloorOf(floor);
  map.z = grid ? graph.grid_floors()[*grid].ground_z : z_sum / static_cast<double>(nodes.size());
  return map;
}

// The room's outline over `nodes` (its nodes on one floor), each node taken as its cell on grid floors. Only each
// x's lowest and highest node can be a hull vertex, so the hull is taken of those (a grid row is one x).
RoomOutline OutlineOfRoom(const SceneGraph& graph, EntityIndex room, const std::vector<NodeIndex>& nodes,
                          const Eigen::Vector2d& half, uint32_t max_points) {
  absl::flat_hash_map<double, std::pair<double, double>> y_range_at_x;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (NodeIndex n : nodes) {
    const Eigen::Vector3d& p = graph.position(n);
    mean += p.head<2>();
    auto [it, inserted] = y_range_at_x.try_emplace(p.x(), p.y(), p.y());
    if (!inserted) it->second = {std::min(it->second.first, p.y()), std::max(it->second.second, p.y())};
  }
  mean /= static_cast<double>(nodes.size());
  std::vector<Eigen::Vector2d> extremes;
  extremes.reserve(4 * y_range_at_x.size());
  for (const auto& [x, range] : y_range_at_x) {
    for (double dx : {-half.x(), half.x()}) {
      extremes.emplace_back(x + dx, range.first - half.y());
      extremes.emplace_back(x + dx, range.second + half.y());
    }
  }
  RoomOutline out;
  out.room = room;
  out.num_nodes = nodes.size();
  out.outline = BoundedOutline(ConvexHull(std::move(extremes)), max_points);
  double best = std::numeric_limits<double>::infinity();
  for (NodeIndex n : nodes) {
    const double d = (graph.position(n).head<2>() - mean).squaredNorm();
    if (d < best) best = d, out.label_anchor = graph.position(n).head<2>();
  }
  return out;
}

// Each room's nodes split by floor, as outlines into the floors' maps (`slot` maps floor entity -> floors index).
absl::Status AddRoomOutlines(const SceneGraph& graph, const absl::flat_hash_map<EntityIndex, size_t>& slot,
                             uint32_t max_points, const common::Interrupt* stop, SceneMap& map) {
  for (EntityIndex room : graph.rooms()) {
    absl::flat_hash_map<EntityIndex, std::vector<NodeIndex>> by_floor;
    for (NodeIndex n : graph.members(room)) by_floor[graph.node_floor(n)].push_back(n);
    for (const auto& [floor, nodes] : by_floor) {
      const auto it = slot.find(floor);
      if (it == slot.end()) continue;
      map.floors[it->second].rooms.push_back(
          OutlineOfRoom(graph, room, nodes, NodeHalfExtent(graph, floor), max_points));
    }
    SGPLAN_RETURN_IF_ERROR(Stopped(stop));
  }
  for (FloorMap& floor : map.floors) {
    std::sort(floor.rooms.begin(), floor.rooms.end(), [&graph](const RoomOutline& a, const RoomOutline& b) {
      return graph.entity(a.room).id < graph.entity(b.room).id;
    });
  }
  return absl::OkStatus();
}

// The floor an object is drawn on: its first member node's, else its nearest floor ancestor's, else the floor
// whose height is nearest its centre.
EntityIndex FloorOfObject(const SceneGraph& graph, EntityIndex object, const SceneMap& map) {
  if (const auto members = graph.members(object); !members.empty()) return graph.node_floor(members.front());
  for (EntityIndex e = graph.entity(object).parent; e != kNoEntity; e = graph.entity(e).parent) {
    if (graph.entity(e).kind == EntityKind::kFloor) return e;
  }
  EntityIndex best = kNoEntity;
  double best_dz = std::numeric_limits<double>::infinity();
  for (const FloorMap& floor : map.floors) {
    const double dz = std::abs(floor.z - graph.entity(object).centre.z());
    if (dz < best_dz) best_dz = dz, best = floor.floor;
  }
  return best;
}

EntityIndex RoomOfObject(const SceneGraph& graph, EntityIndex object) {
  const EntityIndex parent = graph.entity(object).parent;
  if (parent != kNoEntity && graph.entity(parent).kind == EntityKind::kRoom) return parent;
  if (const auto members = graph.members(object); !members.empty()) return graph.node_room(members.front());
  return kNoEntity;
}

void AddObjects(const SceneGraph& graph, const absl::flat_hash_map<EntityIndex, size_t>& slot, SceneMap& map) {
  for (EntityIndex object : graph.objects()) {
    const auto it = slot.find(FloorOfObject(graph, object, map));
    if (it == slot.end()) continue;
    map.floors[it->second].objects.push_back(
        ObjectMark{object, graph.entity(object).centre.head<2>(), RoomOfObject(graph, object)});
  }
}

// The finest raster cell worth drawing: a grid floor's cell, else about the spacing of nodes spread over the floor.
double FinestCell(const SceneGraph& graph, const FloorMap& floor) {
  if (auto g = graph.GridFloorOf(floor.floor)) return graph.grid_floors()[*g].resolution.maxCoeff();
  const Eigen::Vector2d extent = floor.max - floor.min;
  return std::sqrt(std::max(extent.x(), 1e-3) * std::max(extent.y(), 1e-3) / static_cast<double>(floor.num_nodes));
}

}  // namespace

FreeSpaceRaster RasterizeNodes(const SceneGraph& graph, std::span<const NodeIndex> nodes, const Eigen::Vector2d& min,
                               const Eigen::Vector2d& max, uint32_t max_cells, double finest_cell) {
  const Eigen::Vector2d extent = (max - min).cwiseMax(0.0);
  FreeSpaceRaster raster;
  raster.cell_size = CellSizeFor(extent.x(), extent.y(), std::max<uint32_t>(max_cells, 1), finest_cell);
  raster.width = CellsAlong(extent.x(), raster.cell_size);
  raster.height = CellsAlong(extent.y(), raster.cell_size);
  // Centred on the nodes' box: the cells' margin is split between its sides.
  const Eigen::Vector2d covered(raster.width * raster.cell_size, raster.height * raster.cell_size);
  raster.origin = min - 0.5 * (covered - extent);
  raster.cells.assign(static_cast<size_t>(raster.width) * raster.height, 0);
  for (NodeIndex n : nodes) {
    const Eigen::Vector2d cell = (graph.position(n).head<2>() - raster.origin) / raster.cell_size;
    const auto col = std::clamp<int64_t>(static_cast<int64_t>(std::floor(cell.x())), 0, raster.width - 1);
    const auto row = std::clamp<int64_t>(static_cast<int64_t>(std::floor(cell.y())), 0, raster.height - 1);
    raster.cells[static_cast<size_t>(row) * raster.width + col] = 1;
  }
  return raster;
}

absl::Status CheckSceneMapOptions(const SceneMapOptions& options) {
  if (options.max_raster_cells < 1 || options.max_raster_cells > SceneMapOptions::kMaxRasterCellsLimit) {
    return absl::InvalidArgumentError(absl::StrCat("max_raster_cells = ", options.max_raster_cells, " is not in [1, ",
                                                   SceneMapOptions::kMaxRasterCellsLimit, "]"));
  }
  if (options.max_outline_points < 4 || options.max_outline_points > SceneMapOptions::kMaxOutlinePointsLimit) {
    return absl::InvalidArgumentError(absl::StrCat("max_outline_points = ", options.max_outline_points,
                                                   " is not in [4, ", SceneMapOptions::kMaxOutlinePointsLimit, "]"));
  }
  return absl::OkStatus();
}

absl::StatusOr<SceneMap> BuildSceneMap(const SceneGraph& graph, const SceneMapOptions& options,
                                       const common::Interrupt* stop) {
  SGPLAN_RETURN_IF_ERROR(CheckSceneMapOptions(options));
  SceneMap map;
  absl::flat_hash_map<EntityIndex, size_t> slot;  // floor entity -> index in map.floors
  for (EntityIndex floor : graph.floors()) {
    if (graph.members(floor).empty()) continue;
    slot[floor] = map.floors.size();
    map.floors.push_back(FloorBoundsAndHeight(graph, floor));
    FloorMap& added = map.floors.back();
    added.free_space = RasterizeNodes(graph, graph.members(floor), added.min, added.max, options.max_raster_cells,
                                      FinestCell(graph, added));
    SGPLAN_RETURN_IF_ERROR(Stopped(stop));
  }
  SGPLAN_RETURN_IF_ERROR(AddRoomOutlines(graph, slot, options.max_outline_points, stop, map));
  AddObjects(graph, slot, map);
  return map;
}

}  // namespace sgplan::scene
