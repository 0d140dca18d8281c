// SceneGraph queries: entity lookup, grid mapping, nearest node, memory and component counts.
#include "core/scene/scene_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::scene {

absl::string_view EntityKindName(EntityKind kind) {
  switch (kind) {
    case EntityKind::kFloor:
      return "floor";
    case EntityKind::kRoom:
      return "room";
    case EntityKind::kObject:
      return "object";
    case EntityKind::kCustom:
      return "custom";
  }
  return "custom";
}

absl::string_view CellStatusName(CellStatus status) {
  switch (status) {
    case CellStatus::kFree:
      return "free";
    case CellStatus::kObstacle:
      return "obstacle";
    case CellStatus::kInflated:
      return "inflated (within robot radius of an obstacle)";
    case CellStatus::kNoRoom:
      return "in no room";
    case CellStatus::kOutside:
      return "outside the grid";
  }
  return "unknown";
}

std::optional<EntityIndex> SceneGraph::FindEntity(uint64_t id) const {
  auto it = index_of_id_.find(id);
  if (it == index_of_id_.end()) return std::nullopt;
  return it->second;
}

absl::StatusOr<EntityIndex> SceneGraph::GetEntity(uint64_t id) const {
  if (auto e = FindEntity(id)) return *e;
  return absl::NotFoundError(absl::StrCat("scene '", name_, "' has no entity with id ", id));
}

std::optional<EntityIndex> SceneGraph::FindEntity(EntityKind kind, uint64_t id) const {
  auto e = FindEntity(id);
  if (!e || entities_[*e].kind != kind) return std::nullopt;
  return e;
}

absl::StatusOr<EntityIndex> SceneGraph::GetEntity(EntityKind kind, uint64_t id) const {
  auto e = FindEntity(id);
  if (!e) {
    return absl::NotFoundError(absl::StrCat("scene '", name_, "' has no ", EntityKindName(kind), " with id ", id));
  }
  if (entities_[*e].kind != kind) {
    return absl::InvalidArgumentError(absl::StrCat("entity ", id, " ('", entities_[*e].name, "') is a ",
                                                   entities_[*e].kind_name, ", not a ", EntityKindName(kind)));
  }
  return *e;
}

const Entity* SceneGraph::FindOfKind(EntityKind kind, uint64_t id) const {
  auto e = FindEntity(kind, id);
  return e ? &entities_[*e] : nullptr;
}

absl::StatusOr<const Entity*> SceneGraph::GetOfKind(EntityKind kind, uint64_t id) const {
  SGPLAN_ASSIGN_OR_RETURN(EntityIndex e, GetEntity(kind, id));
  return &entities_[e];
}

std::optional<int32_t> SceneGraph::GridFloorOf(EntityIndex floor) const {
  if (floor < 0 || static_cast<size_t>(floor) >= grid_floor_of_entity_.size()) return std::nullopt;
  const int32_t g = grid_floor_of_entity_[floor];
  if (g < 0) return std::nullopt;
  return g;
}

namespace {

// Resolves a floor given by unique id, or by external (map) id when no floor has that unique id.
const GridFloor* ResolveGridFloor(const SceneGraph& graph, uint64_t floor_id) {
  std::optional<EntityIndex> floor = graph.FindEntity(EntityKind::kFloor, floor_id);
  if (!floor) {
    for (EntityIndex f : graph.floors()) {
      if (graph.entity(f).external_id >= 0 && static_cast<uint64_t>(graph.entity(f).external_id) == floor_id) {
        floor = f;
        break;
      }
    }
  }
  if (!floor) return nullptr;
  std::optional<int32_t> g = graph.GridFloorOf(*floor);
  return g ? &graph.grid_floors()[*g] : nullptr;
}

}  // namespace

absl::StatusOr<NodeIndex> SceneGraph::NodeAtCell(int32_t row, int32_t col, uint64_t floor_id) const {
  const GridFloor* grid = ResolveGridFloor(*this, floor_id);
  if (grid == nullptr) {
    return absl::NotFoundError(absl::StrCat("scene '", name_, "' has no grid floor with id ", floor_id));
  }
  if (row < 0 || col < 0 || row >= grid->rows || col >= grid->cols) {
    return absl::OutOfRangeError(absl::StrCat("cell [", row, ", ", col, ", ", floor_id, "] is outside the ", grid->rows,
                                              "x", grid->cols, " grid of floor ", floor_id));
  }
  const size_t cell = static_cast<size_t>(row) * grid->cols + col;
  if (grid->cell_node[cell] == kNoNode) {
    return absl::FailedPreconditionError(absl::StrCat("cell [", row, ", ", col, ", ", floor_id,
                                                      "] is not free: ", CellStatusName(grid->cell_status[cell])));
  }
  return grid->cell_node[cell];
}

