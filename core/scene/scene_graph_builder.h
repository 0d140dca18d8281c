// Builds an immutable SceneGraph from nodes, edges, entities and grid floors, and validates it: every error
// names the offending node, edge, entity or cell (dangling edge, cost <= 0 / NaN / inf, NaN position,
// duplicate or zero id, missing parent or parent cycle, node in no floor, ...).
#ifndef SGPLAN_CORE_SCENE_SCENE_GRAPH_BUILDER_H_
#define SGPLAN_CORE_SCENE_SCENE_GRAPH_BUILDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

// An entity as given to the builder: links by unique id, resolved (and checked) in Build().
struct EntitySpec {
  Entity entity;                        // entity.parent is ignored; parent_id is used instead
  uint64_t parent_id = 0;               // 0 = no parent
  std::vector<uint64_t> connected_ids;  // rooms: connected rooms (made symmetric by Build)
  std::vector<NodeIndex> member_nodes;  // objects and custom kinds; floors/rooms take theirs from the nodes
};

class SceneGraphBuilder {
 public:
  SceneGraphBuilder() = default;

  void set_name(std::string name) { name_ = std::move(name); }
  void set_default_reach_distance(double metres) { default_reach_distance_ = metres; }
  void ReserveNodes(size_t n);
  void ReserveEdges(size_t m);

  // Entities are indexed in the order they are added; the returned index is what nodes refer to.
  EntityIndex AddEntity(EntitySpec spec);
  size_t num_entities() const { return entities_.size(); }
  const EntitySpec& entity_spec(EntityIndex e) const { return entities_[e]; }
  EntitySpec& mutable_entity_spec(EntityIndex e) { return entities_[e]; }
  // Objects and custom kinds: replaces the member nodes (e.g. once the nodes exist).
  void SetMemberNodes(EntityIndex e, std::vector<NodeIndex> nodes) { entities_[e].member_nodes = std::move(nodes); }
  double default_reach_distance() const { return default_reach_distance_; }

  // `floor` must be a floor entity, `room` a room entity or kNoEntity.
  NodeIndex AddNode(const Eigen::Vector3d& position, EntityIndex floor, EntityIndex room);
  size_t num_nodes() const { return position_.size(); }

  // The source's id of each node (all nodes, in node order), e.g. Spark-DSG NodeSymbols; optional.
  void SetNodeExternalIds(common::DenseHugeVector<uint64_t> ids) { node_external_id_ = std::move(ids); }
  void set_import_report(const ImportReport& report) { import_report_ = report; }

  // A directed edge; out-edges of a node keep the order in which they were added.
  void AddEdge(NodeIndex source, NodeIndex target, double cost);
  // Both directions at the same cost.
  void AddUndirectedEdge(NodeIndex a, NodeIndex b, double cost) {
    AddEdge(a, b, cost);
    AddEdge(b, a, cost);
  }

  // All edges at once as CSR (offsets: num_nodes + 1 entries), for producers that emit them in source order;
  // cannot be combined with AddEdge.
  void SetCsrEdges(common::DenseHugeVector<uint64_t> offsets, common::DenseHugeVector<NodeIndex> targets,
                   common::DenseHugeVector<double> costs);

  // Grid form of a floor: cell_node/cell_status must be rows*cols long; footprints are optional.
  void AddGridFloor(GridFloor grid);

  // Validates and produces the graph; the builder is left empty. InvalidArgument naming the entity/edge/node
  // on bad input, ResourceExhausted when counts exceed the index types.
  absl::StatusOr<SceneGraph> Build() &&;

 private:
  std::string name_;
  double default_reach_distance_ = 0.0;
  std::vector<EntitySpec> entities_;
  common::DenseHugeVector<Eigen::Vector3d> position_;
  common::DenseHugeVector<EntityIndex> node_floor_;
  common::DenseHugeVector<EntityIndex> node_room_;
  common::DenseHugeVector<uint64_t> node_external_id_;
  ImportReport import_report_;
  std::vector<NodeIndex> edge_source_;
  common::DenseHugeVector<NodeIndex> edge_target_;
  common::DenseHugeVector<double> edge_cost_;
  bool csr_edges_ = false;
  common::DenseHugeVector<uint64_t> csr_offsets_;
  std::vector<GridFloor> grid_floors_;
};

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SCENE_GRAPH_BUILDER_H_
