// The attribute hierarchy of paper §III (Fig. 2a) as the LLM sees it: compact YAML, floors -> rooms (with
// their connected rooms) -> objects, each with its unique id.
//
//   floors:
//   - {id: 3, name: A, rooms:
//     - {id: 2, name: bathroom, conn: [14], objs: [{id: 27, name: sink}, ...]}
//
// Token estimate: ceil(bytes / 4) (the usual English/BPE ratio; YAML punctuation and digits are about that).
#ifndef SGPLAN_CORE_SCENE_ATTRIBUTE_HIERARCHY_H_
#define SGPLAN_CORE_SCENE_ATTRIBUTE_HIERARCHY_H_

#include <cstddef>
#include <string>

#include "core/scene/scene_graph.h"

namespace sgplan::scene {

struct AttributeHierarchy {
  std::string yaml;
  size_t bytes = 0;
  size_t approx_tokens = 0;
};

AttributeHierarchy BuildAttributeHierarchy(const SceneGraph& graph);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_ATTRIBUTE_HIERARCHY_H_
