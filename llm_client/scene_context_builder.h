// llm_client: the SceneContext of a loaded scene graph — the attribute hierarchy text the prompts carry,
// the floor/room/object ids the answers are checked against, each object's room and each room's category.
#ifndef SGPLAN_LLM_CLIENT_SCENE_CONTEXT_BUILDER_H_
#define SGPLAN_LLM_CLIENT_SCENE_CONTEXT_BUILDER_H_

#include "core/scene/attribute_hierarchy.h"
#include "core/scene/scene_graph.h"
#include "llm_client/scene_context.h"

namespace sgplan::llm {

SceneContext SceneContextFromGraph(const scene::SceneGraph& graph, const scene::AttributeHierarchy& hierarchy);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_SCENE_CONTEXT_BUILDER_H_
