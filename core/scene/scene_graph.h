// The scene graph G = (V, E, {A_k}) of paper §II Def. 1 (design §2): nodes with 3-D positions, floors and
// rooms; CSR out-edges with positive finite costs; attribute entities (floors, rooms, objects and any further
// kind a scene declares) with ids, names, parents, centres and node sets; optional grid form per floor.
//
// Immutable once built (by SceneGraphBuilder, the importers or the generator) and stored in flat,
// index-addressed arrays, so one instance can be shared by any number of concurrent plans: every method is
// const and thread-safe.
#ifndef SGPLAN_CORE_SCENE_SCENE_GRAPH_H_
#define SGPLAN_CORE_SCENE_SCENE_GRAPH_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/huge_page_allocator.h"

namespace sgplan::scene {

// Index of a node in [0, num_nodes()).
using NodeIndex = uint32_t;
// Index of an entity in [0, num_entities()); kNoEntity where there is none (a node in no room, a floor's parent).
using EntityIndex = int32_t;
inline constexpr EntityIndex kNoEntity = -1;
inline constexpr NodeIndex kNoNode = UINT32_MAX;

enum class EntityKind : uint8_t { kFloor, kRoom, kObject, kCustom };
absl::string_view EntityKindName(EntityKind kind);  // "floor", "room", "object", "custom"

// One attribute a ∈ A_k. Node sets are spans into the graph's flat arrays.
struct Entity {
  uint64_t id = 0;  // unique across the scene (the paper's uuid); never 0
  EntityKind kind = EntityKind::kCustom;
  std::string kind_name;           // "floor", "room", "object" or the declared custom kind (e.g. "affordance")
  std::string name;                // category, e.g. "bathroom", "chair"
  EntityIndex parent = kNoEntity;  // object -> room -> floor; floors have none
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::vector<std::string> affordances;                         // objects: "sit on", "clean", ...
  std::vector<std::pair<std::string, std::string>> properties;  // anything else (material, ...), sorted by key
  int64_t external_id = -1;  // the id the source used (e.g. the PNG map id), -1 when none
};

// Why a grid cell is or is not a node (reference-grid semantics; see grid_import.h).
enum class CellStatus : uint8_t {
  kFree = 0,      // a node
  kObstacle = 1,  // category is not ground (wall, object, stairs, n/a, ...)
  kInflated = 2,  // ground, but within the robot radius of an obstacle
  kNoRoom = 3,    // ground and clear, but in no room (room id <= 0)
  kOutside = 4,   // (row, col) outside the floor's grid
};
absl::string_view CellStatusName(CellStatus status);

// Grid form of one floor: cell (row, col) has its centre at
//   x = origin.x() + (row + 0.5) * resolution.x(),  y = origin.y() + (col + 0.5) * resolution.y(),  z = ground_z
// (rows run along x and columns along y, as in the reference building.yaml files).
struct GridFloor {
  EntityIndex floor = kNoEntity;
  int32_t rows = 0;
  int32_t cols = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();      // metres
  Eigen::Vector2d resolution = Eigen::Vector2d::Ones();  // metres per cell along (rows, cols)
  double ground_z = 0.0;
  std::vector<NodeIndex> cell_node;     // rows*cols, row-major; kNoNode where the cell is not a node
  std::vector<CellStatus> cell_status;  // rows*cols, row-major
  // Object footprints on this floor: cells (row-major index) of each object, CSR by footprint_entity.
  std::vector<EntityIndex> footprint_entity;
  std::vector<uint32_t> footprint_offsets;  // footprint_entity.size() + 1
  std::vector<uint32_t> footprint_cells;
};

// What an importer left out of the source, so that a caller can report it (the counts are 0 for sources
// that drop nothing).
struct ImportReport {
  uint64_t dropped_edges = 0;  // edges with an end the source does not have
  uint64_t dropped_nodes = 0;  // nodes the import options excluded (e.g. clearance below the robot radius)
};

// A node's place in grid form.
struct GridCell {
  int32_t row = 0;
  int32_t col = 0;
  int32_t grid_floor = 0;  // index into grid_floors()
};

// An object as a scene version places it (UpdateScene: moved, added or removed; scene_edits.h). `index` is the
// loaded graph's entity index, or for an added object the next index past the entities before it.
struct ObjectPlacement {
  EntityIndex index = kNoEntity;
  bool present = true;                    // false: removed (the index stays taken, so other entities keep theirs)
  Entity entity;                          // kind object; parent = its room
  int32_t grid_floor = -1;                // the grid floor of its footprint, -1 for none
  std::vector<uint32_t> footprint_cells;  // row-major, ascending
};

class SceneGraph {
 public:
  SceneGraph() = default;
  SceneGraph(SceneGraph&&) noexcept = default;
  SceneGraph& operator=(SceneGraph&&) noexcept = default;
  SceneGraph& operator=(const SceneGraph&) = delete;

