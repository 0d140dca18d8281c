#include "core/plan/start_cell.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "absl/strings/str_cat.h"

namespace sgplan::plan {
namespace {

const scene::GridFloor* FindGridFloor(const scene::SceneGraph& scene, uint64_t floor_id) {
  if (auto e = scene.FindEntity(scene::EntityKind::kFloor, floor_id)) {
    if (auto gf = scene.GridFloorOf(*e)) return &scene.grid_floors()[*gf];
  }
  for (const scene::GridFloor& gf : scene.grid_floors()) {
    if (gf.floor != scene::kNoEntity && scene.entity(gf.floor).external_id == static_cast<int64_t>(floor_id)) {
      return &gf;
    }
  }
  return nullptr;
}

// Nearest node cell by Euclidean distance in metres: rings of growing Chebyshev radius, stopping once no closer
// cell can appear.
std::string NearestFreeCell(const scene::GridFloor& gf, int32_t row, int32_t col) {
  const int32_t r0 = std::clamp(row, 0, gf.rows - 1), c0 = std::clamp(col, 0, gf.cols - 1);
  double best = -1.0;
  int32_t br = 0, bc = 0;
  const double min_res = std::min(gf.resolution.x(), gf.resolution.y());
  const double max_res = std::max(gf.resolution.x(), gf.resolution.y());
  for (int32_t k = 0; k <= std::max(gf.rows, gf.cols); ++k) {
    if (best >= 0.0 && k * min_res > best) break;
    for (int32_t dr = -k; dr <= k; ++dr) {
      for (int32_t dc = -k; dc <= k; ++dc) {
        if (std::max(std::abs(dr), std::abs(dc)) != k) continue;
        const int32_t r = r0 + dr, c = c0 + dc;
        if (r < 0 || c < 0 || r >= gf.rows || c >= gf.cols) continue;
        if (gf.cell_node[static_cast<size_t>(r) * gf.cols + c] == scene::kNoNode) continue;
        const double d = std::hypot((r - row) * gf.resolution.x(), (c - col) * gf.resolution.y());
        if (best < 0.0 || d < best) {
          best = d;
          br = r;
          bc = c;
        }
      }
    }
  }
  (void)max_res;
  if (best < 0.0) return "the floor has no free cell";
  return absl::StrCat("the nearest free cell is (row ", br, ", col ", bc, "), ", absl::SixDigits(best), " m away");
}

}  // namespace

absl::StatusOr<scene::NodeIndex> ResolveStartCell(const scene::SceneGraph& scene, int32_t row, int32_t col,
                                                  uint64_t floor_id) {
  const scene::GridFloor* gf = FindGridFloor(scene, floor_id);
  if (gf == nullptr) {
    return absl::NotFoundError(absl::StrCat("start cell (row ", row, ", col ", col, ", floor ", floor_id,
                                            "): the scene has no grid floor ", floor_id));
  }
  const std::string where = absl::StrCat("start cell (row ", row, ", col ", col, ", floor ", floor_id, ")");
  if (row < 0 || col < 0 || row >= gf->rows || col >= gf->cols) {
    return absl::OutOfRangeError(absl::StrCat(where, " is outside the map (", gf->rows, " x ", gf->cols, " cells); ",
                                              NearestFreeCell(*gf, row, col)));
  }
  const size_t cell = static_cast<size_t>(row) * gf->cols + col;
  if (gf->cell_node[cell] != scene::kNoNode) return gf->cell_node[cell];
  std::string why;
  switch (gf->cell_status[cell]) {
    case scene::CellStatus::kObstacle:
      why = "it is a wall or an object";
      break;
    case scene::CellStatus::kInflated:
      why = "it is within the robot radius of an obstacle";
      break;
    case scene::CellStatus::kNoRoom:
      why = "it lies outside every room";
      break;
    default:
      why = "it is not free";
      break;
  }
  return absl::FailedPreconditionError(
      absl::StrCat("start not free: ", where, " is not free space: ", why, "; ", NearestFreeCell(*gf, row, col)));
}

}  // namespace sgplan::plan
