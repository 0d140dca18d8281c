// PlaceEditedObjects (scene_edits.h): where each moved or added object stands in a scene version, with its grid
// footprint, so that reach labels (labeling.h) follow it.
#include <algorithm>
#include <cmath>

#include "core/scene/scene_edits.h"

namespace sgplan::scene {
namespace {

EntityIndex FloorOfEntity(const SceneGraph& graph, EntityIndex e) {
  while (e != kNoEntity && graph.entity(e).kind != EntityKind::kFloor) e = graph.entity(e).parent;
  return e;
}

// The loaded object's footprint cells on grid floor g (empty when it has none there).
std::vector<uint32_t> LoadedFootprint(const GridFloor& grid, EntityIndex object) {
  std::vector<uint32_t> cells;
  for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
    if (grid.footprint_entity[k] != object) continue;
    cells.insert(cells.end(), grid.footprint_cells.begin() + grid.footprint_offsets[k],
                 grid.footprint_cells.begin() + grid.footprint_offsets[k + 1]);
  }
  return cells;
}

// The footprint shifted by whole cells; cells pushed off the grid are dropped.
std::vector<uint32_t> ShiftedFootprint(const GridFloor& grid, std::span<const uint32_t> cells, int64_t dr, int64_t dc) {
  std::vector<uint32_t> out;
  for (uint32_t cell : cells) {
    const int64_t r = cell / grid.cols + dr, c = cell % grid.cols + dc;
    if (r >= 0 && c >= 0 && r < grid.rows && c < grid.cols) out.push_back(static_cast<uint32_t>(r * grid.cols + c));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Cells whose centre lies in the object's box (x along rows, y along columns), or the cell under its centre.
std::vector<uint32_t> CellsUnderBox(const GridFloor& grid, const Entity& object) {
  auto index_range = [](double centre, double half, double origin, double res, int32_t count) {
    const double lo = (centre - half - origin) / res - 0.5, hi = (centre + half - origin) / res - 0.5;
    int64_t first = static_cast<int64_t>(std::ceil(lo)), last = static_cast<int64_t>(std::floor(hi));
    if (first > last) first = last = static_cast<int64_t>(std::floor((centre - origin) / res));
    return std::pair{std::max<int64_t>(first, 0), std::min<int64_t>(last, count - 1)};
  };
  const auto [r0, r1] =
      index_range(object.centre.x(), object.size.x() / 2, grid.origin.x(), grid.resolution.x(), grid.rows);
  const auto [c0, c1] =
      index_range(object.centre.y(), object.size.y() / 2, grid.origin.y(), grid.resolution.y(), grid.cols);
  std::vector<uint32_t> out;
  for (int64_t r = r0; r <= r1; ++r) {
    for (int64_t c = c0; c <= c1; ++c) out.push_back(static_cast<uint32_t>(r * grid.cols + c));
  }
  return out;
}

void PlaceFootprint(const SceneGraph& loaded, const ObjectEdit& edit, ObjectPlacement& placed) {
  const std::optional<int32_t> g = loaded.GridFloorOf(FloorOfEntity(loaded, edit.entity.parent));
  if (!g) return;
  const GridFloor& grid = loaded.grid_floors()[*g];
  placed.grid_floor = *g;
  if (edit.loaded_index != kNoEntity) {
    const std::vector<uint32_t> old = LoadedFootprint(grid, edit.loaded_index);
    if (!old.empty()) {
      const Eigen::Vector3d shift = edit.entity.centre - loaded.entity(edit.loaded_index).centre;
      placed.footprint_cells = ShiftedFootprint(grid, old, std::lround(shift.x() / grid.resolution.x()),
                                                std::lround(shift.y() / grid.resolution.y()));
      return;
    }
  }
  placed.footprint_cells = CellsUnderBox(grid, edit.entity);
}

}  // namespace

std::vector<ObjectPlacement> PlaceEditedObjects(const SceneGraph& loaded, const SceneEdits& edits) {
  std::vector<ObjectPlacement> placements;
  const std::span<const uint64_t> added = edits.AddedObjects();
  for (const auto& [id, edit] : edits.ObjectEdits()) {
    ObjectPlacement placed;
    placed.index = edit.loaded_index;
    if (placed.index == kNoEntity) {
      const auto position = std::find(added.begin(), added.end(), id) - added.begin();
      placed.index = static_cast<EntityIndex>(loaded.num_entities() + static_cast<size_t>(position));
    }
    placed.present = edit.present;
    placed.entity = edit.entity;
    if (edit.present) PlaceFootprint(loaded, edit, placed);
    placements.push_back(std::move(placed));
  }
  std::sort(placements.begin(), placements.end(),
            [](const ObjectPlacement& a, const ObjectPlacement& b) { return a.index < b.index; });
  return placements;
}

}  // namespace sgplan::scene
