// Reference-grid importer: building.yaml + PNG maps -> cell statuses (inflation by exact EDT), rooms, object
// footprints and stairs links -> AssembleGridScene.
#include "core/scene/grid_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <optional>
#include <tuple>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/limit_status.h"
#include "core/common/status_macros.h"
#include "core/scene/distance_transform.h"
#include "core/scene/grid_scene_assembly.h"
#include "core/scene/png_gray_image.h"
#include "core/scene/reference_building.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

// No floor grid above this many cells is attempted (256 Mi cells; the paper scenes have < 1 Mi).
constexpr uint64_t kMaxCellsPerFloor = uint64_t{1} << 28;
// Map pixel value v encodes id v - 5.
constexpr int kPixelOffset = 5;
constexpr int kGroundPixel = 5;      // category 0
constexpr int kStairsUpPixel = 4;    // category -1
constexpr int kStairsDownPixel = 3;  // category -2

// Cells per interrupt poll in the per-cell passes: well under a millisecond of work.
constexpr size_t kCellsPerPoll = size_t{1} << 16;

// body(begin, end) over [0, cells) in chunks, polling the interrupt between them.
template <typename Body>
absl::Status ForCellChunks(size_t cells, const common::Interrupt* interrupt, absl::string_view step, Body&& body) {
  for (size_t begin = 0; begin < cells; begin += kCellsPerPoll) {
    if (interrupt != nullptr && interrupt->Stopped()) {
      return interrupt->ToStatus(absl::StrCat(step, " at cell ", begin), "scene import");
    }
    body(begin, std::min(cells, begin + kCellsPerPoll));
  }
  return absl::OkStatus();
}

struct FloorMaps {
  GrayImage rooms;
  GrayImage categories;
};

// Both maps of a floor, each read through the importer's file access (so a map path is confined as the
// building's own path is) and decoded only once its header matches grid_map_size.
absl::StatusOr<FloorMaps> ReadFloorMaps(const std::filesystem::path& dir, const ReferenceFloor& floor,
                                        const GridImportOptions& options) {
  FloorMaps maps;
  for (auto [key, rel, image] : {std::tuple{"room_map", &floor.room_map, &maps.rooms},
                                 std::tuple{"cat_map", &floor.cat_map, &maps.categories}}) {
    const std::string field = absl::StrCat("building.yaml floor ", floor.id, " ", key);
    SGPLAN_ASSIGN_OR_RETURN(std::string bytes,
                            common::ReadRegularFile((dir / *rel).string(), options.files, field, options.interrupt));
    SGPLAN_ASSIGN_OR_RETURN(
        *image, DecodeGrayPng(bytes, absl::StrCat(field, " '", *rel, "'"), floor.rows, floor.cols, options.interrupt));
  }
  return maps;
}

// Map ids are unique per kind across the building, but a room may appear on another floor's map (a staircase
// spanning floors): look on the floor first, then everywhere.
EntityIndex FindById(const std::vector<absl::flat_hash_map<int64_t, EntityIndex>>& by_floor, size_t floor, int64_t id) {
  if (auto it = by_floor[floor].find(id); it != by_floor[floor].end()) return it->second;
  for (const auto& other : by_floor) {
    if (auto it = other.find(id); it != other.end()) return it->second;
  }
  return kNoEntity;
}

Entity MakeEntity(EntityKind kind, uint64_t uuid, std::string name, int64_t external_id) {
  Entity e;
  e.kind = kind;
  e.id = uuid;
  e.name = std::move(name);
  e.external_id = external_id;
  return e;
}

