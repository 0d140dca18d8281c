#include "server/scene_changes.h"

#include <cmath>
#include <optional>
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

// The object `id` as the edits so far have it (moved or added, present), else as loaded; nullopt when the
// version has no such object.
std::optional<scene::ObjectEdit> CurrentObject(const scene::SceneGraph& graph, const scene::SceneEdits& edits,
                                               uint64_t id) {
  if (const scene::ObjectEdit* edited = edits.FindObject(id)) {
    if (!edited->present) return std::nullopt;
    return *edited;
  }
  const std::optional<scene::EntityIndex> loaded = graph.FindEntity(scene::EntityKind::kObject, id);
  if (!loaded) return std::nullopt;
  return scene::ObjectEdit{*loaded, true, graph.entity(*loaded)};
}

absl::Status NoSuchObject(uint64_t id, const std::string& field) {
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": ", id, " is not an object of the scene (or an earlier update removed it)"));
}

// A position in metres on the map: finite, and within 1 m of the x-y extent of the nodes of the floor nearest
// its height. Sets `room` to the room of the nearest node (its floor where that node is in no room).
absl::Status PlaceOnMap(const scene::SceneGraph& graph, const v1::Point& position, const std::string& field,
                        Eigen::Vector3d& centre, scene::EntityIndex& room) {
  for (auto [value, name] :
       {std::pair{position.x(), "x"}, std::pair{position.y(), "y"}, std::pair{position.z(), "z"}}) {
    SGPLAN_RETURN_IF_ERROR(CheckFinite(value, absl::StrCat(field, ".", name)));
  }
  centre = {position.x(), position.y(), position.z()};
  const std::optional<scene::NodeIndex> nearest = graph.NearestNode(centre);
  if (!nearest) return absl::InvalidArgumentError(absl::StrCat(field, ": the scene has no node"));
  const scene::EntityIndex floor = graph.node_floor(*nearest);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (scene::NodeIndex n : graph.members(floor)) {
    lo = lo.cwiseMin(graph.position(n).head<2>());
    hi = hi.cwiseMax(graph.position(n).head<2>());
  }
  constexpr double kMarginM = 1.0;
  if ((centre.head<2>().array() < lo.array() - kMarginM).any() ||
      (centre.head<2>().array() > hi.array() + kMarginM).any()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s (%g, %g) is off the map: floor %d's nodes span x [%g, %g], y [%g, %g]", field, centre.x(),
                        centre.y(), graph.entity(floor).id, lo.x(), hi.x(), lo.y(), hi.y()));
  }
  room = graph.node_room(*nearest) != scene::kNoEntity ? graph.node_room(*nearest) : floor;
  return absl::OkStatus();
}

absl::Status AddObjectMove(const scene::SceneGraph& graph, const v1::ObjectMove& move, const std::string& field,
                           scene::SceneEdits& edits) {
  std::optional<scene::ObjectEdit> object = CurrentObject(graph, edits, move.object_id());
  if (!object) return NoSuchObject(move.object_id(), absl::StrCat(field, ".object_id"));
  if (!move.has_position()) return absl::InvalidArgumentError(absl::StrCat(field, ".position is missing"));
  SGPLAN_RETURN_IF_ERROR(PlaceOnMap(graph, move.position(), absl::StrCat(field, ".position"), object->entity.centre,
                                    object->entity.parent));
  edits.SetObject(move.object_id(), *std::move(object));
  return absl::OkStatus();
}

absl::Status CheckNewObjectText(const v1::NewObject& added, const std::string& field) {
  if (added.name().empty() || added.name().size() > kMaxObjectTextBytes) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".name must have 1 to ", kMaxObjectTextBytes, " bytes"));
  }
  if (added.affordances_size() > kMaxObjectAffordances) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".affordances has ", added.affordances_size(), " entries, over ", kMaxObjectAffordances));
  }
  for (int i = 0; i < added.affordances_size(); ++i) {
    if (added.affordances(i).empty() || added.affordances(i).size() > kMaxObjectTextBytes) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".affordances[", i, "] must have 1 to ", kMaxObjectTextBytes, " bytes"));
    }
  }
  return absl::OkStatus();
}

