// ScenePlanner: GetSceneMap, a loaded scene as a map for drawing (core/scene/scene_map.h) in the proto's terms.
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/scene/scene_map.h"
#include "server/scene_planner_service.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// The request's bounds (0 = the defaults), checked by core; its error names the request's field.
absl::StatusOr<scene::SceneMapOptions> MapOptionsOf(const v1::GetSceneMapRequest& request) {
  scene::SceneMapOptions options;
  if (request.max_raster_cells() != 0) options.max_raster_cells = request.max_raster_cells();
  if (request.max_outline_points() != 0) options.max_outline_points = request.max_outline_points();
  const absl::Status checked = scene::CheckSceneMapOptions(options);
  if (!checked.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("GetSceneMapRequest.", checked.message(), " (0 = the default)"));
  }
  return options;
}

void SetPoint(const Eigen::Vector2d& p, v1::MapPoint* out) {
  out->set_x(p.x());
  out->set_y(p.y());
}

uint64_t IdOf(const scene::SceneGraph& graph, scene::EntityIndex e) {
  return e == scene::kNoEntity ? 0 : graph.entity(e).id;
}

void FillRaster(const scene::FreeSpaceRaster& raster, v1::FreeSpaceRaster* out) {
  out->set_width(raster.width);
  out->set_height(raster.height);
  out->set_origin_x(raster.origin.x());
  out->set_origin_y(raster.origin.y());
  out->set_cell_size(raster.cell_size);
  out->set_cells(std::string(raster.cells.begin(), raster.cells.end()));
}

void FillFloor(const scene::SceneGraph& graph, const scene::FloorMap& floor, v1::FloorMap* out) {
  out->set_floor_id(IdOf(graph, floor.floor));
  out->set_name(graph.entity(floor.floor).name);
  out->mutable_bounds()->set_min_x(floor.min.x());
  out->mutable_bounds()->set_min_y(floor.min.y());
  out->mutable_bounds()->set_max_x(floor.max.x());
  out->mutable_bounds()->set_max_y(floor.max.y());
  out->set_z(floor.z);
  out->set_num_nodes(floor.num_nodes);
  for (const scene::RoomOutline& room : floor.rooms) {
    v1::RoomMap* r = out->add_rooms();
    r->set_room_id(IdOf(graph, room.room));
    r->set_name(graph.entity(room.room).name);
    for (const Eigen::Vector2d& p : room.outline) SetPoint(p, r->add_outline());
    SetPoint(room.label_anchor, r->mutable_label_anchor());
    r->set_num_nodes(room.num_nodes);
  }
  for (const scene::ObjectMark& object : floor.objects) {
    v1::ObjectMap* o = out->add_objects();
    o->set_object_id(IdOf(graph, object.object));
    o->set_name(graph.entity(object.object).name);
    SetPoint(object.position, o->mutable_position());
    o->set_room_id(IdOf(graph, object.room));
  }
  FillRaster(floor.free_space, out->mutable_free_space());
}

}  // namespace

grpc::ServerUnaryReactor* ScenePlannerService::GetSceneMap(grpc::CallbackServerContext* context,
                                                           const v1::GetSceneMapRequest* request,
                                                           v1::SceneMap* response) {
  // Work proportional to the scene's nodes: on a worker, as imports and renders are.
  return Offload(context, "GetSceneMap", [this, request, response](const CallCancellation& call) -> absl::Status {
    if (request->scene_id().empty()) return absl::InvalidArgumentError("GetSceneMapRequest.scene_id is required");
    SGPLAN_RETURN_IF_ERROR(CheckRequestId(request->scene_id(), "GetSceneMapRequest.scene_id"));
    SGPLAN_ASSIGN_OR_RETURN(const scene::SceneMapOptions options, MapOptionsOf(*request));
    SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const SceneEntry> entry,
                            FindScene(request->scene_id(), &call.interrupt()));
    SGPLAN_ASSIGN_OR_RETURN(const scene::SceneMap map, scene::BuildSceneMap(*entry->graph, options, &call.interrupt()));
    response->set_scene_id(entry->scene_id);
    response->set_version(entry->version);
    for (const scene::FloorMap& floor : map.floors) FillFloor(*entry->graph, floor, response->add_floors());
    return absl::OkStatus();
  });
}

}  // namespace sgplan::server