// Entities and grid cells, from building.yaml alone: before any entity is built or map decoded.
absl::Status CheckBuilding(const ReferenceBuilding& building, const std::string& file, const SceneSizeLimits& limits) {
  uint64_t entities = building.floors.size(), cells = 0;
  for (const ReferenceFloor& f : building.floors) {
    const uint64_t floor_cells = static_cast<uint64_t>(f.rows) * static_cast<uint64_t>(f.cols);
    if (f.rows <= 0 || f.cols <= 0 || floor_cells > kMaxCellsPerFloor) {
      return absl::InvalidArgumentError(absl::StrCat(file, ": floor ", f.id, " grid_map_size [", f.rows, ", ", f.cols,
                                                     "] is empty or exceeds ", kMaxCellsPerFloor, " cells"));
    }
    if (!(f.resolution.minCoeff() > 0) || !f.resolution.allFinite() || !f.origin.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": floor ", f.id, " grid_map_origin/resolution is not valid"));
    }
    cells += floor_cells;
    entities += f.rooms.size();
    for (const ReferenceRoom& room : f.rooms) entities += room.objects.size();
  }
  if (entities > limits.max_entities) {
    return common::LimitExceededError(
        absl::StrCat(file, " has ", entities, " entities (floors, rooms and objects), over the limit of ",
                     limits.max_entities),
        "scene_entities");
  }
  if (cells > limits.max_grid_cells) {
    return common::LimitExceededError(absl::StrCat(file, ": the floors' grid_map_size add up to ", cells,
                                                   " grid cells, over the limit of ", limits.max_grid_cells),
                                      "grid_cells");
  }
  return absl::OkStatus();
}

// Nodes and edges, counted from the cell statuses: before the graph is assembled.
absl::Status CheckGridSize(const GridSceneSize& size, const std::string& file, const SceneSizeLimits& limits) {
  if (size.nodes > limits.max_nodes) {
    return common::LimitExceededError(
        absl::StrCat(file, ": the maps have ", size.nodes, " free cells (nodes), over the limit of ", limits.max_nodes),
        "scene_nodes");
  }
  if (size.edges > limits.max_edges) {
    return common::LimitExceededError(
        absl::StrCat(file, ": the maps make ", size.edges, " directed edges, over the limit of ", limits.max_edges),
        "scene_edges");
  }
  return absl::OkStatus();
}

// Map ids -> builder entities, per floor.
struct EntityIndexes {
  std::vector<EntityIndex> floor;
  std::vector<absl::flat_hash_map<int64_t, EntityIndex>> room_by_id, object_by_id;
};

// Entities: floors, then rooms, then objects.
EntityIndexes AddEntities(const ReferenceBuilding& building, SceneGraphBuilder& builder) {
  EntityIndexes index;
  index.room_by_id.resize(building.floors.size());
  index.object_by_id.resize(building.floors.size());
  for (const ReferenceFloor& f : building.floors) {
    EntitySpec spec;
    spec.entity = MakeEntity(EntityKind::kFloor, f.uuid, f.name, f.id);
    spec.entity.centre = Eigen::Vector3d(f.origin.x() + 0.5 * f.rows * f.resolution.x(),
                                         f.origin.y() + 0.5 * f.cols * f.resolution.y(), f.ground_z);
    index.floor.push_back(builder.AddEntity(std::move(spec)));
  }
  for (size_t fi = 0; fi < building.floors.size(); ++fi) {
    for (const ReferenceRoom& room : building.floors[fi].rooms) {
      EntitySpec spec;
      spec.entity = MakeEntity(EntityKind::kRoom, room.uuid, room.name, room.id);
      spec.entity.centre = room.location;
      spec.entity.size = room.size;
      spec.parent_id = building.floors[fi].uuid;
      spec.connected_ids = room.connected_uuids;
      index.room_by_id[fi][room.id] = builder.AddEntity(std::move(spec));
    }
  }
  for (size_t fi = 0; fi < building.floors.size(); ++fi) {
    for (const ReferenceRoom& room : building.floors[fi].rooms) {
      for (const ReferenceObject& object : room.objects) {
        EntitySpec spec;
        spec.entity = MakeEntity(EntityKind::kObject, object.uuid, object.name, object.id);
        spec.entity.centre = object.location;
        spec.entity.size = object.size;
        spec.entity.affordances = object.affordances;
        if (!object.materials.empty())
          spec.entity.properties.emplace_back("material", absl::StrJoin(object.materials, ","));
        spec.parent_id = room.uuid;
        index.object_by_id[fi][object.id] = builder.AddEntity(std::move(spec));
      }
    }
  }
  return index;
}