CellStatus SceneGraph::CellStatusAt(int32_t row, int32_t col, uint64_t floor_id) const {
  const GridFloor* grid = ResolveGridFloor(*this, floor_id);
  if (grid == nullptr || row < 0 || col < 0 || row >= grid->rows || col >= grid->cols) return CellStatus::kOutside;
  return grid->cell_status[static_cast<size_t>(row) * grid->cols + col];
}

std::optional<GridCell> SceneGraph::CellOfNode(NodeIndex n) const {
  if (node_cell_.empty() || n >= num_nodes()) return std::nullopt;
  std::optional<int32_t> g = GridFloorOf(node_floor_[n]);
  if (!g) return std::nullopt;
  const GridFloor& grid = grid_floors_[*g];
  const uint32_t cell = node_cell_[n];
  return GridCell{static_cast<int32_t>(cell / grid.cols), static_cast<int32_t>(cell % grid.cols), *g};
}

std::optional<NodeIndex> SceneGraph::NearestNode(const Eigen::Vector3d& p) const {
  if (num_nodes() == 0) return std::nullopt;
  // Choose the floor by height: its grid ground_z, else the mean z of its nodes.
  EntityIndex best_floor = kNoEntity;
  double best_dz = std::numeric_limits<double>::infinity();
  for (EntityIndex f : floors_) {
    const auto nodes = members(f);
    if (nodes.empty()) continue;
    double z = 0.0;
    if (auto g = GridFloorOf(f)) {
      z = grid_floors_[*g].ground_z;
    } else {
      for (NodeIndex n : nodes) z += position_[n].z();
      z /= static_cast<double>(nodes.size());
    }
    if (std::abs(z - p.z()) < best_dz) {
      best_dz = std::abs(z - p.z());
      best_floor = f;
    }
  }
  if (best_floor == kNoEntity) return std::nullopt;
  // Grid floors: search rings of cells outward from the point's cell; the first hit bounds the rest.
  if (auto g = GridFloorOf(best_floor); g && !node_cell_.empty()) {
    const GridFloor& grid = grid_floors_[*g];
    const double fr = (p.x() - grid.origin.x()) / grid.resolution.x() - 0.5;
    const double fc = (p.y() - grid.origin.y()) / grid.resolution.y() - 0.5;
    const int32_t r0 = static_cast<int32_t>(std::clamp(std::lround(fr), 0L, static_cast<long>(grid.rows - 1)));
    const int32_t c0 = static_cast<int32_t>(std::clamp(std::lround(fc), 0L, static_cast<long>(grid.cols - 1)));
    NodeIndex best = kNoNode;
    double best_d2 = std::numeric_limits<double>::infinity();
    const int32_t max_ring = std::max(grid.rows, grid.cols);
    const double cell_min = std::min(grid.resolution.x(), grid.resolution.y());
    for (int32_t ring = 0; ring <= max_ring; ++ring) {
      // Every cell on a ring >= ring is at least (ring - 1) cells away from the point.
      if (best != kNoNode && std::pow((ring - 1) * cell_min, 2) > best_d2) break;
      for (int32_t r = r0 - ring; r <= r0 + ring; ++r) {
        if (r < 0 || r >= grid.rows) continue;
        const bool edge_row = (r == r0 - ring || r == r0 + ring);
        for (int32_t c = c0 - ring; c <= c0 + ring; c += (edge_row ? 1 : 2 * std::max(ring, 1))) {
          if (c < 0 || c >= grid.cols) continue;
          const NodeIndex n = grid.cell_node[static_cast<size_t>(r) * grid.cols + c];
          if (n == kNoNode) continue;
          const double d2 = (position_[n].head<2>() - p.head<2>()).squaredNorm();
          if (d2 < best_d2) {
            best_d2 = d2;
            best = n;
          }
        }
      }
    }
    if (best != kNoNode) return best;
  }
  NodeIndex best = kNoNode;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (NodeIndex n : members(best_floor)) {
    const double d2 = (position_[n].head<2>() - p.head<2>()).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = n;
    }
  }
  return best;
}

