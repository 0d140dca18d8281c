// Labeling l(s) of paper §II for one mission's ordered propositions: enter(room_<id>) on the room's nodes,
// enter(floor_<id>) on the floor's nodes, reach(object_<id>) near the object. Proposition i is bit i of a
// uint64_t mask (<= 64 propositions). Only the distinct masks that occur get label ids — never 2^|AP| tables.
//
// reach(object) with distance d: on grid scenes, a node whose square window of half-size max(1, floor(d / res))
// cells (per axis) contains a footprint cell of the object (on its floor; prefix sums, no per-cell window
// loops); objects without a footprint but with a 3-D box (size > 0 on every axis, as scene graphs from robots
// give them) hold at their member nodes and at the nodes within 3-D distance d of the box; other objects
// use nodes within planar distance d of one of the object's member nodes, or of its centre when it has none,
// on the object's floor.
#ifndef SGPLAN_CORE_SCENE_LABELING_H_
#define SGPLAN_CORE_SCENE_LABELING_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

enum class PropositionKind : uint8_t { kEnterRoom, kReachObject, kEnterFloor };

struct Proposition {
  PropositionKind kind = PropositionKind::kEnterRoom;
  uint64_t entity_id = 0;
  // reach only: metres; nullopt (or a negative value, as the reference's -1) = the scene's default.
  std::optional<double> reach_distance;
};

// "enter(room_12)", "reach(object_7)", "enter(floor_3)" (whitespace tolerated); InvalidArgument naming the text.
absl::StatusOr<Proposition> ParseProposition(absl::string_view text);
std::string FormatProposition(const Proposition& proposition);

struct Labeling {
  std::vector<uint32_t> node_label;  // per node: its label id
  std::vector<uint64_t> label_mask;  // per label id: the mask (bit i = proposition i holds)
  // Per proposition: the nodes where it holds, sorted.
  std::vector<std::vector<NodeIndex>> proposition_nodes;
  // Per label id: its nodes, sorted (CSR).
  std::vector<uint32_t> label_node_offsets;
  std::vector<NodeIndex> label_nodes;

  size_t num_labels() const { return label_mask.size(); }
  uint64_t MaskOf(NodeIndex n) const { return label_mask[node_label[n]]; }
  std::span<const NodeIndex> NodesWithLabel(uint32_t label) const {
    return {label_nodes.data() + label_node_offsets[label], label_nodes.data() + label_node_offsets[label + 1]};
  }
};

// What reach(object) means for an object a scene update removed (SceneGraph::WasRemoved): an error, as for any
// unknown id (a mission compiled now), or a proposition that holds nowhere (a mission compiled before the removal
// and carried to the new version: it stays, and plans needing the object are infeasible).
enum class RemovedObjects : uint8_t { kError, kHoldNowhere };

// NotFound naming the proposition for an unknown id (or an id of the wrong kind); InvalidArgument for more
// than 64 propositions.
absl::StatusOr<Labeling> ComputeLabeling(const SceneGraph& graph, std::span<const Proposition> propositions,
                                         RemovedObjects removed = RemovedObjects::kError);
// Convenience: parses the strings first.
absl::StatusOr<Labeling> ComputeLabeling(const SceneGraph& graph, std::span<const std::string> propositions,
                                         RemovedObjects removed = RemovedObjects::kError);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_LABELING_H_
