// SceneGraphBuilder: validation of nodes, edges, entities and grid floors, then the flat CSR layout.
#include "core/scene/scene_graph_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace sgplan::scene {
namespace {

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

void SceneGraphBuilder::SetCsrEdges(BigVector<uint64_t> offsets, BigVector<NodeIndex> targets,
                                    BigVector<double> costs) {
  csr_edges_ = true;
  csr_offsets_ = std::move(offsets);
  edge_target_ = std::move(targets);
  edge_cost_ = std::move(costs);
}

void SceneGraphBuilder::AddGridFloor(GridFloor grid) { grid_floors_.push_back(std::move(grid)); }

absl::StatusOr<SceneGraph> SceneGraphBuilder::Build() && {
  SceneGraph g;
  g.name_ = std::move(name_);
  if (!std::isfinite(default_reach_distance_) || default_reach_distance_ < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("default_reach_distance must be finite and >= 0, got ", default_reach_distance_));
  }
  g.default_reach_distance_ = default_reach_distance_;
  const size_t num_nodes = position_.size();
  const size_t num_entities = entities_.size();
  if (num_nodes >= kNoNode) {
    return absl::ResourceExhaustedError(absl::StrCat("scene has ", num_nodes, " nodes; at most ", kNoNode - 1));
  }
  if (num_entities >= static_cast<size_t>(std::numeric_limits<EntityIndex>::max())) {
    return absl::ResourceExhaustedError(absl::StrCat("scene has ", num_entities, " entities"));
  }
  if (!node_external_id_.empty() && node_external_id_.size() != num_nodes) {
    return absl::InvalidArgumentError(
        absl::StrCat("node external ids: ", node_external_id_.size(), " given for ", num_nodes, " nodes"));
  }

