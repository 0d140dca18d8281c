// SceneGraphBuilder: validation of nodes, edges, entities and grid floors, then the flat CSR layout.
#include "core/scene/scene_graph_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::scene {
namespace {

using IdIndex = absl::flat_hash_map<uint64_t, EntityIndex>;

std::string Describe(const EntitySpec& spec) {
  return absl::StrCat(
      spec.entity.kind_name.empty() ? std::string(EntityKindName(spec.entity.kind)) : spec.entity.kind_name, " ",
      spec.entity.id, " ('", spec.entity.name, "')");
}

bool FiniteVector(const Eigen::Vector3d& v) { return v.allFinite(); }

// Turns per-item keys into CSR offsets; returns the fill cursor (= offsets without the last entry).
template <typename Vector>
Vector OffsetsFromCounts(Vector& counts_then_offsets) {
  using Offset = typename Vector::value_type;
  Offset running = 0;
  for (Offset& c : counts_then_offsets) {
    const Offset count = c;
    c = running;
    running += count;
  }
  counts_then_offsets.push_back(running);
  return Vector(counts_then_offsets.begin(), counts_then_offsets.end() - 1);
}

// What can be checked before looking at any entity, node or edge: the reach distance, the counts against the
// index types, and one external id per node (or none).
absl::Status CheckSizes(double default_reach_distance, size_t num_nodes, size_t num_entities, size_t num_external_ids) {
  if (!std::isfinite(default_reach_distance) || default_reach_distance < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("default_reach_distance must be finite and >= 0, got ", default_reach_distance));
  }
  if (num_nodes >= kNoNode) {
    return absl::ResourceExhaustedError(absl::StrCat("scene has ", num_nodes, " nodes; at most ", kNoNode - 1));
  }
  if (num_entities >= static_cast<size_t>(std::numeric_limits<EntityIndex>::max())) {
    return absl::ResourceExhaustedError(absl::StrCat("scene has ", num_entities, " entities"));
  }
  if (num_external_ids != 0 && num_external_ids != num_nodes) {
    return absl::InvalidArgumentError(
        absl::StrCat("node external ids: ", num_external_ids, " given for ", num_nodes, " nodes"));
  }
  return absl::OkStatus();
}

// Entity ids -> indices (ids unique and not 0, centre and size finite); fills in default kind names and sorts
// the properties by key.
absl::Status IndexEntities(std::span<EntitySpec> entities, IdIndex& index_of_id) {
  index_of_id.reserve(entities.size());
  for (size_t e = 0; e < entities.size(); ++e) {
    Entity& entity = entities[e].entity;
    if (entity.kind_name.empty()) entity.kind_name = std::string(EntityKindName(entity.kind));
    if (entity.id == 0) return absl::InvalidArgumentError(absl::StrCat(Describe(entities[e]), ": id 0 is reserved"));
    auto [it, inserted] = index_of_id.try_emplace(entity.id, static_cast<EntityIndex>(e));
    if (!inserted) {
      return absl::InvalidArgumentError(absl::StrCat("duplicate entity id ", entity.id, ": ",
                                                     Describe(entities[it->second]), " and ", Describe(entities[e])));
    }
    if (!FiniteVector(entity.centre) || !FiniteVector(entity.size)) {
      return absl::InvalidArgumentError(absl::StrCat(Describe(entities[e]), ": centre or size is not finite"));
    }
    std::sort(entity.properties.begin(), entity.properties.end());
  }
  return absl::OkStatus();
}

// Parent ids -> entity.parent; rooms and objects must have one.
absl::Status ResolveParents(std::span<EntitySpec> entities, const IdIndex& index_of_id) {
  for (EntitySpec& spec : entities) {
    spec.entity.parent = kNoEntity;
    if (spec.parent_id != 0) {
      auto it = index_of_id.find(spec.parent_id);
      if (it == index_of_id.end()) {
        return absl::InvalidArgumentError(absl::StrCat(Describe(spec), ": parent ", spec.parent_id, " does not exist"));
      }
      spec.entity.parent = it->second;
    } else if (spec.entity.kind == EntityKind::kRoom || spec.entity.kind == EntityKind::kObject) {
      return absl::InvalidArgumentError(
          absl::StrCat(Describe(spec), ": missing parent (a ", spec.entity.kind_name, " needs one)"));
    }
  }
  return absl::OkStatus();
}

