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

#include <string>

#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

struct GridImportOptions {
  double robot_radius = 0.2;            // metres, for obstacle inflation
  double default_reach_distance = 0.7;  // metres, for reach(object_<id>)
};

// `building_dir` holds building.yaml, room_maps/ and cat_maps/ (or `path` is building.yaml itself). Errors name
// the file and the entity: missing map, map size differing from grid_map_size, unknown room id in a map,
// bad YAML (with line), grid too large (no allocation is attempted above 2^28 cells per floor).
absl::StatusOr<SceneGraph> ImportReferenceGrid(const std::string& path, const GridImportOptions& options);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_GRID_IMPORT_H_
