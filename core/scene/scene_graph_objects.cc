// SceneGraph::WithEdges' object step: a scene version's moved, added and removed objects (scene_edits.h) installed
// in the fresh copy before anyone shares it. Floors, rooms and every other entity keep their index, members and
// children; only the placed objects' entries and the lists that name them are rebuilt.
#include <algorithm>

#include "core/scene/scene_graph.h"

namespace sgplan::scene {

bool SceneGraph::WasRemoved(uint64_t id) const {
  return std::any_of(removed_.begin(), removed_.end(), [&](EntityIndex e) { return entities_[e].id == id; });
}

void SceneGraph::PlaceObjects(std::span<const ObjectPlacement> objects) {
  for (const ObjectPlacement& placed : objects) {
    const size_t index = static_cast<size_t>(placed.index);
    if (index < entities_.size()) {
      index_of_id_.erase(entities_[index].id);
      entities_[index] = placed.entity;
    } else {
      entities_.push_back(placed.entity);  // added: indices are handed out in order
      connected_offset_.push_back(connected_offset_.back());
    }
    if (placed.present) {
      index_of_id_[placed.entity.id] = placed.index;
      removed_.erase(std::remove(removed_.begin(), removed_.end(), placed.index), removed_.end());
    } else {
      entities_[index].parent = kNoEntity;
      if (!removed(placed.index)) {
        removed_.insert(std::upper_bound(removed_.begin(), removed_.end(), placed.index), placed.index);
      }
    }
  }
  grid_floor_of_entity_.resize(entities_.size(), -1);
  objects_.clear();
  for (size_t e = 0; e < entities_.size(); ++e) {
    const EntityIndex i = static_cast<EntityIndex>(e);
    if (entities_[e].kind == EntityKind::kObject && !removed(i)) objects_.push_back(i);
  }
  std::sort(objects_.begin(), objects_.end(),
            [this](EntityIndex a, EntityIndex b) { return entities_[a].id < entities_[b].id; });
  std::vector<bool> placed(entities_.size(), false);
  for (const ObjectPlacement& p : objects) placed[p.index] = true;
  RebuildMembers(placed);
  RebuildChildren();
  RebuildFootprints(objects, placed);
}

// A placed object has no member nodes: its reach follows its footprint, box or centre at its new place (the old
// links named the places it stood).
void SceneGraph::RebuildMembers(const std::vector<bool>& placed) {
  std::vector<uint64_t> offsets{0};
  common::DenseHugeVector<NodeIndex> nodes;
  nodes.reserve(member_nodes_.size());
  for (size_t e = 0; e < entities_.size(); ++e) {
    if (!placed[e] && e + 1 < member_offset_.size()) {
      const std::span<const NodeIndex> old = members(static_cast<EntityIndex>(e));
      nodes.insert(nodes.end(), old.begin(), old.end());
    }
    offsets.push_back(nodes.size());
  }
  member_offset_ = std::move(offsets);
  member_nodes_ = std::move(nodes);
}

// Each entity's children, in index order (as the builder lays them out).
void SceneGraph::RebuildChildren() {
  std::vector<uint32_t> counts(entities_.size() + 1, 0);
  for (const Entity& e : entities_) {
    if (e.parent != kNoEntity) ++counts[e.parent + 1];
  }
  for (size_t e = 1; e < counts.size(); ++e) counts[e] += counts[e - 1];
  children_offset_ = counts;
  children_.assign(children_offset_.back(), kNoEntity);
  for (size_t e = 0; e < entities_.size(); ++e) {
    const EntityIndex p = entities_[e].parent;
    if (p != kNoEntity) children_[counts[p]++] = static_cast<EntityIndex>(e);
  }
}

// Every grid floor's footprints without the placed objects' old ones, then the placed objects' new ones.
void SceneGraph::RebuildFootprints(std::span<const ObjectPlacement> objects, const std::vector<bool>& placed) {
  for (size_t g = 0; g < grid_floors_.size(); ++g) {
    GridFloor& grid = grid_floors_[g];
    std::vector<EntityIndex> entity;
    std::vector<uint32_t> offsets{0};
    std::vector<uint32_t> cells;
    auto add = [&](EntityIndex e, std::span<const uint32_t> footprint) {
      entity.push_back(e);
      cells.insert(cells.end(), footprint.begin(), footprint.end());
      offsets.push_back(static_cast<uint32_t>(cells.size()));
    };
    for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
      if (placed[grid.footprint_entity[k]]) continue;
      add(grid.footprint_entity[k],
          std::span<const uint32_t>(grid.footprint_cells)
              .subspan(grid.footprint_offsets[k], grid.footprint_offsets[k + 1] - grid.footprint_offsets[k]));
    }
    for (const ObjectPlacement& p : objects) {
      if (p.present && p.grid_floor == static_cast<int32_t>(g) && !p.footprint_cells.empty()) {
        add(p.index, p.footprint_cells);
      }
    }
    grid.footprint_entity = std::move(entity);
    grid.footprint_offsets = std::move(offsets);
    grid.footprint_cells = std::move(cells);
  }
}

}  // namespace sgplan::scene