// Parent cycles: walk up from each entity; 0 = unvisited, 1 = on the current path, 2 = known acyclic.
absl::Status CheckParentCycles(std::span<const EntitySpec> entities) {
  std::vector<uint8_t> state(entities.size(), 0);
  std::vector<EntityIndex> path;
  for (size_t start = 0; start < entities.size(); ++start) {
    EntityIndex e = static_cast<EntityIndex>(start);
    path.clear();
    while (e != kNoEntity && state[e] == 0) {
      state[e] = 1;
      path.push_back(e);
      e = entities[e].entity.parent;
    }
    if (e != kNoEntity && state[e] == 1) {
      return absl::InvalidArgumentError(absl::StrCat("parent cycle through ", Describe(entities[e])));
    }
    for (EntityIndex p : path) state[p] = 2;
  }
  return absl::OkStatus();
}

// Room connections as CSR: made symmetric, without self-links, sorted and deduplicated.
absl::Status ConnectRooms(std::span<const EntitySpec> entities, const IdIndex& index_of_id,
                          std::vector<uint32_t>& connected_offset, std::vector<EntityIndex>& connected) {
  std::vector<std::vector<EntityIndex>> lists(entities.size());
  for (size_t e = 0; e < entities.size(); ++e) {
    for (uint64_t other_id : entities[e].connected_ids) {
      auto it = index_of_id.find(other_id);
      if (it == index_of_id.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat(Describe(entities[e]), ": connected room ", other_id, " does not exist"));
      }
      if (it->second == static_cast<EntityIndex>(e)) continue;
      lists[e].push_back(it->second);
      lists[it->second].push_back(static_cast<EntityIndex>(e));
    }
  }
  connected_offset.assign(1, 0);
  for (auto& list : lists) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    connected.insert(connected.end(), list.begin(), list.end());
    connected_offset.push_back(static_cast<uint32_t>(connected.size()));
  }
  return absl::OkStatus();
}

// Every node: a finite position, a floor entity, and a room entity or none.
absl::Status CheckNodes(std::span<const Eigen::Vector3d> position, std::span<const EntityIndex> node_floor,
                        std::span<const EntityIndex> node_room, std::span<const EntitySpec> entities) {
  const size_t num_entities = entities.size();
  for (size_t n = 0; n < position.size(); ++n) {
    if (!position[n].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": position is not finite (", position[n].x(), ", ",
                                                     position[n].y(), ", ", position[n].z(), ")"));
    }
    const EntityIndex f = node_floor[n];
    if (f == kNoEntity) return absl::InvalidArgumentError(absl::StrCat("node ", n, " is in no floor"));
    if (f < 0 || static_cast<size_t>(f) >= num_entities || entities[f].entity.kind != EntityKind::kFloor) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": floor index ", f, " is not a floor entity"));
    }
    const EntityIndex r = node_room[n];
    if (r != kNoEntity &&
        (r < 0 || static_cast<size_t>(r) >= num_entities || entities[r].entity.kind != EntityKind::kRoom)) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": room index ", r, " is not a room entity"));
    }
  }
  return absl::OkStatus();
}

