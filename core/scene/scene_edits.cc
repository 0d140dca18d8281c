#include "core/scene/scene_edits.h"

#include <algorithm>

namespace sgplan::scene {

std::vector<NodeIndex> NodesInRegion(const SceneGraph& graph, const FloorRegion& region) {
  std::vector<NodeIndex> inside;
  for (NodeIndex n : graph.members(region.floor)) {
    const Eigen::Vector2d p = graph.position(n).head<2>();
    const bool in = region.is_disk ? (p - region.centre).squaredNorm() <= region.radius * region.radius
                                   : (p.array() >= region.min.array()).all() && (p.array() <= region.max.array()).all();
    if (in) inside.push_back(n);
  }
  return inside;
}

void SceneEdits::Block(std::span<const NodeIndex> nodes, bool blocked) {
  for (NodeIndex n : nodes) blocked_[n] = blocked;
}

void SceneEdits::SetPassageClosed(EntityIndex room_a, EntityIndex room_b, bool closed) {
  if (closed) {
    closed_.insert(Ordered(room_a, room_b));
  } else {
    closed_.erase(Ordered(room_a, room_b));
  }
}

void SceneEdits::SetCostFactor(std::span<const NodeIndex> nodes, double factor) {
  if (cost_factor_.empty()) cost_factor_.assign(blocked_.size(), 1.0);
  for (NodeIndex n : nodes) cost_factor_[n] = factor;
}

bool ObjectEdit::operator==(const ObjectEdit& other) const {
  const Entity &a = entity, &b = other.entity;
  return loaded_index == other.loaded_index && present == other.present && a.id == b.id && a.name == b.name &&
         a.parent == b.parent && a.centre == b.centre && a.size == b.size && a.affordances == b.affordances &&
         a.properties == b.properties;
}

void SceneEdits::SetObject(uint64_t id, ObjectEdit edit) {
  if (edit.loaded_index == kNoEntity && std::find(added_.begin(), added_.end(), id) == added_.end()) {
    added_.push_back(id);
  }
  objects_[id] = std::move(edit);
}

const ObjectEdit* SceneEdits::FindObject(uint64_t id) const {
  auto it = objects_.find(id);
  return it == objects_.end() ? nullptr : &it->second;
}

bool SceneEdits::CostsAtLeast(const SceneEdits& base) const {
  if (base.blocked_.size() != blocked_.size()) return false;
  for (size_t n = 0; n < blocked_.size(); ++n) {
    if (base.blocked_[n] && !blocked_[n]) return false;
    if (cost_factor(static_cast<NodeIndex>(n)) < base.cost_factor(static_cast<NodeIndex>(n))) return false;
  }
  return std::includes(closed_.begin(), closed_.end(), base.closed_.begin(), base.closed_.end());
}

std::vector<NodeIndex> SceneEdits::BlockedNodes() const {
  std::vector<NodeIndex> nodes;
  for (size_t n = 0; n < blocked_.size(); ++n) {
    if (blocked_[n]) nodes.push_back(static_cast<NodeIndex>(n));
  }
  return nodes;
}

std::vector<std::pair<NodeIndex, double>> SceneEdits::CostFactors() const {
  std::vector<std::pair<NodeIndex, double>> factors;
  for (size_t n = 0; n < cost_factor_.size(); ++n) {
    if (cost_factor_[n] != 1.0) factors.emplace_back(static_cast<NodeIndex>(n), cost_factor_[n]);
  }
  return factors;
}

bool RoomsShareAnEdge(const SceneGraph& graph, EntityIndex room_a, EntityIndex room_b) {
  for (auto [from, to] : {std::pair{room_a, room_b}, std::pair{room_b, room_a}}) {
    for (NodeIndex n : graph.members(from)) {
      for (NodeIndex m : graph.out_targets(n)) {
        if (graph.node_room(m) == to) return true;
      }
    }
  }
  return false;
}

namespace {

bool EdgeRemoved(const SceneGraph& loaded, const SceneEdits& edits, NodeIndex from, NodeIndex to) {
  if (edits.blocked(from) || edits.blocked(to)) return true;
  if (!edits.HasClosedPassages()) return false;
  const EntityIndex a = loaded.node_room(from), b = loaded.node_room(to);
  return a != b && a != kNoEntity && b != kNoEntity && edits.PassageClosed(a, b);
}

}  // namespace

SceneGraph ApplySceneEdits(const SceneGraph& loaded, const SceneEdits& edits, EditTotals* totals) {
  EditTotals counted;
  common::DenseHugeVector<uint64_t> offsets;
  common::DenseHugeVector<NodeIndex> targets;
  common::DenseHugeVector<double> costs;
  offsets.reserve(loaded.num_nodes() + 1);
  targets.reserve(loaded.num_edges());
  costs.reserve(loaded.num_edges());
  offsets.push_back(0);
  for (NodeIndex n = 0; n < loaded.num_nodes(); ++n) {
    if (edits.blocked(n)) ++counted.nodes_blocked;
    const std::span<const NodeIndex> out = loaded.out_targets(n);
    const std::span<const double> out_cost = loaded.out_costs(n);
    for (size_t i = 0; i < out.size(); ++i) {
      if (EdgeRemoved(loaded, edits, n, out[i])) {
        ++counted.edges_removed;
        continue;
      }
      const double factor = std::max(edits.cost_factor(n), edits.cost_factor(out[i]));
      if (factor > 1) ++counted.edges_scaled;
      targets.push_back(out[i]);
      costs.push_back(out_cost[i] * factor);
    }
    offsets.push_back(targets.size());
  }
  if (totals != nullptr) *totals = counted;
  const std::vector<ObjectPlacement> objects = PlaceEditedObjects(loaded, edits);
  return loaded.WithEdges(
      std::move(offsets), std::move(targets), std::move(costs),
      [&edits](EntityIndex a, EntityIndex b) { return !edits.PassageClosed(a, b); }, objects);
}

}  // namespace sgplan::scene
