// Changes to a loaded scene graph, as a robot's world changes while it plans (UpdateScene): blocked nodes, closed
// passages between rooms, traversal-cost factors over regions, and objects moved, added or removed. SceneEdits is
// the sum of every change so far, relative to the graph as loaded; a scene version is that graph with its edits
// applied (ApplySceneEdits), so unblocking a node or opening a passage gives back exactly the edges it had. Nodes
// and every entity but the edited objects are untouched: node and entity indices mean the same in every version
// (an added object takes the next index; a removed one keeps its index, unused). Labels change only where an
// object moved, came or went.
#ifndef SGPLAN_CORE_SCENE_SCENE_EDITS_H_
#define SGPLAN_CORE_SCENE_SCENE_EDITS_H_

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include "absl/container/btree_map.h"
#include "absl/container/btree_set.h"
#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

// A region of one floor in metres, in the floor's (x, y): a disk, or an axis-aligned box.
struct FloorRegion {
  EntityIndex floor = kNoEntity;
  bool is_disk = true;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // disk
  double radius = 0;
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  // box
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
};

// The nodes of the region's floor inside it, ascending.
std::vector<NodeIndex> NodesInRegion(const SceneGraph& graph, const FloorRegion& region);

// What the edits did to the loaded graph, for the caller's report.
struct EditTotals {
  uint64_t nodes_blocked = 0;
  uint64_t edges_removed = 0;  // directed edges
  uint64_t edges_scaled = 0;   // directed edges that cost more than as loaded
};

// An object as the updates so far left it.
struct ObjectEdit {
  EntityIndex loaded_index = kNoEntity;  // the loaded graph's entity; kNoEntity for an added object
  bool present = true;                   // false: removed
  Entity entity;                         // kind object, with its centre (and its room as parent) where it is now

  bool operator==(const ObjectEdit& other) const;
};

class SceneEdits {
 public:
  explicit SceneEdits(size_t num_nodes) : blocked_(num_nodes, false) {}

  void Block(std::span<const NodeIndex> nodes, bool blocked);
  // The passage between two rooms (entity indices): closed removes every edge between their nodes.
  void SetPassageClosed(EntityIndex room_a, EntityIndex room_b, bool closed);
  // Sets the nodes' cost factor (>= 1, checked by the caller): an edge costs its loaded cost times the larger
  // factor of its two ends.
  void SetCostFactor(std::span<const NodeIndex> nodes, double factor);
  // Sets object `id`'s state (moved, added or removed). An added object's id is listed, in order of its first
  // addition, so that every replica of the same updates gives it the same entity index.
  void SetObject(uint64_t id, ObjectEdit edit);
  // Object `id` (a loaded one) as loaded again: moving it back where it was undoes the move, members and all.
  void RestoreObject(uint64_t id) { objects_.erase(id); }

  bool blocked(NodeIndex n) const { return blocked_[n]; }
  double cost_factor(NodeIndex n) const { return cost_factor_.empty() ? 1.0 : cost_factor_[n]; }
  bool PassageClosed(EntityIndex a, EntityIndex b) const { return closed_.contains(Ordered(a, b)); }
  bool HasClosedPassages() const { return !closed_.empty(); }
  const ObjectEdit* FindObject(uint64_t id) const;
  bool HasObjectEdits() const { return !objects_.empty(); }
  // Whether both place every object alike (then both versions label every mission alike).
  bool SameObjectsAs(const SceneEdits& other) const { return objects_ == other.objects_; }
  // Edited objects by id, and the added ones' ids in order of first addition.
  const absl::btree_map<uint64_t, ObjectEdit>& ObjectEdits() const { return objects_; }
  std::span<const uint64_t> AddedObjects() const { return added_; }
  // Whether every edge costs at least as much under these edits as under `base` (a removed edge: infinitely
  // much): every node `base` blocks is blocked, every passage it closes is closed, no node's factor is lower.
  // Then lower bounds computed on base's version (a planner's h_LTL) are lower bounds on this one.
  bool CostsAtLeast(const SceneEdits& base) const;

  // What the edits consist of, in a canonical order (for a digest): the blocked nodes ascending, the closed
  // passages as (smaller, larger) room indices ascending, and (node, factor) for every factor other than 1.
  std::vector<NodeIndex> BlockedNodes() const;
  std::vector<std::pair<EntityIndex, EntityIndex>> ClosedPassages() const { return {closed_.begin(), closed_.end()}; }
  std::vector<std::pair<NodeIndex, double>> CostFactors() const;

 private:
  static std::pair<EntityIndex, EntityIndex> Ordered(EntityIndex a, EntityIndex b) {
    return a < b ? std::pair{a, b} : std::pair{b, a};
  }
  std::vector<bool> blocked_;
  std::vector<double> cost_factor_;  // empty until a factor is set: all 1
  absl::btree_set<std::pair<EntityIndex, EntityIndex>> closed_;
  absl::btree_map<uint64_t, ObjectEdit> objects_;
  std::vector<uint64_t> added_;
};

// Whether the loaded graph has an edge between the two rooms' nodes (either way).
bool RoomsShareAnEdge(const SceneGraph& graph, EntityIndex room_a, EntityIndex room_b);

// Where an edited object stands in a version of `loaded`: its entity, and on a grid floor its footprint — a moved
// footprint shifted by whole cells with its centre (on the floor it had), else the cells under its box, or under
// its centre when it has no box. Ascending index: loaded objects, then added ones in order.
std::vector<ObjectPlacement> PlaceEditedObjects(const SceneGraph& loaded, const SceneEdits& edits);

// `loaded` with `edits` applied: an edge is kept unless an end is blocked or it crosses a closed passage, and
// costs its loaded cost times the larger factor of its ends; rooms joined only by closed passages are no longer
// listed as connected; edited objects are placed (PlaceEditedObjects). `totals` (may be null) gets what changed.
SceneGraph ApplySceneEdits(const SceneGraph& loaded, const SceneEdits& edits, EditTotals* totals = nullptr);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SCENE_EDITS_H_