  const std::string& name() const { return name_; }
  double default_reach_distance() const { return default_reach_distance_; }

  // --- Nodes and edges -----------------------------------------------------------------------------------
  size_t num_nodes() const { return position_.size(); }
  size_t num_edges() const { return edge_target_.size(); }  // directed edges (undirected ones count twice)
  const Eigen::Vector3d& position(NodeIndex n) const { return position_[n]; }
  EntityIndex node_floor(NodeIndex n) const { return node_floor_[n]; }
  EntityIndex node_room(NodeIndex n) const { return node_room_[n]; }  // kNoEntity: in no room
  // The id the source graph gave each node (e.g. a Spark-DSG NodeSymbol); absent for sources without ids.
  bool has_node_external_ids() const { return !node_external_id_.empty(); }
  std::optional<uint64_t> FindNodeExternalId(NodeIndex n) const {
    if (n >= node_external_id_.size()) return std::nullopt;
    return node_external_id_[n];
  }
  const ImportReport& import_report() const { return import_report_; }
  // Out-edges of n: targets and costs, parallel contiguous spans.
  std::span<const NodeIndex> out_targets(NodeIndex n) const {
    return {edge_target_.data() + edge_offset_[n], edge_target_.data() + edge_offset_[n + 1]};
  }
  std::span<const double> out_costs(NodeIndex n) const {
    return {edge_cost_.data() + edge_offset_[n], edge_cost_.data() + edge_offset_[n + 1]};
  }
  // Whole CSR arrays, for algorithms that walk them directly.
  std::span<const uint64_t> edge_offsets() const { return edge_offset_; }
  std::span<const NodeIndex> edge_targets() const { return edge_target_; }
  std::span<const double> edge_costs() const { return edge_cost_; }

  // --- Entities ------------------------------------------------------------------------------------------
  size_t num_entities() const { return entities_.size(); }
  const Entity& entity(EntityIndex e) const { return entities_[e]; }
  std::span<const EntityIndex> floors() const { return floors_; }  // entity indices of each kind, id order
  std::span<const EntityIndex> rooms() const { return rooms_; }
  std::span<const EntityIndex> objects() const { return objects_; }
  std::span<const EntityIndex> customs() const { return customs_; }
  // The entity's node set V_a, sorted: a floor's or room's nodes; an object's or custom entity's member nodes
  // (for grid objects the footprint is not free space: see GridFloor::footprint_cells).
  std::span<const NodeIndex> members(EntityIndex e) const {
    return {member_nodes_.data() + member_offset_[e], member_nodes_.data() + member_offset_[e + 1]};
  }
  // Rooms: the rooms connected to it (entity indices, sorted); empty for other kinds.
  std::span<const EntityIndex> connected(EntityIndex e) const {
    return {connected_.data() + connected_offset_[e], connected_.data() + connected_offset_[e + 1]};
  }
  std::span<const EntityIndex> children(EntityIndex e) const {
    return {children_.data() + children_offset_[e], children_.data() + children_offset_[e + 1]};
  }
  // An object a scene update removed: its index stays taken but it has no id lookup, members, footprint, parent
  // link or place in objects(). Never true on a loaded graph.
  bool removed(EntityIndex e) const { return std::binary_search(removed_.begin(), removed_.end(), e); }
  std::span<const EntityIndex> removed_objects() const { return removed_; }  // ascending
  // Whether `id` was an object that a scene update removed.
  bool WasRemoved(uint64_t id) const;

  // Lookup by unique id: Find* may return nothing; Get* returns NotFound (or InvalidArgument for the wrong
  // kind) naming the id.
  std::optional<EntityIndex> FindEntity(uint64_t id) const;
  absl::StatusOr<EntityIndex> GetEntity(uint64_t id) const;
  std::optional<EntityIndex> FindEntity(EntityKind kind, uint64_t id) const;
  absl::StatusOr<EntityIndex> GetEntity(EntityKind kind, uint64_t id) const;
  const Entity* FindFloor(uint64_t id) const { return FindOfKind(EntityKind::kFloor, id); }
  const Entity* FindRoom(uint64_t id) const { return FindOfKind(EntityKind::kRoom, id); }
  const Entity* FindObject(uint64_t id) const { return FindOfKind(EntityKind::kObject, id); }
  absl::StatusOr<const Entity*> GetFloor(uint64_t id) const { return GetOfKind(EntityKind::kFloor, id); }
  absl::StatusOr<const Entity*> GetRoom(uint64_t id) const { return GetOfKind(EntityKind::kRoom, id); }
  absl::StatusOr<const Entity*> GetObject(uint64_t id) const { return GetOfKind(EntityKind::kObject, id); }

