// Reference-grid importer: building.yaml + PNG maps -> cell statuses (inflation by exact EDT), rooms, object
// footprints and stairs links -> AssembleGridScene.
#include "core/scene/grid_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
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

absl::StatusOr<std::string> ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct FloorMaps {
  GrayImage rooms;
  GrayImage categories;
};

absl::StatusOr<FloorMaps> ReadFloorMaps(const std::filesystem::path& dir, const ReferenceFloor& floor) {
  FloorMaps maps;
  const uint64_t cells = static_cast<uint64_t>(floor.rows) * static_cast<uint64_t>(floor.cols);
  for (auto [rel, image] : {std::pair{&floor.room_map, &maps.rooms}, std::pair{&floor.cat_map, &maps.categories}}) {
    const std::string path = (dir / *rel).string();
    absl::StatusOr<GrayImage> read = ReadGrayPng(path, cells);
    if (!read.ok()) {
      if (absl::IsResourceExhausted(read.status())) {
        return absl::InvalidArgumentError(absl::StrCat(read.status().message(), " (floor ", floor.id,
                                                       " grid_map_size is [", floor.rows, ", ", floor.cols, "])"));
      }
      return absl::Status(read.status().code(), absl::StrCat(read.status().message(), " (floor ", floor.id, ")"));
    }
    if (read->height != floor.rows || read->width != floor.cols) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": map is ", read->height, " rows x ", read->width,
                                                     " cols but floor ", floor.id, " grid_map_size is [", floor.rows,
                                                     ", ", floor.cols, "]"));
    }
    *image = *std::move(read);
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

}  // namespace

