#include "llm_client/entity_mentions.h"

#include <regex>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace sgplan::llm {

std::vector<EntityMention> ExtractEntityMentions(absl::string_view text) {
  static const std::regex kMention(R"(\b(floor|room|object)_(\d+)\b)");
  std::vector<EntityMention> mentions;
  absl::flat_hash_set<std::string> seen;
  std::string subject(text);
  for (auto it = std::sregex_iterator(subject.begin(), subject.end(), kMention); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    EntityMention mention;
    const std::string kind = m[1].str();
    mention.kind = kind == "floor"  ? EntityMention::Kind::kFloor
                   : kind == "room" ? EntityMention::Kind::kRoom
                                    : EntityMention::Kind::kObject;
    if (!absl::SimpleAtoi(m[2].str(), &mention.id)) continue;
    mention.text = m[0].str();
    if (seen.insert(mention.text).second) mentions.push_back(std::move(mention));
  }
  return mentions;
}

std::string FormatEntityList(const std::vector<EntityMention>& mentions) {
  return absl::StrCat(
      "[", absl::StrJoin(mentions, ", ", [](std::string* out, const EntityMention& m) { out->append(m.text); }), "]");
}

std::string UnknownEntities(const std::vector<EntityMention>& mentions, const SceneContext& scene) {
  std::vector<std::string> unknown;
  for (const EntityMention& m : mentions) {
    const auto& ids = m.kind == EntityMention::Kind::kFloor  ? scene.floor_ids
                      : m.kind == EntityMention::Kind::kRoom ? scene.room_ids
                                                             : scene.object_ids;
    if (!ids.contains(m.id)) unknown.push_back(m.text);
  }
  return absl::StrJoin(unknown, ", ");
}

std::string StripCodeFences(absl::string_view answer) {
  std::vector<absl::string_view> kept;
  for (absl::string_view line : absl::StrSplit(answer, '\n')) {
    if (absl::StartsWith(absl::StripLeadingAsciiWhitespace(line), "```")) continue;
    kept.push_back(line);
  }
  return std::string(absl::StripAsciiWhitespace(absl::StrJoin(kept, "\n")));
}

}  // namespace sgplan::llm