// The edge arrays agree in length (with SetCsrEdges: offsets that span all edges and never decrease), and every
// edge joins two nodes at a positive finite cost. `source` is what AddEdge added, which must be nothing with
// SetCsrEdges.
absl::Status CheckEdges(bool csr, std::span<const NodeIndex> source, std::span<const uint64_t> csr_offsets,
                        std::span<const NodeIndex> target, std::span<const double> cost, size_t num_nodes) {
  const size_t num_edges = target.size();
  if (csr) {
    if (!source.empty()) return absl::InternalError("SetCsrEdges cannot be combined with AddEdge");
    if (csr_offsets.size() != num_nodes + 1 || csr_offsets.front() != 0 || csr_offsets.back() != num_edges ||
        cost.size() != num_edges) {
      return absl::InvalidArgumentError("CSR edge arrays do not match the node count");
    }
    for (size_t n = 0; n < num_nodes; ++n) {
      if (csr_offsets[n] > csr_offsets[n + 1]) {
        return absl::InvalidArgumentError(absl::StrCat("CSR offsets decrease at node ", n));
      }
    }
  } else if (source.size() != num_edges || cost.size() != num_edges) {
    return absl::InternalError("edge arrays differ in length");
  }
  for (size_t k = 0; k < num_edges; ++k) {
    const NodeIndex t = target[k];
    const double c = cost[k];
    if (t < num_nodes && c > 0.0 && c <= std::numeric_limits<double>::max() && (csr || source[k] < num_nodes)) {
      continue;  // the common case, checked cheaply
    }
    NodeIndex s = 0;
    if (csr) {
      s = static_cast<NodeIndex>(std::upper_bound(csr_offsets.begin(), csr_offsets.end(), k) - csr_offsets.begin() - 1);
    } else {
      s = source[k];
    }
    if (s >= num_nodes || t >= num_nodes) {
      return absl::InvalidArgumentError(absl::StrCat("edge ", k, " (", s, " -> ", t, "): dangling, ",
                                                     s >= num_nodes ? "source " : "target ", s >= num_nodes ? s : t,
                                                     " is not a node (scene has ", num_nodes, " nodes)"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("edge ", k, " (", s, " -> ", t, "): cost ", c, " is not positive and finite"));
  }
  return absl::OkStatus();
}

// AddEdge's edges as CSR, stable per source: each node's out-edges keep the order in which they were added.
void GroupEdgesBySource(size_t num_nodes, std::span<const NodeIndex> source, std::span<const NodeIndex> target,
                        std::span<const double> cost, common::DenseHugeVector<uint64_t>& offsets,
                        common::DenseHugeVector<NodeIndex>& csr_target, common::DenseHugeVector<double>& csr_cost) {
  common::DenseHugeVector<uint64_t> counts(num_nodes, 0);
  for (NodeIndex s : source) ++counts[s];
  common::DenseHugeVector<uint64_t> cursor = OffsetsFromCounts(counts);
  offsets = std::move(counts);
  csr_target.resize(target.size());
  csr_cost.resize(target.size());
  for (size_t k = 0; k < target.size(); ++k) {
    const uint64_t slot = cursor[source[k]]++;
    csr_target[slot] = target[k];
    csr_cost[slot] = cost[k];
  }
}

// Objects' and custom entities' member lists: checked, sorted and deduplicated, their sizes put in `counts`.
// Floors and rooms take their nodes from the nodes' floor/room and must not list any.
absl::Status SortMemberLists(std::span<EntitySpec> entities, size_t num_nodes, std::vector<uint64_t>& counts) {
  for (size_t e = 0; e < entities.size(); ++e) {
    EntitySpec& spec = entities[e];
    if (spec.entity.kind == EntityKind::kFloor || spec.entity.kind == EntityKind::kRoom) {
      if (!spec.member_nodes.empty()) {
        return absl::InvalidArgumentError(
            absl::StrCat(Describe(spec), ": floors and rooms take their nodes from the nodes' floor/room, not a list"));
      }
      continue;
    }
    for (NodeIndex n : spec.member_nodes) {
      if (n >= num_nodes) {
        return absl::InvalidArgumentError(
            absl::StrCat(Describe(spec), ": member node ", n, " is not a node (scene has ", num_nodes, ")"));
      }
    }
    std::sort(spec.member_nodes.begin(), spec.member_nodes.end());
    spec.member_nodes.erase(std::unique(spec.member_nodes.begin(), spec.member_nodes.end()), spec.member_nodes.end());
    counts[e] = spec.member_nodes.size();
  }
  return absl::OkStatus();
}

// Member node sets as CSR: floors and rooms from the nodes, other kinds from their (then released) lists.
absl::Status LayOutMembers(std::span<const EntityIndex> node_floor, std::span<const EntityIndex> node_room,
                           std::span<EntitySpec> entities, std::vector<uint64_t>& member_offset,
                           common::DenseHugeVector<NodeIndex>& member_nodes) {
  const size_t num_nodes = node_floor.size();
  std::vector<uint64_t> offsets(entities.size(), 0);
  for (size_t n = 0; n < num_nodes; ++n) {
    ++offsets[node_floor[n]];
    if (node_room[n] != kNoEntity) ++offsets[node_room[n]];
  }
  SGPLAN_RETURN_IF_ERROR(SortMemberLists(entities, num_nodes, offsets));
  std::vector<uint64_t> cursor = OffsetsFromCounts(offsets);
  member_offset = std::move(offsets);
  member_nodes.resize(member_offset.back());
  for (size_t n = 0; n < num_nodes; ++n) {  // ascending n keeps each set sorted
    member_nodes[cursor[node_floor[n]]++] = static_cast<NodeIndex>(n);
    if (node_room[n] != kNoEntity) member_nodes[cursor[node_room[n]]++] = static_cast<NodeIndex>(n);
  }
  for (size_t e = 0; e < entities.size(); ++e) {
    std::copy(entities[e].member_nodes.begin(), entities[e].member_nodes.end(),
              member_nodes.begin() + static_cast<ptrdiff_t>(cursor[e]));
    std::vector<NodeIndex>().swap(entities[e].member_nodes);
  }
  return absl::OkStatus();
}

// Each entity's children as CSR, in index order.
void LayOutChildren(std::span<const EntitySpec> entities, std::vector<uint32_t>& children_offset,
                    std::vector<EntityIndex>& children) {
  std::vector<uint32_t> offsets(entities.size(), 0);
  for (const EntitySpec& spec : entities) {
    if (spec.entity.parent != kNoEntity) ++offsets[spec.entity.parent];
  }
  std::vector<uint32_t> cursor = OffsetsFromCounts(offsets);
  children_offset = std::move(offsets);
  children.resize(children_offset.back());
  for (size_t e = 0; e < entities.size(); ++e) {
    const EntityIndex p = entities[e].entity.parent;
    if (p != kNoEntity) children[cursor[p]++] = static_cast<EntityIndex>(e);
  }
}

// The entity indices of each kind, in id order.
void ListByKind(std::span<const Entity> entities, std::vector<EntityIndex>& floors, std::vector<EntityIndex>& rooms,
                std::vector<EntityIndex>& objects, std::vector<EntityIndex>& customs) {
  for (size_t e = 0; e < entities.size(); ++e) {
    const EntityIndex i = static_cast<EntityIndex>(e);
    switch (entities[e].kind) {
      case EntityKind::kFloor:
        floors.push_back(i);
        break;
      case EntityKind::kRoom:
        rooms.push_back(i);
        break;
      case EntityKind::kObject:
        objects.push_back(i);
        break;
      case EntityKind::kCustom:
        customs.push_back(i);
        break;
    }
  }
  auto by_id = [entities](EntityIndex a, EntityIndex b) { return entities[a].id < entities[b].id; };
  for (auto* list : {&floors, &rooms, &objects, &customs}) std::sort(list->begin(), list->end(), by_id);
}

// A grid floor's floor entity (a floor, with no other grid), size (cell indices fit in 32 bits), cell arrays
// and placement; records the grid as its floor's. Returns the number of cells.
absl::StatusOr<uint64_t> RegisterGridFloor(const GridFloor& grid, size_t gi, const std::string& where,
                                           std::span<const Entity> entities,
                                           std::vector<int32_t>& grid_floor_of_entity) {
  if (grid.floor < 0 || static_cast<size_t>(grid.floor) >= entities.size() ||
      entities[grid.floor].kind != EntityKind::kFloor) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": floor index ", grid.floor, " is not a floor"));
  }
  if (grid_floor_of_entity[grid.floor] != -1) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": floor ", entities[grid.floor].id, " already has a grid"));
  }
  grid_floor_of_entity[grid.floor] = static_cast<int32_t>(gi);
  const uint64_t cells = static_cast<uint64_t>(std::max(grid.rows, 0)) * static_cast<uint64_t>(std::max(grid.cols, 0));
  if (grid.rows <= 0 || grid.cols <= 0 || cells >= UINT32_MAX) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": bad size ", grid.rows, "x", grid.cols));
  }
  if (grid.cell_node.size() != cells || grid.cell_status.size() != cells) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": cell arrays do not match ", grid.rows, "x", grid.cols));
  }
  if (!grid.origin.allFinite() || !grid.resolution.allFinite() || !(grid.resolution.minCoeff() > 0) ||
      !std::isfinite(grid.ground_z)) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": origin, resolution or ground_z is not valid"));
  }
  return cells;
}

