#include "server/scene_changes.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/status_macros.h"
#include "server/mission_walks.h"

namespace sgplan::server {
namespace {

namespace v1 = sgplan::v1;

absl::Status CheckFinite(double value, const std::string& field) {
  if (std::isfinite(value)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, " is not a finite number"));
}

absl::StatusOr<scene::FloorRegion> RegionOf(const scene::SceneGraph& graph, const v1::Region& region,
                                            const std::string& field) {
  scene::FloorRegion out;
  const std::optional<scene::EntityIndex> floor = graph.FindEntity(scene::EntityKind::kFloor, region.floor_id());
  if (!floor) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".floor_id: ", region.floor_id(), " is not a floor"));
  }
  out.floor = *floor;
  if (region.has_disk()) {
    const v1::Disk& d = region.disk();
    for (auto [value, name] : {std::pair{d.x(), "x"}, std::pair{d.y(), "y"}, std::pair{d.radius(), "radius"}}) {
      SGPLAN_RETURN_IF_ERROR(CheckFinite(value, absl::StrCat(field, ".disk.", name)));
    }
    if (d.radius() <= 0) return absl::InvalidArgumentError(absl::StrCat(field, ".disk.radius must be > 0"));
    out.centre = {d.x(), d.y()};
    out.radius = d.radius();
  } else if (region.has_box()) {
    const v1::Box& b = region.box();
    for (double v : {b.min_x(), b.min_y(), b.max_x(), b.max_y()}) {
      SGPLAN_RETURN_IF_ERROR(CheckFinite(v, absl::StrCat(field, ".box")));
    }
    if (b.min_x() > b.max_x() || b.min_y() > b.max_y()) {
      return absl::InvalidArgumentError(absl::StrCat(field, ".box: min_x/min_y must not exceed max_x/max_y"));
    }
    out.is_disk = false;
    out.min = {b.min_x(), b.min_y()};
    out.max = {b.max_x(), b.max_y()};
  } else {
    return absl::InvalidArgumentError(absl::StrCat(field, " has neither a disk nor a box"));
  }
  return out;
}

// A region's nodes; INVALID_ARGUMENT when it holds none (off the map, or on another floor's part of it).
absl::StatusOr<std::vector<scene::NodeIndex>> RegionNodes(const scene::SceneGraph& graph, const v1::Region& region,
                                                          const std::string& field) {
  SGPLAN_ASSIGN_OR_RETURN(const scene::FloorRegion resolved, RegionOf(graph, region, field));
  std::vector<scene::NodeIndex> nodes = scene::NodesInRegion(graph, resolved);
  if (nodes.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " holds no node of floor ", region.floor_id(), " (off the map?)"));
  }
  return nodes;
}

absl::StatusOr<std::vector<scene::NodeIndex>> NodeSetNodes(const scene::SceneGraph& graph, const v1::NodeSet& set,
                                                           const std::string& field) {
  SGPLAN_ASSIGN_OR_RETURN(std::vector<scene::NodeIndex> nodes,
                          CheckedNodes(set.nodes(), graph, absl::StrCat(field, ".nodes"), /*allow_empty=*/true));
  if (set.has_region()) {
    SGPLAN_ASSIGN_OR_RETURN(std::vector<scene::NodeIndex> inside,
                            RegionNodes(graph, set.region(), absl::StrCat(field, ".region")));
    nodes.insert(nodes.end(), inside.begin(), inside.end());
  }
  if (nodes.empty()) return absl::InvalidArgumentError(absl::StrCat(field, " names no node and no region"));
  return nodes;
}

absl::StatusOr<scene::EntityIndex> RoomOf(const scene::SceneGraph& graph, uint64_t id, const std::string& field) {
  const std::optional<scene::EntityIndex> room = graph.FindEntity(scene::EntityKind::kRoom, id);
  if (!room) return absl::InvalidArgumentError(absl::StrCat(field, ": ", id, " is not a room"));
  return *room;
}

absl::Status AddPassage(const scene::SceneGraph& graph, const v1::Passage& passage, bool closed,
                        const std::string& field, scene::SceneEdits& edits) {
  SGPLAN_ASSIGN_OR_RETURN(const scene::EntityIndex a, RoomOf(graph, passage.room_a(), absl::StrCat(field, ".room_a")));
  SGPLAN_ASSIGN_OR_RETURN(const scene::EntityIndex b, RoomOf(graph, passage.room_b(), absl::StrCat(field, ".room_b")));
  if (a == b) return absl::InvalidArgumentError(absl::StrCat(field, ": room_a and room_b are the same room"));
  if (!scene::RoomsShareAnEdge(graph, a, b)) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": rooms ", passage.room_a(), " and ", passage.room_b(),
                                                   " share no edge in the scene as loaded"));
  }
  edits.SetPassageClosed(a, b, closed);
  return absl::OkStatus();
}

absl::Status AddCostScale(const scene::SceneGraph& graph, const v1::CostScale& scale, const std::string& field,
                          scene::SceneEdits& edits) {
  const double f = scale.factor();
  if (!(f >= 1 && f <= kMaxCostFactor)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s.factor is %g; it must be within [1, %g] (1 restores the loaded costs)", field, f, kMaxCostFactor));
  }
  if (!scale.has_region()) return absl::InvalidArgumentError(absl::StrCat(field, ".region is missing"));
  SGPLAN_ASSIGN_OR_RETURN(const std::vector<scene::NodeIndex> nodes,
                          RegionNodes(graph, scale.region(), absl::StrCat(field, ".region")));
  edits.SetCostFactor(nodes, f);
  return absl::OkStatus();
}

absl::Status AddChange(const scene::SceneGraph& graph, const v1::SceneChange& change, const std::string& field,
                       scene::SceneEdits& edits) {
  switch (change.change_case()) {
    case v1::SceneChange::kBlock:
    case v1::SceneChange::kUnblock: {
      const bool block = change.has_block();
      const std::string name = absl::StrCat(field, block ? ".block" : ".unblock");
      SGPLAN_ASSIGN_OR_RETURN(const std::vector<scene::NodeIndex> nodes,
                              NodeSetNodes(graph, block ? change.block() : change.unblock(), name));
      edits.Block(nodes, block);
      return absl::OkStatus();
    }
    case v1::SceneChange::kClosePassage:
      return AddPassage(graph, change.close_passage(), true, absl::StrCat(field, ".close_passage"), edits);
    case v1::SceneChange::kOpenPassage:
      return AddPassage(graph, change.open_passage(), false, absl::StrCat(field, ".open_passage"), edits);
    case v1::SceneChange::kScaleCosts:
      return AddCostScale(graph, change.scale_costs(), absl::StrCat(field, ".scale_costs"), edits);
    case v1::SceneChange::CHANGE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError(absl::StrCat(field, " sets no change"));
}

}  // namespace

absl::Status AddSceneChanges(const scene::SceneGraph& loaded,
                             const google::protobuf::RepeatedPtrField<v1::SceneChange>& changes,
                             scene::SceneEdits& edits) {
  if (changes.empty()) return absl::InvalidArgumentError("changes is empty");
  if (changes.size() > kMaxSceneChanges) {
    return absl::InvalidArgumentError(
        absl::StrCat("changes has ", changes.size(), " entries, over ", kMaxSceneChanges));
  }
  scene::SceneEdits updated = edits;
  for (int i = 0; i < changes.size(); ++i) {
    SGPLAN_RETURN_IF_ERROR(AddChange(loaded, changes[i], absl::StrCat("changes[", i, "]"), updated));
  }
  edits = std::move(updated);
  return absl::OkStatus();
}

}  // namespace sgplan::server
