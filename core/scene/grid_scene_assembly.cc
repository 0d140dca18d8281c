// Grid layouts -> nodes, 8-connected edges, stairs edges, object reach sets -> SceneGraphBuilder.
#include "core/scene/grid_scene_assembly.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/scene/grid_reach.h"

namespace sgplan::scene {
namespace {

constexpr int kNeighbourRow[8] = {-1, -1, -1, 0, 0, 1, 1, 1};
constexpr int kNeighbourCol[8] = {-1, 0, 1, -1, 1, -1, 0, 1};

// Every 64 rows: well under a millisecond of work on the widest floors.
absl::Status PollRow(int32_t row, const common::Interrupt* interrupt, const char* step) {
  if (interrupt == nullptr || (row & 63) != 0 || !interrupt->Stopped()) return absl::OkStatus();
  return interrupt->ToStatus(absl::StrCat(step, ", row ", row), "scene import");
}

}  // namespace

absl::StatusOr<GridSceneSize> CountGridScene(std::span<const GridFloorLayout> floors, size_t num_stairs_links,
                                             const common::Interrupt* interrupt) {
  GridSceneSize size;
  size.edges = 2 * uint64_t{num_stairs_links};
  for (const GridFloorLayout& f : floors) {
    const size_t cells = static_cast<size_t>(f.rows) * f.cols;
    if (f.status.size() != cells || f.room.size() != cells) {
      return absl::InternalError(absl::StrCat("grid layout of floor index ", f.floor, " has wrong array sizes"));
    }
    auto free = [&f](int32_t r, int32_t c) {
      return r >= 0 && c >= 0 && r < f.rows && c < f.cols &&
             f.status[static_cast<size_t>(r) * f.cols + c] == CellStatus::kFree;
    };
    for (int32_t r = 0; r < f.rows; ++r) {
      SGPLAN_RETURN_IF_ERROR(PollRow(r, interrupt, "counting nodes and edges"));
      for (int32_t c = 0; c < f.cols; ++c) {
        if (!free(r, c)) continue;
        ++size.nodes;
        for (int k = 0; k < 8; ++k) size.edges += free(r + kNeighbourRow[k], c + kNeighbourCol[k]);
      }
    }
  }
  return size;
}

namespace {

// A stairs edge waiting for its source's out-edges: (source, (target, cost)).
using StairsEdge = std::pair<NodeIndex, std::pair<NodeIndex, double>>;

// One node per free cell, floor by floor, row-major; returns each floor's grid with its cell -> node map.
absl::StatusOr<std::vector<GridFloor>> AddGridNodes(std::span<const GridFloorLayout> floors, SceneGraphBuilder& builder,
                                                    const common::Interrupt* interrupt) {
  std::vector<GridFloor> grids(floors.size());
  for (size_t fi = 0; fi < floors.size(); ++fi) {
    const GridFloorLayout& f = floors[fi];
    GridFloor& grid = grids[fi];
    grid.floor = f.floor;
    grid.rows = f.rows;
    grid.cols = f.cols;
    grid.origin = f.origin;
    grid.resolution = f.resolution;
    grid.ground_z = f.ground_z;
    grid.cell_node.assign(static_cast<size_t>(f.rows) * f.cols, kNoNode);
    for (int32_t r = 0; r < f.rows; ++r) {
      SGPLAN_RETURN_IF_ERROR(PollRow(r, interrupt, "adding nodes"));
      const double x = f.origin.x() + (r + 0.5) * f.resolution.x();
      for (int32_t c = 0; c < f.cols; ++c) {
        const size_t cell = static_cast<size_t>(r) * f.cols + c;
        if (f.status[cell] != CellStatus::kFree) continue;
        grid.cell_node[cell] = builder.AddNode(
            Eigen::Vector3d(x, f.origin.y() + (c + 0.5) * f.resolution.y(), f.ground_z), f.floor, f.room[cell]);
      }
    }
  }
  return grids;
}

// Both directions of each stairs link, sorted by source node; the portal cells must be free.
absl::StatusOr<std::vector<StairsEdge>> StairsEdgesBySource(std::span<const StairsLink> stairs,
                                                            std::span<const GridFloor> grids) {
  std::vector<StairsEdge> stairs_edges;
  for (const StairsLink& s : stairs) {
    if (s.floor_a >= grids.size() || s.floor_b >= grids.size() || s.cell_a >= grids[s.floor_a].cell_node.size() ||
        s.cell_b >= grids[s.floor_b].cell_node.size()) {
      return absl::InternalError("stairs link outside the grids");
    }
    const NodeIndex a = grids[s.floor_a].cell_node[s.cell_a], b = grids[s.floor_b].cell_node[s.cell_b];
    if (a == kNoNode || b == kNoNode) {
      return absl::InvalidArgumentError(
          absl::StrCat("stairs portal cell ", a == kNoNode ? s.cell_a : s.cell_b, " is not free"));
    }
    stairs_edges.push_back({a, {b, s.cost}});
    stairs_edges.push_back({b, {a, s.cost}});
  }
  std::sort(stairs_edges.begin(), stairs_edges.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return stairs_edges;
}

// Edges straight into CSR: nodes are visited in index order, each node's grid moves followed by its stairs
// edges. Counted first (`size`) so each array is sized once.
absl::Status AddGridEdges(std::span<const GridFloorLayout> floors, std::span<const GridFloor> grids,
                          std::span<const StairsEdge> stairs_edges, const GridSceneSize& size,
                          SceneGraphBuilder& builder, const common::Interrupt* interrupt) {
  const size_t num_nodes = size.nodes;
  const size_t num_edges = size.edges;
  common::DenseHugeVector<uint64_t> offsets;
  common::DenseHugeVector<NodeIndex> targets;
  common::DenseHugeVector<double> costs;
  offsets.reserve(num_nodes + 1);
  targets.reserve(num_edges);
  costs.reserve(num_edges);
  offsets.push_back(0);
  size_t next_stairs = 0;
  for (size_t fi = 0; fi < floors.size(); ++fi) {
    const GridFloorLayout& f = floors[fi];
    const GridFloor& grid = grids[fi];
    double step_cost[8];
    for (int k = 0; k < 8; ++k) {
      step_cost[k] = std::hypot(kNeighbourRow[k] * f.resolution.x(), kNeighbourCol[k] * f.resolution.y());
    }
    for (int32_t r = 0; r < f.rows; ++r) {
      SGPLAN_RETURN_IF_ERROR(PollRow(r, interrupt, "adding edges"));
      for (int32_t c = 0; c < f.cols; ++c) {
        const NodeIndex n = grid.cell_node[static_cast<size_t>(r) * f.cols + c];
        if (n == kNoNode) continue;
        for (int k = 0; k < 8; ++k) {
          const int32_t rr = r + kNeighbourRow[k], cc = c + kNeighbourCol[k];
          if (rr < 0 || cc < 0 || rr >= f.rows || cc >= f.cols) continue;
          const NodeIndex m = grid.cell_node[static_cast<size_t>(rr) * f.cols + cc];
          if (m == kNoNode) continue;
          targets.push_back(m);
          costs.push_back(step_cost[k]);
        }
        while (next_stairs < stairs_edges.size() && stairs_edges[next_stairs].first == n) {
          targets.push_back(stairs_edges[next_stairs].second.first);
          costs.push_back(stairs_edges[next_stairs].second.second);
          ++next_stairs;
        }
        offsets.push_back(targets.size());
      }
    }
  }
  builder.SetCsrEdges(std::move(offsets), std::move(targets), std::move(costs));
  return absl::OkStatus();
}

// Objects with a footprint on this floor: their members gain the floor's nodes that reach the footprint at
// `reach`.
absl::Status AddObjectReach(const GridFloorLayout& f, const GridFloor& grid, double reach, SceneGraphBuilder& builder,
                            const common::Interrupt* interrupt) {
  const int32_t hr = ReachHalfWindow(reach, f.resolution.x()), hc = ReachHalfWindow(reach, f.resolution.y());
  for (size_t k = 0; k < f.footprint_entity.size(); ++k) {
    if (interrupt != nullptr && interrupt->Stopped()) {
      return interrupt->ToStatus(absl::StrCat("reach sets of ", k, " objects"), "scene import");
    }
    std::span<const uint32_t> cells(f.footprint_cells.data() + f.footprint_offsets[k],
                                    f.footprint_offsets[k + 1] - f.footprint_offsets[k]);
    // An object may have footprints on several floors (a staircase's): its members are all of their reach.
    std::vector<NodeIndex> nodes = builder.entity_spec(f.footprint_entity[k]).member_nodes;
    const std::vector<NodeIndex> more = ReachWindowNodes(f.rows, f.cols, grid.cell_node, cells, hr, hc);
    nodes.insert(nodes.end(), more.begin(), more.end());
    builder.SetMemberNodes(f.footprint_entity[k], std::move(nodes));
  }
  return absl::OkStatus();
}

// The grid takes over the layout's cell statuses and footprints (the rooms are no longer needed) and goes to
// the builder.
void AddFinishedGrid(GridFloorLayout& f, GridFloor& grid, SceneGraphBuilder& builder) {
  grid.cell_status = std::move(f.status);
  grid.footprint_entity = std::move(f.footprint_entity);
  grid.footprint_offsets = std::move(f.footprint_offsets);
  grid.footprint_cells = std::move(f.footprint_cells);
  std::vector<EntityIndex>().swap(f.room);
  builder.AddGridFloor(std::move(grid));
}

}  // namespace

absl::StatusOr<SceneGraph> AssembleGridScene(SceneGraphBuilder builder, std::vector<GridFloorLayout> floors,
                                             std::span<const StairsLink> stairs, const common::Interrupt* interrupt) {
  SGPLAN_ASSIGN_OR_RETURN(const GridSceneSize size, CountGridScene(floors, stairs.size(), interrupt));
  const size_t num_nodes = size.nodes;
  if (num_nodes >= kNoNode) {
    return absl::ResourceExhaustedError(absl::StrCat("grid scene has ", num_nodes, " free cells; too many"));
  }
  builder.ReserveNodes(num_nodes);
  SGPLAN_ASSIGN_OR_RETURN(std::vector<GridFloor> grids, AddGridNodes(floors, builder, interrupt));
  SGPLAN_ASSIGN_OR_RETURN(const std::vector<StairsEdge> stairs_edges, StairsEdgesBySource(stairs, grids));
  SGPLAN_RETURN_IF_ERROR(AddGridEdges(floors, grids, stairs_edges, size, builder, interrupt));
  // Objects: the nodes that reach them at the default distance.
  const double reach = builder.default_reach_distance();
  for (size_t fi = 0; fi < floors.size(); ++fi) {
    SGPLAN_RETURN_IF_ERROR(AddObjectReach(floors[fi], grids[fi], reach, builder, interrupt));
    AddFinishedGrid(floors[fi], grids[fi], builder);
  }
  return std::move(builder).Build();
}

}  // namespace sgplan::scene