// Free cells map to a node of the grid's floor, other cells to none, and no node is on two cells; fills
// node_cell for the grid's nodes.
absl::Status MapGridCells(const GridFloor& grid, uint64_t cells, const std::string& where,
                          std::span<const EntityIndex> node_floor, common::DenseHugeVector<uint32_t>& node_cell) {
  const size_t num_nodes = node_floor.size();
  for (uint32_t cell = 0; cell < cells; ++cell) {
    const NodeIndex n = grid.cell_node[cell];
    const bool free = grid.cell_status[cell] == CellStatus::kFree;
    if (n == kNoNode) {
      if (free) return absl::InvalidArgumentError(absl::StrCat(where, ": free cell ", cell, " has no node"));
      continue;
    }
    if (!free) return absl::InvalidArgumentError(absl::StrCat(where, ": non-free cell ", cell, " has a node"));
    if (n >= num_nodes || node_floor[n] != grid.floor) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": cell ", cell, " maps to node ", n, ", which is not a node of its floor"));
    }
    if (node_cell[n] != UINT32_MAX) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": node ", n, " is on two cells"));
    }
    node_cell[n] = cell;
  }
  return absl::OkStatus();
}

// Footprints: consistent CSR arrays (no offsets at all means no footprints), known entities, cells in the grid.
absl::Status CheckFootprints(GridFloor& grid, uint64_t cells, const std::string& where,
                             std::span<const Entity> entities) {
  if (grid.footprint_offsets.empty()) grid.footprint_offsets.push_back(0);
  if (grid.footprint_offsets.size() != grid.footprint_entity.size() + 1 ||
      grid.footprint_offsets.back() != grid.footprint_cells.size()) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": footprint arrays are inconsistent"));
  }
  for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
    const EntityIndex e = grid.footprint_entity[k];
    if (e < 0 || static_cast<size_t>(e) >= entities.size()) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": footprint of unknown entity index ", e));
    }
    for (uint32_t i = grid.footprint_offsets[k]; i < grid.footprint_offsets[k + 1]; ++i) {
      if (grid.footprint_cells[i] >= cells) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": footprint of entity ", entities[e].id, " has cell ",
                                                       grid.footprint_cells[i], " outside"));
      }
    }
  }
  return absl::OkStatus();
}