absl::StatusOr<SceneGraph> ImportReferenceGrid(const std::string& path, const GridImportOptions& options) {
  if (!(options.robot_radius >= 0) || !std::isfinite(options.robot_radius)) {
    return absl::InvalidArgumentError(absl::StrCat("robot_radius must be finite and >= 0, got ", options.robot_radius));
  }
  std::filesystem::path yaml_path(path);
  std::error_code ec;
  if (std::filesystem::is_directory(yaml_path, ec)) yaml_path /= "building.yaml";
  const std::filesystem::path dir = yaml_path.parent_path();
  absl::StatusOr<std::string> text = ReadText(yaml_path.string());
  if (!text.ok()) return text.status();
  absl::StatusOr<ReferenceBuilding> building = ParseReferenceBuilding(*text, yaml_path.string());
  if (!building.ok()) return building.status();

  SceneGraphBuilder builder;
  builder.set_name(building->name.empty() ? dir.filename().string() : building->name);
  builder.set_default_reach_distance(options.default_reach_distance);

  // Entities: floors, then rooms, then objects; map ids -> entity per floor.
  std::vector<EntityIndex> floor_entity;
  std::vector<absl::flat_hash_map<int64_t, EntityIndex>> room_by_id(building->floors.size());
  std::vector<absl::flat_hash_map<int64_t, EntityIndex>> object_by_id(building->floors.size());
  for (const ReferenceFloor& f : building->floors) {
    if (f.rows <= 0 || f.cols <= 0 ||
        static_cast<uint64_t>(f.rows) * static_cast<uint64_t>(f.cols) > kMaxCellsPerFloor) {
      return absl::InvalidArgumentError(absl::StrCat(yaml_path.string(), ": floor ", f.id, " grid_map_size [", f.rows,
                                                     ", ", f.cols, "] is empty or exceeds ", kMaxCellsPerFloor,
                                                     " cells"));
    }
    if (!(f.resolution.minCoeff() > 0) || !f.resolution.allFinite() || !f.origin.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat(yaml_path.string(), ": floor ", f.id, " grid_map_origin/resolution is not valid"));
    }
    EntitySpec spec;
    spec.entity = MakeEntity(EntityKind::kFloor, f.uuid, f.name, f.id);
    spec.entity.centre = Eigen::Vector3d(f.origin.x() + 0.5 * f.rows * f.resolution.x(),
                                         f.origin.y() + 0.5 * f.cols * f.resolution.y(), f.ground_z);
    floor_entity.push_back(builder.AddEntity(std::move(spec)));
  }
  for (size_t fi = 0; fi < building->floors.size(); ++fi) {
    for (const ReferenceRoom& room : building->floors[fi].rooms) {
      EntitySpec spec;
      spec.entity = MakeEntity(EntityKind::kRoom, room.uuid, room.name, room.id);
      spec.entity.centre = room.location;
      spec.entity.size = room.size;
      spec.parent_id = building->floors[fi].uuid;
      spec.connected_ids = room.connected_uuids;
      room_by_id[fi][room.id] = builder.AddEntity(std::move(spec));
    }
  }
  for (size_t fi = 0; fi < building->floors.size(); ++fi) {
    for (const ReferenceRoom& room : building->floors[fi].rooms) {
      for (const ReferenceObject& object : room.objects) {
        EntitySpec spec;
        spec.entity = MakeEntity(EntityKind::kObject, object.uuid, object.name, object.id);
        spec.entity.centre = object.location;
        spec.entity.size = object.size;
        spec.entity.affordances = object.affordances;
        if (!object.materials.empty())
          spec.entity.properties.emplace_back("material", absl::StrJoin(object.materials, ","));
        spec.parent_id = room.uuid;
        object_by_id[fi][object.id] = builder.AddEntity(std::move(spec));
      }
    }
  }

  // Per floor: maps -> statuses, rooms, footprints.
  std::vector<GridFloorLayout> layouts(building->floors.size());
  for (size_t fi = 0; fi < building->floors.size(); ++fi) {
    const ReferenceFloor& f = building->floors[fi];
    absl::StatusOr<FloorMaps> maps = ReadFloorMaps(dir, f);
    if (!maps.ok()) return maps.status();
    const int32_t rows = static_cast<int32_t>(f.rows), cols = static_cast<int32_t>(f.cols);
    const size_t cells = static_cast<size_t>(rows) * cols;
    GridFloorLayout& layout = layouts[fi];
    layout.floor = floor_entity[fi];
    layout.rows = rows;
    layout.cols = cols;
    layout.origin = f.origin;
    layout.resolution = f.resolution;
    layout.ground_z = f.ground_z;

    // Rooms per cell, through a 256-entry pixel table.
    EntityIndex room_of_pixel[256];
    bool pixel_seen[256] = {false};
    for (int v = 0; v < 256; ++v) {
      room_of_pixel[v] = v - kPixelOffset > 0 ? FindById(room_by_id, fi, v - kPixelOffset) : kNoEntity;
    }
    layout.room.resize(cells);
    const uint8_t* room_px = maps->rooms.pixels.data();
    for (size_t cell = 0; cell < cells; ++cell) {
      layout.room[cell] = room_of_pixel[room_px[cell]];
      pixel_seen[room_px[cell]] = true;
    }
    for (int v = kPixelOffset + 1; v < 256; ++v) {
      if (pixel_seen[v] && room_of_pixel[v] == kNoEntity) {
        return absl::InvalidArgumentError(absl::StrCat((dir / f.room_map).string(), ": room id ", v - kPixelOffset,
                                                       " is not a room in building.yaml (floor ", f.id, ")"));
      }
    }

    // Obstacles for inflation: not ground and not stairs.
    const uint8_t* cat_px = maps->categories.pixels.data();
    std::vector<uint8_t> obstacle(cells);
    for (size_t cell = 0; cell < cells; ++cell) {
      const uint8_t v = cat_px[cell];
      obstacle[cell] = (v != kGroundPixel && v != kStairsUpPixel && v != kStairsDownPixel) ? 1 : 0;
    }
    const double radius_cells = std::floor(options.robot_radius / f.resolution.maxCoeff() + 1e-9);
    const int64_t radius_sq = static_cast<int64_t>(radius_cells * radius_cells);
    std::vector<int64_t> dist_sq;
    if (radius_sq > 0) dist_sq = SquaredDistanceTransform(obstacle, rows, cols);
    std::vector<uint8_t>().swap(obstacle);
    layout.status.resize(cells);
    for (size_t cell = 0; cell < cells; ++cell) {
      CellStatus s;
      if (cat_px[cell] != kGroundPixel) {
        s = CellStatus::kObstacle;
      } else if (radius_sq > 0 && dist_sq[cell] <= radius_sq) {
        s = CellStatus::kInflated;
      } else if (layout.room[cell] == kNoEntity) {
        s = CellStatus::kNoRoom;
      } else {
        s = CellStatus::kFree;
      }
      layout.status[cell] = s;
    }
    for (const auto& portal : {f.up_portal, f.down_portal}) {
      if (!portal) continue;
      if (portal->row < 0 || portal->col < 0 || portal->row >= rows || portal->col >= cols) {
        return absl::InvalidArgumentError(absl::StrCat(yaml_path.string(), ": floor ", f.id, " stairs portal [",
                                                       portal->row, ", ", portal->col, "] is outside the grid"));
      }
      layout.status[static_cast<size_t>(portal->row) * cols + portal->col] = CellStatus::kFree;
    }

    // Object footprints: cells with category id >= 1, grouped per object present on this floor.
    uint32_t pixel_count[256] = {0};
    uint32_t first_cell[256] = {0};
    for (size_t cell = 0; cell < cells; ++cell) {
      if (pixel_count[cat_px[cell]]++ == 0) first_cell[cat_px[cell]] = static_cast<uint32_t>(cell);
    }
    int32_t object_of_pixel[256];
    std::fill(std::begin(object_of_pixel), std::end(object_of_pixel), -1);
    for (int v = kPixelOffset + 1; v < 256; ++v) {
      if (pixel_count[v] == 0) continue;
      const EntityIndex object = FindById(object_by_id, fi, v - kPixelOffset);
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
    for (size_t cell = 0; cell < cells; ++cell) {
      const uint8_t v = cat_px[cell];
      if (v > kPixelOffset) layout.footprint_cells[cursor[object_of_pixel[v]]++] = static_cast<uint32_t>(cell);
    }
  }

  // Stairs: a floor's up portal joins the down portal of the floor whose down_stairs_id matches (else the next
  // floor in the file), at up_stairs_cost.
  std::vector<StairsLink> stairs;
  for (size_t fi = 0; fi < building->floors.size(); ++fi) {
    const ReferenceFloor& f = building->floors[fi];
    if (!f.up_portal || !std::isfinite(f.up_cost)) continue;
    std::optional<size_t> above;
    for (size_t fj = 0; fj < building->floors.size(); ++fj) {
      const ReferenceFloor& g = building->floors[fj];
      if (fj != fi && g.down_portal && f.up_stairs_id >= 0 && g.down_stairs_id == f.up_stairs_id) above = fj;
    }
    if (!above && fi + 1 < building->floors.size() && building->floors[fi + 1].down_portal) above = fi + 1;
    if (!above) {
      return absl::InvalidArgumentError(absl::StrCat(yaml_path.string(), ": floor ", f.id, " up_stairs_portal (stairs ",
                                                     f.up_stairs_id, ") has no matching down_stairs_portal"));
    }
    if (!(f.up_cost > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat(yaml_path.string(), ": floor ", f.id, " up_stairs_cost ", f.up_cost, " is not positive"));
    }
    const ReferenceFloor& g = building->floors[*above];
    stairs.push_back(StairsLink{fi, static_cast<uint32_t>(f.up_portal->row * f.cols + f.up_portal->col), *above,
                                static_cast<uint32_t>(g.down_portal->row * g.cols + g.down_portal->col), f.up_cost});
  }
  absl::StatusOr<SceneGraph> graph = AssembleGridScene(std::move(builder), std::move(layouts), stairs);
  if (!graph.ok()) {
    return absl::Status(graph.status().code(), absl::StrCat(yaml_path.string(), ": ", graph.status().message()));
  }
  return graph;
}

}  // namespace sgplan::scene
