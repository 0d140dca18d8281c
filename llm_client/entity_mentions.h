// llm_client: the unique-id entity mentions in text — μ_regex of the paper's translation step (b), the
// id check of grounded missions and formulas, and the answer-cleaning helpers shared by translation and
// guidance.
#ifndef SGPLAN_LLM_CLIENT_ENTITY_MENTIONS_H_
#define SGPLAN_LLM_CLIENT_ENTITY_MENTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "llm_client/scene_context.h"

namespace sgplan::llm {

struct EntityMention {
  enum class Kind { kFloor, kRoom, kObject };
  Kind kind = Kind::kRoom;
  int64_t id = 0;
  std::string text;  // "room_10"
  friend bool operator==(const EntityMention&, const EntityMention&) = default;
};

// Every distinct room_<id>/object_<id>/floor_<id> in order of first appearance.
std::vector<EntityMention> ExtractEntityMentions(absl::string_view text);

// "[object_21, room_10]" — the μ_regex list as the translation prompt shows it.
std::string FormatEntityList(const std::vector<EntityMention>& mentions);

// The mentions the scene does not have, as "room_99, object_7" (empty when all exist).
std::string UnknownEntities(const std::vector<EntityMention>& mentions, const SceneContext& scene);

// The answer without Markdown code fences and surrounding whitespace.
std::string StripCodeFences(absl::string_view answer);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_ENTITY_MENTIONS_H_