// Rooms per cell, through a 256-entry pixel table; a pixel naming no room of building.yaml is an error.
absl::Status FillRooms(const std::filesystem::path& dir, const ReferenceFloor& f, size_t fi, const EntityIndexes& index,
                       const GrayImage& rooms, const common::Interrupt* interrupt, GridFloorLayout& layout) {
  EntityIndex room_of_pixel[256];
  bool pixel_seen[256] = {false};
  for (int v = 0; v < 256; ++v) {
    room_of_pixel[v] = v - kPixelOffset > 0 ? FindById(index.room_by_id, fi, v - kPixelOffset) : kNoEntity;
  }
  const size_t cells = static_cast<size_t>(layout.rows) * layout.cols;
  layout.room.resize(cells);
  const uint8_t* room_px = rooms.pixels.data();
  SGPLAN_RETURN_IF_ERROR(ForCellChunks(cells, interrupt, "reading rooms", [&](size_t begin, size_t end) {
    for (size_t cell = begin; cell < end; ++cell) {
      layout.room[cell] = room_of_pixel[room_px[cell]];
      pixel_seen[room_px[cell]] = true;
    }
  }));
  for (int v = kPixelOffset + 1; v < 256; ++v) {
    if (pixel_seen[v] && room_of_pixel[v] == kNoEntity) {
      return absl::InvalidArgumentError(absl::StrCat((dir / f.room_map).string(), ": room id ", v - kPixelOffset,
                                                     " is not a room in building.yaml (floor ", f.id, ")"));
    }
  }
  return absl::OkStatus();
}

// Cell statuses: obstacles, inflation by the robot radius (exact distance transform), cells in no room, and
// the stairs portals, which are always free.
absl::Status FillStatuses(const std::string& file, const ReferenceFloor& f, const GrayImage& categories,
                          const GridImportOptions& options, GridFloorLayout& layout) {
  const int32_t rows = layout.rows, cols = layout.cols;
  const size_t cells = static_cast<size_t>(rows) * cols;
  const uint8_t* cat_px = categories.pixels.data();
  const common::Interrupt* interrupt = options.interrupt;
  // README: inflated when an obstacle cell lies within (dr res_row)^2 + (dc res_col)^2 <= r^2, in metres; the
  // relative slack keeps a disk edge that lands exactly on a cell centre (0.1 m at 0.01 m cells) inside.
  const double radius_sq = options.robot_radius * options.robot_radius * (1.0 + 1e-9);
  std::vector<double> dist_sq;
  if (radius_sq > 0) {
    // Obstacles for inflation: not ground and not stairs.
    std::vector<uint8_t> obstacle(cells);
    SGPLAN_RETURN_IF_ERROR(ForCellChunks(cells, interrupt, "finding obstacles", [&](size_t begin, size_t end) {
      for (size_t cell = begin; cell < end; ++cell) {
        const uint8_t v = cat_px[cell];
        obstacle[cell] = v != kGroundPixel && v != kStairsUpPixel && v != kStairsDownPixel;
      }
    }));
    dist_sq = SquaredDistanceTransform(obstacle, rows, cols, f.resolution.x(), f.resolution.y(), interrupt);
    if (interrupt != nullptr && interrupt->Stopped()) {
      return interrupt->ToStatus(absl::StrCat("inflating obstacles on floor ", f.id), "scene import");
    }
  }
  layout.status.resize(cells);
  SGPLAN_RETURN_IF_ERROR(ForCellChunks(cells, interrupt, "classifying cells", [&](size_t begin, size_t end) {
    for (size_t cell = begin; cell < end; ++cell) {
      CellStatus st = CellStatus::kFree;
      if (cat_px[cell] != kGroundPixel) {
        st = CellStatus::kObstacle;
      } else if (radius_sq > 0 && dist_sq[cell] <= radius_sq) {
        st = CellStatus::kInflated;
      } else if (layout.room[cell] == kNoEntity) {
        st = CellStatus::kNoRoom;
      }
      layout.status[cell] = st;
    }
  }));
  for (const auto& portal : {f.up_portal, f.down_portal}) {
    if (!portal) continue;
    if (portal->row < 0 || portal->col < 0 || portal->row >= rows || portal->col >= cols) {
      return absl::InvalidArgumentError(absl::StrCat(file, ": floor ", f.id, " stairs portal [", portal->row, ", ",
                                                     portal->col, "] is outside the grid"));
    }
    layout.status[static_cast<size_t>(portal->row) * cols + portal->col] = CellStatus::kFree;
  }
  return absl::OkStatus();
}

