#include "llm_client/scene_context_builder.h"

namespace sgplan::llm {

SceneContext SceneContextFromGraph(const scene::SceneGraph& graph, const scene::AttributeHierarchy& hierarchy) {
  SceneContext context;
  context.hierarchy_yaml = hierarchy.yaml;
  for (scene::EntityIndex e : graph.floors()) context.floor_ids.insert(static_cast<int64_t>(graph.entity(e).id));
  for (scene::EntityIndex e : graph.rooms()) {
    const scene::Entity& room = graph.entity(e);
    context.room_ids.insert(static_cast<int64_t>(room.id));
    if (!room.name.empty()) context.room_names[static_cast<int64_t>(room.id)] = room.name;
  }
  for (scene::EntityIndex e : graph.objects()) {
    const scene::Entity& object = graph.entity(e);
    context.object_ids.insert(static_cast<int64_t>(object.id));
    // The parent of an object is its room when the scene says so (it may also hang off a floor).
    if (object.parent != scene::kNoEntity && graph.entity(object.parent).kind == scene::EntityKind::kRoom) {
      context.object_room[static_cast<int64_t>(object.id)] = static_cast<int64_t>(graph.entity(object.parent).id);
    }
  }
  return context;
}

}  // namespace sgplan::llm
