// Procedural multi-floor buildings for the demo, tests and scaling benchmarks (design §2, input 3): floors of
// rooms (bedroom, bathroom, kitchen, ...) along a central corridor, doors through the walls, a staircase
// joining consecutive floors, objects with categories and affordances. Deterministic from the seed on every
// platform (own PRNG and distributions). Output has grid form with the same cell semantics as the
// reference-grid importer, so it can be rendered and started from (row, col, floor).
#ifndef SGPLAN_CORE_SCENE_GENERATOR_H_
#define SGPLAN_CORE_SCENE_GENERATOR_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

struct GeneratorParams {
  uint64_t seed = 1;
  int floors = 2;
  int rooms_per_floor = 6;    // split evenly on both sides of the corridor
  int room_cells = 40;        // nominal room side in cells (each room varies by +-25%)
  int corridor_cells = 12;    // corridor width in cells
  int objects_per_room = 3;   // nominal; actual count varies per room (0 .. 2x)
  double resolution = 0.05;   // metres per cell
  double floor_height = 3.0;  // metres between floors
  double stairs_cost = 4.0;   // metres, cost of each stairs move
  double default_reach_distance = 0.5;

  // Parameters whose building has about `nodes` nodes (10^3 .. 10^8) with the given floors.
  static GeneratorParams ForNodeCount(uint64_t nodes, int floors, uint64_t seed);
};

// InvalidArgument naming the parameter when out of range.
absl::StatusOr<SceneGraph> GenerateBuilding(const GeneratorParams& params);

// The project's bundled demo scene: 2 floors, 10 rooms, about 20k nodes (seed fixed).
GeneratorParams DemoSceneParams();
absl::StatusOr<SceneGraph> DemoScene();

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_GENERATOR_H_