// Object footprints: cells with category id >= 1, grouped per object present on this floor.
absl::Status FillFootprints(const std::filesystem::path& dir, const ReferenceFloor& f, size_t fi,
                            const EntityIndexes& index, const GrayImage& categories, const common::Interrupt* interrupt,
                            GridFloorLayout& layout) {
  const int32_t cols = layout.cols;
  const size_t cells = static_cast<size_t>(layout.rows) * cols;
  const uint8_t* cat_px = categories.pixels.data();
  uint32_t pixel_count[256] = {0};
  uint32_t first_cell[256] = {0};
  SGPLAN_RETURN_IF_ERROR(ForCellChunks(cells, interrupt, "counting footprints", [&](size_t begin, size_t end) {
    for (size_t cell = begin; cell < end; ++cell) {
      if (pixel_count[cat_px[cell]]++ == 0) {
        first_cell[cat_px[cell]] = static_cast<uint32_t>(cell);
      }
    }
  }));
  int32_t object_of_pixel[256];
  std::fill(std::begin(object_of_pixel), std::end(object_of_pixel), -1);
  for (int v = kPixelOffset + 1; v < 256; ++v) {
    if (pixel_count[v] == 0) continue;
    const EntityIndex object = FindById(index.object_by_id, fi, v - kPixelOffset);
    if (object == kNoEntity) {
      return absl::InvalidArgumentError(absl::StrCat((dir / f.cat_map).string(), ": object id ", v - kPixelOffset,
                                                     " at cell [", first_cell[v] / cols, ", ", first_cell[v] % cols,
                                                     "] is not an object in building.yaml (floor ", f.id, ")"));
    }
    object_of_pixel[v] = static_cast<int32_t>(layout.footprint_entity.size());
    layout.footprint_entity.push_back(object);
    layout.footprint_offsets.push_back(layout.footprint_offsets.back() + pixel_count[v]);
  }
  std::vector<uint32_t> cursor(layout.footprint_offsets.begin(), layout.footprint_offsets.end() - 1);
  layout.footprint_cells.resize(layout.footprint_offsets.back());
  return ForCellChunks(cells, interrupt, "placing footprints", [&](size_t begin, size_t end) {
    for (size_t cell = begin; cell < end; ++cell) {
      const uint8_t v = cat_px[cell];
      if (v > kPixelOffset) layout.footprint_cells[cursor[object_of_pixel[v]]++] = static_cast<uint32_t>(cell);
    }
  });
}

// One floor: maps -> statuses, rooms, footprints.
absl::Status BuildFloorLayout(const std::filesystem::path& dir, const std::string& file, size_t fi,
                              const ReferenceFloor& f, const EntityIndexes& index, const GridImportOptions& options,
                              GridFloorLayout& layout) {
  SGPLAN_ASSIGN_OR_RETURN(FloorMaps maps, ReadFloorMaps(dir, f, options));
  layout.floor = index.floor[fi];
  layout.rows = static_cast<int32_t>(f.rows);
  layout.cols = static_cast<int32_t>(f.cols);
  layout.origin = f.origin;
  layout.resolution = f.resolution;
  layout.ground_z = f.ground_z;
  SGPLAN_RETURN_IF_ERROR(FillRooms(dir, f, fi, index, maps.rooms, options.interrupt, layout));
  SGPLAN_RETURN_IF_ERROR(FillStatuses(file, f, maps.categories, options, layout));
  return FillFootprints(dir, f, fi, index, maps.categories, options.interrupt, layout);
}

