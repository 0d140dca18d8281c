// Importer for the reference grid format of the paper's scenes (../shared/data/paper-scenes/README.md):
// building.yaml + per-floor room and category PNG maps -> 8-connected occupancy SceneGraph with grid form.
//
// Rules, as the README states them: a cell is a node when its category is ground (0), no obstacle cell
// (category != ground and != stairs) lies within the disk of radius floor(robot_radius / resolution) cells
// (integer offsets dx^2 + dy^2 <= R^2; R uses the coarser of the two axis resolutions) and its room id is > 0;
// stairs portal cells are always nodes. Moves are 8-connected at their Euclidean length in metres (per-axis
// resolution). Floors are joined only at the stairs portals, one directed edge each way at `up_stairs_cost`.
// Entity ids are the YAML uuids; the map ids are kept as Entity::external_id. Cell centres follow GridFloor.
#ifndef SGPLAN_CORE_SCENE_GRID_IMPORT_H_
#define SGPLAN_CORE_SCENE_GRID_IMPORT_H_

#include <cstdint>
#include <limits>
#include <string>

#include "absl/status/statusor.h"
#include "core/common/bounded_yaml.h"
#include "core/common/confined_files.h"
#include "core/common/interrupt.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

// What an import may build, checked from building.yaml and cheap counts before the expensive steps: entities
// and grid cells (from grid_map_size, which each map's PNG header must match) before any map is decoded, nodes
// and edges (counted from the decoded cells) before the graph is assembled. Refusals are
// common::LimitExceededError named "scene_entities", "grid_cells", "scene_nodes" or "scene_edges".
struct SceneSizeLimits {
  uint64_t max_nodes = std::numeric_limits<uint64_t>::max();
  uint64_t max_edges = std::numeric_limits<uint64_t>::max();  // directed
  uint64_t max_entities = std::numeric_limits<uint64_t>::max();
  uint64_t max_grid_cells = uint64_t{1} << 32;  // all floors together
};

struct GridImportOptions {
  GridImportOptions() = default;
  // The geometry alone, every other option at its default.
  GridImportOptions(double robot_radius_m, double reach_distance_m)
      : robot_radius(robot_radius_m), default_reach_distance(reach_distance_m) {}

  double robot_radius = 0.2;            // metres, for obstacle inflation
  double default_reach_distance = 0.7;  // metres, for reach(object_<id>)
  common::FileAccess files;             // how building.yaml and every map it names are read
  common::YamlLimits yaml;              // what building.yaml may expand to
  SceneSizeLimits limits;
  const common::Interrupt* interrupt = nullptr;  // polled through every step; null = never stops
};

// InvalidArgument naming the option at fault.
absl::Status ValidateGridImportOptions(const GridImportOptions& options);

// `building_dir` holds building.yaml, room_maps/ and cat_maps/ (or `path` is building.yaml itself). Every file
// is read through `options.files` (map paths are relative to building.yaml's directory, under the same
// confinement). Errors name the file and the entity: missing map, map size differing from grid_map_size,
// unknown room id in a map, bad YAML (with line), a limit of `options` (RESOURCE_EXHAUSTED), grid too large
// (no allocation is attempted above 2^28 cells per floor), the interrupt (CANCELLED / DEADLINE_EXCEEDED).
absl::StatusOr<SceneGraph> ImportReferenceGrid(const std::string& path, const GridImportOptions& options);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_GRID_IMPORT_H_