// All grid floors, in order; fills the per-entity grid index and, when there is a grid, the per-node cell.
absl::Status CheckGridFloors(std::span<GridFloor> grids, std::span<const Entity> entities,
                             std::span<const EntityIndex> node_floor, std::vector<int32_t>& grid_floor_of_entity,
                             common::DenseHugeVector<uint32_t>& node_cell) {
  grid_floor_of_entity.assign(entities.size(), -1);
  if (!grids.empty()) node_cell.assign(node_floor.size(), UINT32_MAX);
  for (size_t gi = 0; gi < grids.size(); ++gi) {
    GridFloor& grid = grids[gi];
    const std::string where = absl::StrCat("grid floor ", gi);
    SGPLAN_ASSIGN_OR_RETURN(const uint64_t cells, RegisterGridFloor(grid, gi, where, entities, grid_floor_of_entity));
    SGPLAN_RETURN_IF_ERROR(MapGridCells(grid, cells, where, node_floor, node_cell));
    SGPLAN_RETURN_IF_ERROR(CheckFootprints(grid, cells, where, entities));
  }
  return absl::OkStatus();
}

}  // namespace

void SceneGraphBuilder::ReserveNodes(size_t n) {
  position_.reserve(n);
  node_floor_.reserve(n);
  node_room_.reserve(n);
}

void SceneGraphBuilder::ReserveEdges(size_t m) {
  edge_source_.reserve(m);
  edge_target_.reserve(m);
  edge_cost_.reserve(m);
}