// A floor's up portal joins the down portal of the floor whose down_stairs_id matches (else the next floor in
// the file), at up_stairs_cost.
absl::StatusOr<std::vector<StairsLink>> LinkStairs(const ReferenceBuilding& building, const std::string& file) {
  std::vector<StairsLink> stairs;
  for (size_t fi = 0; fi < building.floors.size(); ++fi) {
    const ReferenceFloor& f = building.floors[fi];
    if (!f.up_portal || !std::isfinite(f.up_cost)) continue;  // .inf: no stairs (NaN is refused by the parser)
    std::optional<size_t> above;
    for (size_t fj = 0; fj < building.floors.size(); ++fj) {
      const ReferenceFloor& g = building.floors[fj];
      if (fj != fi && g.down_portal && f.up_stairs_id >= 0 && g.down_stairs_id == f.up_stairs_id) above = fj;
    }
    if (!above && fi + 1 < building.floors.size() && building.floors[fi + 1].down_portal) above = fi + 1;
    if (!above) {
      return absl::InvalidArgumentError(absl::StrCat(file, ": floor ", f.id, " up_stairs_portal (stairs ",
                                                     f.up_stairs_id, ") has no matching down_stairs_portal"));
    }
    if (!(f.up_cost > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat(file, ": floor ", f.id, " up_stairs_cost ", f.up_cost, " is not positive"));
    }
    const ReferenceFloor& g = building.floors[*above];
    stairs.push_back(StairsLink{fi, static_cast<uint32_t>(f.up_portal->row * f.cols + f.up_portal->col), *above,
                                static_cast<uint32_t>(g.down_portal->row * g.cols + g.down_portal->col), f.up_cost});
  }
  return stairs;
}

}  // namespace

absl::Status ValidateGridImportOptions(const GridImportOptions& options) {
  if (!(options.robot_radius >= 0) || !std::isfinite(options.robot_radius)) {
    return absl::InvalidArgumentError(absl::StrCat("robot_radius must be finite and >= 0, got ", options.robot_radius));
  }
  if (!(options.default_reach_distance >= 0) || !std::isfinite(options.default_reach_distance)) {
    return absl::InvalidArgumentError(
        absl::StrCat("default_reach_distance must be finite and >= 0, got ", options.default_reach_distance));
  }
  if (options.limits.max_grid_cells == 0) return absl::InvalidArgumentError("limits.max_grid_cells must be positive");
  SGPLAN_RETURN_IF_ERROR(common::ValidateFileAccess(options.files));
  return common::ValidateYamlLimits(options.yaml);
}

absl::StatusOr<SceneGraph> ImportReferenceGrid(const std::string& path, const GridImportOptions& options) {
  SGPLAN_RETURN_IF_ERROR(ValidateGridImportOptions(options));
  std::filesystem::path yaml_path(path);
  std::error_code ec;
  if (std::filesystem::is_directory(yaml_path, ec)) yaml_path /= "building.yaml";
  const std::filesystem::path dir = yaml_path.parent_path();
  const std::string file = yaml_path.string();
  SGPLAN_ASSIGN_OR_RETURN(std::string text,
                          common::ReadRegularFile(file, options.files, "scene file", options.interrupt));
  SGPLAN_ASSIGN_OR_RETURN(ReferenceBuilding building,
                          ParseReferenceBuilding(text, file, options.yaml, options.interrupt));
  std::string().swap(text);
  SGPLAN_RETURN_IF_ERROR(CheckBuilding(building, file, options.limits));

  SceneGraphBuilder builder;
  builder.set_name(building.name.empty() ? dir.filename().string() : building.name);
  builder.set_default_reach_distance(options.default_reach_distance);
  const EntityIndexes index = AddEntities(building, builder);
  std::vector<GridFloorLayout> layouts(building.floors.size());
  for (size_t fi = 0; fi < building.floors.size(); ++fi) {
    SGPLAN_RETURN_IF_ERROR(BuildFloorLayout(dir, file, fi, building.floors[fi], index, options, layouts[fi]));
  }
  SGPLAN_ASSIGN_OR_RETURN(std::vector<StairsLink> stairs, LinkStairs(building, file));
  SGPLAN_ASSIGN_OR_RETURN(GridSceneSize size, CountGridScene(layouts, stairs.size(), options.interrupt));
  SGPLAN_RETURN_IF_ERROR(CheckGridSize(size, file, options.limits));
  absl::StatusOr<SceneGraph> graph =
      AssembleGridScene(std::move(builder), std::move(layouts), stairs, options.interrupt);
  if (!graph.ok()) return absl::Status(graph.status().code(), absl::StrCat(file, ": ", graph.status().message()));
  return graph;
}

}  // namespace sgplan::scene
