// llm_client: what the LLM client needs to know about a scene — the attribute hierarchy text given to the
// model, and the ids that exist, to reject answers that mention entities the scene does not have.
// Built by the caller (the adapter over core/scene, or tests) — llm_client never reads scene files itself.
#ifndef SGPLAN_LLM_CLIENT_SCENE_CONTEXT_H_
#define SGPLAN_LLM_CLIENT_SCENE_CONTEXT_H_

#include <cstdint>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"

namespace sgplan::llm {

struct SceneContext {
  std::string hierarchy_yaml;
  absl::flat_hash_set<int64_t> floor_ids;
  absl::flat_hash_set<int64_t> room_ids;
  absl::flat_hash_set<int64_t> object_ids;
  absl::flat_hash_map<int64_t, int64_t> object_room;     // object id -> room id, where known
  absl::flat_hash_map<int64_t, std::string> room_names;  // room id -> category ("bathroom"), where known
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_SCENE_CONTEXT_H_