EntityIndex SceneGraphBuilder::AddEntity(EntitySpec spec) {
  entities_.push_back(std::move(spec));
  return static_cast<EntityIndex>(entities_.size() - 1);
}

NodeIndex SceneGraphBuilder::AddNode(const Eigen::Vector3d& position, EntityIndex floor, EntityIndex room) {
  position_.push_back(position);
  node_floor_.push_back(floor);
  node_room_.push_back(room);
  return static_cast<NodeIndex>(position_.size() - 1);
}

void SceneGraphBuilder::AddEdge(NodeIndex source, NodeIndex target, double cost) {
  edge_source_.push_back(source);
  edge_target_.push_back(target);
  edge_cost_.push_back(cost);
}

void SceneGraphBuilder::SetCsrEdges(common::DenseHugeVector<uint64_t> offsets,
                                    common::DenseHugeVector<NodeIndex> targets, common::DenseHugeVector<double> costs) {
  csr_edges_ = true;
  csr_offsets_ = std::move(offsets);
  edge_target_ = std::move(targets);
  edge_cost_ = std::move(costs);
}

void SceneGraphBuilder::AddGridFloor(GridFloor grid) { grid_floors_.push_back(std::move(grid)); }

absl::StatusOr<SceneGraph> SceneGraphBuilder::Build() && {
  SceneGraph g;
  g.name_ = std::move(name_);
  const size_t num_nodes = position_.size();
  SGPLAN_RETURN_IF_ERROR(CheckSizes(default_reach_distance_, num_nodes, entities_.size(), node_external_id_.size()));
  g.default_reach_distance_ = default_reach_distance_;

  // Entities: ids, kinds, parents, connections.
  SGPLAN_RETURN_IF_ERROR(IndexEntities(entities_, g.index_of_id_));
  SGPLAN_RETURN_IF_ERROR(ResolveParents(entities_, g.index_of_id_));
  SGPLAN_RETURN_IF_ERROR(CheckParentCycles(entities_));
  SGPLAN_RETURN_IF_ERROR(ConnectRooms(entities_, g.index_of_id_, g.connected_offset_, g.connected_));

  SGPLAN_RETURN_IF_ERROR(CheckNodes(position_, node_floor_, node_room_, entities_));

  // Edges -> CSR, stable per source.
  SGPLAN_RETURN_IF_ERROR(CheckEdges(csr_edges_, edge_source_, csr_offsets_, edge_target_, edge_cost_, num_nodes));
  if (csr_edges_) {
    g.edge_offset_ = std::move(csr_offsets_);
    g.edge_target_ = std::move(edge_target_);
    g.edge_cost_ = std::move(edge_cost_);
  } else {
    GroupEdgesBySource(num_nodes, edge_source_, edge_target_, edge_cost_, g.edge_offset_, g.edge_target_, g.edge_cost_);
    std::vector<NodeIndex>().swap(edge_source_);
    common::DenseHugeVector<NodeIndex>().swap(edge_target_);
    common::DenseHugeVector<double>().swap(edge_cost_);
  }

  // Member node sets, children, kind lists, entities.
  SGPLAN_RETURN_IF_ERROR(LayOutMembers(node_floor_, node_room_, entities_, g.member_offset_, g.member_nodes_));
  LayOutChildren(entities_, g.children_offset_, g.children_);
  g.entities_.reserve(entities_.size());
  for (EntitySpec& spec : entities_) g.entities_.push_back(std::move(spec.entity));
  entities_.clear();
  ListByKind(g.entities_, g.floors_, g.rooms_, g.objects_, g.customs_);

  SGPLAN_RETURN_IF_ERROR(
      CheckGridFloors(grid_floors_, g.entities_, node_floor_, g.grid_floor_of_entity_, g.node_cell_));
  g.grid_floors_ = std::move(grid_floors_);
  g.position_ = std::move(position_);
  g.node_floor_ = std::move(node_floor_);
  g.node_room_ = std::move(node_room_);
  g.node_external_id_ = std::move(node_external_id_);
  g.import_report_ = import_report_;
  return g;
}

}  // namespace sgplan::scene