  // --- Grid form (reference-grid scenes and generated buildings) -----------------------------------------
  bool has_grid() const { return !grid_floors_.empty(); }
  std::span<const GridFloor> grid_floors() const { return grid_floors_; }
  // Grid floor index of a floor entity, if that floor has grid form.
  std::optional<int32_t> GridFloorOf(EntityIndex floor) const;
  // (row, col, floor) -> node. `floor_id` is the floor's unique id, or — as in the reference scenes'
  // initial_positions.yaml — its external (map) id when no floor has that unique id. The status says why a
  // cell is not a node: NotFound (no such floor / no grid), OutOfRange (outside the grid) or
  // FailedPrecondition naming the cell's CellStatus ("inflated", "obstacle", "no room").
  absl::StatusOr<NodeIndex> NodeAtCell(int32_t row, int32_t col, uint64_t floor_id) const;
  CellStatus CellStatusAt(int32_t row, int32_t col, uint64_t floor_id) const;
  // node -> (row, col, grid floor); nullopt for nodes without grid form.
  std::optional<GridCell> CellOfNode(NodeIndex n) const;

  // Nearest node to a point: on the floor whose height (ground_z, else its nodes' mean z) is closest to
  // p.z(), by planar distance. nullopt only for an empty graph.
  std::optional<NodeIndex> NearestNode(const Eigen::Vector3d& p) const;

  // Approximate heap bytes held by this graph.
  size_t MemoryBytes() const;
  // Number of weakly connected components of (V, E).
  size_t CountConnectedComponents() const;

  // This graph with other edges (CSR, over the same nodes) and the same nodes, entities and grid, its rooms listed
  // as connected only where `keep_connection(room_a, room_b)`, and its objects placed as `objects` says (ascending
  // index; each replaces or appends one object): a scene version after UpdateScene (scene_edits.h).
  SceneGraph WithEdges(common::DenseHugeVector<uint64_t> offsets, common::DenseHugeVector<NodeIndex> targets,
                       common::DenseHugeVector<double> costs,
                       const std::function<bool(EntityIndex, EntityIndex)>& keep_connection,
                       std::span<const ObjectPlacement> objects = {}) const;

 private:
  friend class SceneGraphBuilder;
  // Copying a 10^7-node graph by accident would hurt: share it (e.g. by shared_ptr<const SceneGraph>) instead.
  // WithEdges copies what it keeps, member by member.
  SceneGraph(const SceneGraph&) = delete;
  const Entity* FindOfKind(EntityKind kind, uint64_t id) const;
  absl::StatusOr<const Entity*> GetOfKind(EntityKind kind, uint64_t id) const;
  // WithEdges' object step, on its fresh copy (object_placement.cc).
  void PlaceObjects(std::span<const ObjectPlacement> objects);
  // `placed[e]`: entity e is one of `objects`.
  void RebuildMembers(const std::vector<bool>& placed);
  void RebuildChildren();
  void RebuildFootprints(std::span<const ObjectPlacement> objects, const std::vector<bool>& placed);

  std::string name_;
  double default_reach_distance_ = 0.0;

  common::DenseHugeVector<Eigen::Vector3d> position_;
  common::DenseHugeVector<EntityIndex> node_floor_;
  common::DenseHugeVector<EntityIndex> node_room_;
  common::DenseHugeVector<uint64_t> node_external_id_;  // empty, or one per node
  ImportReport import_report_;
  common::DenseHugeVector<uint64_t> edge_offset_{0};
  common::DenseHugeVector<NodeIndex> edge_target_;
  common::DenseHugeVector<double> edge_cost_;

  std::vector<Entity> entities_;
  std::vector<EntityIndex> floors_, rooms_, objects_, customs_;
  std::vector<uint64_t> member_offset_{0};
  common::DenseHugeVector<NodeIndex> member_nodes_;
  std::vector<uint32_t> connected_offset_{0};
  std::vector<EntityIndex> connected_;
  std::vector<uint32_t> children_offset_{0};
  std::vector<EntityIndex> children_;
  absl::flat_hash_map<uint64_t, EntityIndex> index_of_id_;
  std::vector<EntityIndex> removed_;  // ascending

  std::vector<GridFloor> grid_floors_;
  std::vector<int32_t> grid_floor_of_entity_;    // per entity: grid floor index or -1
  common::DenseHugeVector<uint32_t> node_cell_;  // per node: row-major cell index (grid scenes only)
};

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SCENE_GRAPH_H_