SceneGraph SceneGraph::WithEdges(common::DenseHugeVector<uint64_t> offsets, common::DenseHugeVector<NodeIndex> targets,
                                 common::DenseHugeVector<double> costs,
                                 const std::function<bool(EntityIndex, EntityIndex)>& keep_connection,
                                 std::span<const ObjectPlacement> objects) const {
  // Member by member, all but the edges (which the caller brings) and the room connections (filtered below):
  // copying the old edges only to drop them was a third of an update's time. A member added to SceneGraph is
  // added here too (SceneEditsTest.AVersionKeepsEveryNodeEntityAndCellOfTheLoadedGraph checks what it can).
  SceneGraph copy;
  copy.name_ = name_;
  copy.default_reach_distance_ = default_reach_distance_;
  copy.position_ = position_;
  copy.node_floor_ = node_floor_;
  copy.node_room_ = node_room_;
  copy.node_external_id_ = node_external_id_;
  copy.import_report_ = import_report_;
  copy.edge_offset_ = std::move(offsets);
  copy.edge_target_ = std::move(targets);
  copy.edge_cost_ = std::move(costs);
  copy.entities_ = entities_;
  copy.floors_ = floors_;
  copy.rooms_ = rooms_;
  copy.objects_ = objects_;
  copy.customs_ = customs_;
  copy.member_offset_ = member_offset_;
  copy.member_nodes_ = member_nodes_;
  copy.children_offset_ = children_offset_;
  copy.children_ = children_;
  copy.index_of_id_ = index_of_id_;
  copy.removed_ = removed_;
  copy.grid_floors_ = grid_floors_;
  copy.grid_floor_of_entity_ = grid_floor_of_entity_;
  copy.node_cell_ = node_cell_;
  copy.connected_.clear();
  copy.connected_offset_.assign(1, 0);
  for (size_t e = 0; e < entities_.size(); ++e) {
    for (EntityIndex other : connected(static_cast<EntityIndex>(e))) {
      if (keep_connection(static_cast<EntityIndex>(e), other)) copy.connected_.push_back(other);
    }
    copy.connected_offset_.push_back(static_cast<uint32_t>(copy.connected_.size()));
  }
  if (!objects.empty()) copy.PlaceObjects(objects);
  return copy;
}

size_t SceneGraph::MemoryBytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  size_t total = name_.capacity() + bytes(position_) + bytes(node_floor_) + bytes(node_room_) +
                 bytes(node_external_id_) + bytes(edge_offset_) + bytes(edge_target_) + bytes(edge_cost_) +
                 bytes(entities_) + bytes(floors_) + bytes(rooms_) + bytes(objects_) + bytes(customs_) +
                 bytes(member_offset_) + bytes(member_nodes_) + bytes(connected_offset_) + bytes(connected_) +
                 bytes(children_offset_) + bytes(children_) + bytes(grid_floor_of_entity_) + bytes(node_cell_) +
                 index_of_id_.capacity() * (sizeof(uint64_t) + sizeof(EntityIndex) + 1);
  for (const Entity& e : entities_) {
    total += e.kind_name.capacity() + e.name.capacity();
    for (const auto& a : e.affordances) total += sizeof(a) + a.capacity();
    for (const auto& [k, v] : e.properties) total += sizeof(k) * 2 + k.capacity() + v.capacity();
  }
  for (const GridFloor& g : grid_floors_) {
    total += sizeof(g) + bytes(g.cell_node) + bytes(g.cell_status) + bytes(g.footprint_entity) +
             bytes(g.footprint_offsets) + bytes(g.footprint_cells);
  }
  return total;
}

size_t SceneGraph::CountConnectedComponents() const {
  // Union-find over all edges, ignoring direction.
  std::vector<NodeIndex> parent(num_nodes());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](NodeIndex x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  size_t components = num_nodes();
  for (NodeIndex n = 0; n < num_nodes(); ++n) {
    for (NodeIndex t : out_targets(n)) {
      const NodeIndex a = find(n), b = find(t);
      if (a != b) {
        parent[a] = b;
        --components;
      }
    }
  }
  return components;
}

}  // namespace sgplan::scene