// The new object's entity index: a removed loaded object's id comes back at its old index.
absl::StatusOr<scene::EntityIndex> NewObjectIndex(const scene::SceneGraph& graph, const scene::SceneEdits& edits,
                                                  uint64_t id, const std::string& field) {
  if (id == 0) return absl::InvalidArgumentError(absl::StrCat(field, " must not be 0"));
  const scene::ObjectEdit* edited = edits.FindObject(id);
  if (CurrentObject(graph, edits, id) || (edited == nullptr && graph.FindEntity(id))) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", id, " is already an entity of the scene"));
  }
  if (edited == nullptr && edits.AddedObjects().size() >= kMaxAddedObjects) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": the scene already has ", kMaxAddedObjects, " added objects, the most it may have"));
  }
  return edited != nullptr ? edited->loaded_index : scene::kNoEntity;
}

absl::Status AddNewObject(const scene::SceneGraph& graph, const v1::NewObject& added, const std::string& field,
                          scene::SceneEdits& edits) {
  SGPLAN_ASSIGN_OR_RETURN(const scene::EntityIndex index,
                          NewObjectIndex(graph, edits, added.object_id(), absl::StrCat(field, ".object_id")));
  SGPLAN_RETURN_IF_ERROR(CheckNewObjectText(added, field));
  scene::ObjectEdit object{index, true, {}};
  scene::Entity& e = object.entity;
  e.id = added.object_id();
  e.kind = scene::EntityKind::kObject;
  e.kind_name = "object";
  e.name = added.name();
  e.affordances.assign(added.affordances().begin(), added.affordances().end());
  if (!added.has_position()) return absl::InvalidArgumentError(absl::StrCat(field, ".position is missing"));
  SGPLAN_RETURN_IF_ERROR(PlaceOnMap(graph, added.position(), absl::StrCat(field, ".position"), e.centre, e.parent));
  const v1::Point& size = added.size();
  for (auto [value, name] : {std::pair{size.x(), "x"}, std::pair{size.y(), "y"}, std::pair{size.z(), "z"}}) {
    SGPLAN_RETURN_IF_ERROR(CheckFinite(value, absl::StrCat(field, ".size.", name)));
    if (value < 0 || value > kMaxObjectSizeM) {
      return absl::InvalidArgumentError(
          absl::StrFormat("%s.size.%s is %g; it must be within [0, %g] m", field, name, value, kMaxObjectSizeM));
    }
  }
  e.size = {size.x(), size.y(), size.z()};
  if (added.room_id() != 0) {
    SGPLAN_ASSIGN_OR_RETURN(e.parent, RoomOf(graph, added.room_id(), absl::StrCat(field, ".room_id")));
  }
  edits.SetObject(e.id, std::move(object));
  return absl::OkStatus();
}

absl::Status AddObjectRemoval(const scene::SceneGraph& graph, uint64_t id, const std::string& field,
                              scene::SceneEdits& edits) {
  std::optional<scene::ObjectEdit> object = CurrentObject(graph, edits, id);
  if (!object) return NoSuchObject(id, field);
  object->present = false;
  edits.SetObject(id, *std::move(object));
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
    case v1::SceneChange::kMoveObject:
      return AddObjectMove(graph, change.move_object(), absl::StrCat(field, ".move_object"), edits);
    case v1::SceneChange::kAddObject:
      return AddNewObject(graph, change.add_object(), absl::StrCat(field, ".add_object"), edits);
    case v1::SceneChange::kRemoveObject:
      return AddObjectRemoval(graph, change.remove_object(), absl::StrCat(field, ".remove_object"), edits);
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