  // Entities: ids, kinds, parents, connections.
  g.index_of_id_.reserve(num_entities);
  for (size_t e = 0; e < num_entities; ++e) {
    Entity& entity = entities_[e].entity;
    if (entity.kind_name.empty()) entity.kind_name = std::string(EntityKindName(entity.kind));
    if (entity.id == 0) return absl::InvalidArgumentError(absl::StrCat(Describe(entities_[e]), ": id 0 is reserved"));
    auto [it, inserted] = g.index_of_id_.try_emplace(entity.id, static_cast<EntityIndex>(e));
    if (!inserted) {
      return absl::InvalidArgumentError(absl::StrCat("duplicate entity id ", entity.id, ": ",
                                                     Describe(entities_[it->second]), " and ", Describe(entities_[e])));
    }
    if (!FiniteVector(entity.centre) || !FiniteVector(entity.size)) {
      return absl::InvalidArgumentError(absl::StrCat(Describe(entities_[e]), ": centre or size is not finite"));
    }
    std::sort(entity.properties.begin(), entity.properties.end());
  }
  for (size_t e = 0; e < num_entities; ++e) {
    EntitySpec& spec = entities_[e];
    spec.entity.parent = kNoEntity;
    if (spec.parent_id != 0) {
      auto it = g.index_of_id_.find(spec.parent_id);
      if (it == g.index_of_id_.end()) {
        return absl::InvalidArgumentError(absl::StrCat(Describe(spec), ": parent ", spec.parent_id, " does not exist"));
      }
      spec.entity.parent = it->second;
    } else if (spec.entity.kind == EntityKind::kRoom || spec.entity.kind == EntityKind::kObject) {
      return absl::InvalidArgumentError(
          absl::StrCat(Describe(spec), ": missing parent (a ", spec.entity.kind_name, " needs one)"));
    }
  }
  // Parent cycles: walk up from each entity; 0 = unvisited, 1 = on the current path, 2 = known acyclic.
  {
    std::vector<uint8_t> state(num_entities, 0);
    std::vector<EntityIndex> path;
    for (size_t start = 0; start < num_entities; ++start) {
      EntityIndex e = static_cast<EntityIndex>(start);
      path.clear();
      while (e != kNoEntity && state[e] == 0) {
        state[e] = 1;
        path.push_back(e);
        e = entities_[e].entity.parent;
      }
      if (e != kNoEntity && state[e] == 1) {
        return absl::InvalidArgumentError(absl::StrCat("parent cycle through ", Describe(entities_[e])));
      }
      for (EntityIndex p : path) state[p] = 2;
    }
  }
  std::vector<std::vector<EntityIndex>> connected(num_entities);
  for (size_t e = 0; e < num_entities; ++e) {
    for (uint64_t other_id : entities_[e].connected_ids) {
      auto it = g.index_of_id_.find(other_id);
      if (it == g.index_of_id_.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat(Describe(entities_[e]), ": connected room ", other_id, " does not exist"));
      }
      if (it->second == static_cast<EntityIndex>(e)) continue;
      connected[e].push_back(it->second);
      connected[it->second].push_back(static_cast<EntityIndex>(e));
    }
  }
  g.connected_offset_.assign(1, 0);
  for (auto& list : connected) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    g.connected_.insert(g.connected_.end(), list.begin(), list.end());
    g.connected_offset_.push_back(static_cast<uint32_t>(g.connected_.size()));
  }

  // Nodes.
  for (size_t n = 0; n < num_nodes; ++n) {
    if (!position_[n].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": position is not finite (", position_[n].x(), ", ",
                                                     position_[n].y(), ", ", position_[n].z(), ")"));
    }
    const EntityIndex f = node_floor_[n];
    if (f == kNoEntity) return absl::InvalidArgumentError(absl::StrCat("node ", n, " is in no floor"));
    if (f < 0 || static_cast<size_t>(f) >= num_entities || entities_[f].entity.kind != EntityKind::kFloor) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": floor index ", f, " is not a floor entity"));
    }
    const EntityIndex r = node_room_[n];
    if (r != kNoEntity &&
        (r < 0 || static_cast<size_t>(r) >= num_entities || entities_[r].entity.kind != EntityKind::kRoom)) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": room index ", r, " is not a room entity"));
    }
  }

  // Edges -> CSR, stable per source.
  const size_t num_edges = edge_target_.size();
  if (csr_edges_) {
    if (!edge_source_.empty()) return absl::InternalError("SetCsrEdges cannot be combined with AddEdge");
    if (csr_offsets_.size() != num_nodes + 1 || csr_offsets_.front() != 0 || csr_offsets_.back() != num_edges ||
        edge_cost_.size() != num_edges) {
      return absl::InvalidArgumentError("CSR edge arrays do not match the node count");
    }
    for (size_t n = 0; n < num_nodes; ++n) {
      if (csr_offsets_[n] > csr_offsets_[n + 1]) {
        return absl::InvalidArgumentError(absl::StrCat("CSR offsets decrease at node ", n));
      }
    }
  } else if (edge_source_.size() != num_edges || edge_cost_.size() != num_edges) {
    return absl::InternalError("edge arrays differ in length");
  }
  for (size_t k = 0; k < num_edges; ++k) {
    const NodeIndex t = edge_target_[k];
    const double c = edge_cost_[k];
    if (t < num_nodes && c > 0.0 && c <= std::numeric_limits<double>::max() &&
        (csr_edges_ || edge_source_[k] < num_nodes)) {
      continue;  // the common case, checked cheaply
    }
    NodeIndex s = 0;
    if (csr_edges_) {
      s = static_cast<NodeIndex>(std::upper_bound(csr_offsets_.begin(), csr_offsets_.end(), k) - csr_offsets_.begin() -
                                 1);
    } else {
      s = edge_source_[k];
    }
    if (s >= num_nodes || t >= num_nodes) {
      return absl::InvalidArgumentError(absl::StrCat("edge ", k, " (", s, " -> ", t, "): dangling, ",
                                                     s >= num_nodes ? "source " : "target ", s >= num_nodes ? s : t,
                                                     " is not a node (scene has ", num_nodes, " nodes)"));
    }
    return absl::InvalidArgumentError(
        absl::StrCat("edge ", k, " (", s, " -> ", t, "): cost ", c, " is not positive and finite"));
  }
  if (csr_edges_) {
    g.edge_offset_ = std::move(csr_offsets_);
    g.edge_target_ = std::move(edge_target_);
    g.edge_cost_ = std::move(edge_cost_);
  } else {
    BigVector<uint64_t> offsets(num_nodes, 0);
    for (NodeIndex s : edge_source_) ++offsets[s];
    BigVector<uint64_t> cursor = OffsetsFromCounts(offsets);
    g.edge_offset_ = std::move(offsets);
    g.edge_target_.resize(num_edges);
    g.edge_cost_.resize(num_edges);
    for (size_t k = 0; k < num_edges; ++k) {
      const uint64_t slot = cursor[edge_source_[k]]++;
      g.edge_target_[slot] = edge_target_[k];
      g.edge_cost_[slot] = edge_cost_[k];
    }
    std::vector<NodeIndex>().swap(edge_source_);
    BigVector<NodeIndex>().swap(edge_target_);
    BigVector<double>().swap(edge_cost_);
  }

  // Member node sets: floors and rooms from the nodes, other kinds from their specs.
  {
    std::vector<uint64_t> offsets(num_entities, 0);
    for (size_t n = 0; n < num_nodes; ++n) {
      ++offsets[node_floor_[n]];
      if (node_room_[n] != kNoEntity) ++offsets[node_room_[n]];
    }
    for (size_t e = 0; e < num_entities; ++e) {
      EntitySpec& spec = entities_[e];
      if (spec.entity.kind == EntityKind::kFloor || spec.entity.kind == EntityKind::kRoom) {
        if (!spec.member_nodes.empty()) {
          return absl::InvalidArgumentError(absl::StrCat(
              Describe(spec), ": floors and rooms take their nodes from the nodes' floor/room, not a list"));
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
      offsets[e] = spec.member_nodes.size();
    }
    std::vector<uint64_t> cursor = OffsetsFromCounts(offsets);
    g.member_offset_ = std::move(offsets);
    g.member_nodes_.resize(g.member_offset_.back());
    for (size_t n = 0; n < num_nodes; ++n) {  // ascending n keeps each set sorted
      g.member_nodes_[cursor[node_floor_[n]]++] = static_cast<NodeIndex>(n);
      if (node_room_[n] != kNoEntity) g.member_nodes_[cursor[node_room_[n]]++] = static_cast<NodeIndex>(n);
    }
    for (size_t e = 0; e < num_entities; ++e) {
      std::copy(entities_[e].member_nodes.begin(), entities_[e].member_nodes.end(),
                g.member_nodes_.begin() + static_cast<ptrdiff_t>(cursor[e]));
      std::vector<NodeIndex>().swap(entities_[e].member_nodes);
    }
  }

  // Children, kind lists, entities.
  {
    std::vector<uint32_t> offsets(num_entities, 0);
    for (const EntitySpec& spec : entities_) {
      if (spec.entity.parent != kNoEntity) ++offsets[spec.entity.parent];
    }
    std::vector<uint32_t> cursor = OffsetsFromCounts(offsets);
    g.children_offset_ = std::move(offsets);
    g.children_.resize(g.children_offset_.back());
    for (size_t e = 0; e < num_entities; ++e) {
      const EntityIndex p = entities_[e].entity.parent;
      if (p != kNoEntity) g.children_[cursor[p]++] = static_cast<EntityIndex>(e);
    }
  }
  g.entities_.reserve(num_entities);
  for (EntitySpec& spec : entities_) g.entities_.push_back(std::move(spec.entity));
  entities_.clear();
  for (size_t e = 0; e < num_entities; ++e) {
    const EntityIndex i = static_cast<EntityIndex>(e);
    switch (g.entities_[e].kind) {
      case EntityKind::kFloor:
        g.floors_.push_back(i);
        break;
      case EntityKind::kRoom:
        g.rooms_.push_back(i);
        break;
      case EntityKind::kObject:
        g.objects_.push_back(i);
        break;
      case EntityKind::kCustom:
        g.customs_.push_back(i);
        break;
    }
  }
  auto by_id = [&g](EntityIndex a, EntityIndex b) { return g.entities_[a].id < g.entities_[b].id; };
  for (auto* list : {&g.floors_, &g.rooms_, &g.objects_, &g.customs_}) std::sort(list->begin(), list->end(), by_id);

  // Grid floors.
  g.grid_floor_of_entity_.assign(num_entities, -1);
  if (!grid_floors_.empty()) g.node_cell_.assign(num_nodes, UINT32_MAX);
  for (size_t gi = 0; gi < grid_floors_.size(); ++gi) {
    GridFloor& grid = grid_floors_[gi];
    const std::string where = absl::StrCat("grid floor ", gi);
    if (grid.floor < 0 || static_cast<size_t>(grid.floor) >= num_entities ||
        g.entities_[grid.floor].kind != EntityKind::kFloor) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": floor index ", grid.floor, " is not a floor"));
    }
    if (g.grid_floor_of_entity_[grid.floor] != -1) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": floor ", g.entities_[grid.floor].id, " already has a grid"));
    }
    g.grid_floor_of_entity_[grid.floor] = static_cast<int32_t>(gi);
    const uint64_t cells =
        static_cast<uint64_t>(std::max(grid.rows, 0)) * static_cast<uint64_t>(std::max(grid.cols, 0));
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
    for (uint32_t cell = 0; cell < cells; ++cell) {
      const NodeIndex n = grid.cell_node[cell];
      const bool free = grid.cell_status[cell] == CellStatus::kFree;
      if (n == kNoNode) {
        if (free) return absl::InvalidArgumentError(absl::StrCat(where, ": free cell ", cell, " has no node"));
        continue;
      }
      if (!free) return absl::InvalidArgumentError(absl::StrCat(where, ": non-free cell ", cell, " has a node"));
      if (n >= num_nodes || node_floor_[n] != grid.floor) {
        return absl::InvalidArgumentError(
            absl::StrCat(where, ": cell ", cell, " maps to node ", n, ", which is not a node of its floor"));
      }
      if (g.node_cell_[n] != UINT32_MAX) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": node ", n, " is on two cells"));
      }
      g.node_cell_[n] = cell;
    }
    if (grid.footprint_offsets.empty()) grid.footprint_offsets.push_back(0);
    if (grid.footprint_offsets.size() != grid.footprint_entity.size() + 1 ||
        grid.footprint_offsets.back() != grid.footprint_cells.size()) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": footprint arrays are inconsistent"));
    }
    for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
      const EntityIndex e = grid.footprint_entity[k];
      if (e < 0 || static_cast<size_t>(e) >= num_entities) {
        return absl::InvalidArgumentError(absl::StrCat(where, ": footprint of unknown entity index ", e));
      }
      for (uint32_t i = grid.footprint_offsets[k]; i < grid.footprint_offsets[k + 1]; ++i) {
        if (grid.footprint_cells[i] >= cells) {
          return absl::InvalidArgumentError(absl::StrCat(where, ": footprint of entity ", g.entities_[e].id,
                                                         " has cell ", grid.footprint_cells[i], " outside"));
        }
      }
    }
  }
  g.grid_floors_ = std::move(grid_floors_);
  g.position_ = std::move(position_);
  g.node_floor_ = std::move(node_floor_);
  g.node_room_ = std::move(node_room_);
  g.node_external_id_ = std::move(node_external_id_);
  g.import_report_ = import_report_;
  return g;
}

}  // namespace sgplan::scene
