#include "llm_client/guidance_parser.h"

#include <regex>
#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"

namespace sgplan::llm {
namespace {

using guide::GuideCall;

struct IdToken {
  std::string kind;  // "room", "object", "floor" or "" (bare number)
  int64_t id = 0;
};

std::vector<IdToken> IdTokens(const std::string& text) {
  static const std::regex kId(R"(\b(?:(room|object|floor)[_ ]?)?(\d+)\b)", std::regex::icase);
  std::vector<IdToken> tokens;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kId); it != std::sregex_iterator(); ++it) {
    IdToken token;
    token.kind = absl::AsciiStrToLower((*it)[1].str());
    if (absl::SimpleAtoi((*it)[2].str(), &token.id)) tokens.push_back(std::move(token));
  }
  return tokens;
}

bool KindFits(const IdToken& token, absl::string_view expected) { return token.kind.empty() || token.kind == expected; }

// The text of the last <plan>…</plan> block (or from the last <plan> to the end), else the whole answer.
std::string PlanRegion(absl::string_view answer) {
  std::string lower = absl::AsciiStrToLower(answer);
  size_t open = lower.rfind("<plan");
  if (open == std::string::npos) return std::string(answer);
  size_t body = lower.find('>', open);
  if (body == std::string::npos) return std::string(answer.substr(open));
  size_t close = lower.find("</plan", body);
  return std::string(answer.substr(body + 1, close == std::string::npos ? std::string::npos : close - body - 1));
}

}  // namespace

ParsedGuidance ParseGuidanceAnswer(absl::string_view answer, const SceneContext& scene) {
  // Element form (self-closing or with content) or call-text form, in the order they appear.
  static const std::regex kCall(
      R"(<\s*(move|reach)\b([^>]*?)(?:/\s*>|>([\s\S]*?)<\s*/\s*(?:move|reach)\s*>)|\b(move|reach)\s*\(([^()]*)\))",
      std::regex::icase);
  ParsedGuidance parsed;
  const std::string region = PlanRegion(answer);
  for (auto it = std::sregex_iterator(region.begin(), region.end(), kCall); it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const bool element = m[1].matched;
    const std::string name = absl::AsciiStrToLower(element ? m[1].str() : m[4].str());
    const std::string args = element ? m[2].str() + " " + m[3].str() : m[5].str();
    std::vector<IdToken> ids = IdTokens(args);
    GuideCall call;
    if (name == "move") {
      if (ids.size() != 2 || !KindFits(ids[0], "room") || !KindFits(ids[1], "room")) {
        parsed.dropped_invalid++;
        continue;
      }
      call = GuideCall::Move(ids[0].id, ids[1].id);
      if (!scene.room_ids.contains(call.first) || !scene.room_ids.contains(call.second)) {
        parsed.dropped_unknown++;
        continue;
      }
    } else {
      if (ids.size() == 1 && ids[0].kind == "object") {
        // reach(object_5): the room is implied when the scene says where the object is.
        auto room = scene.object_room.find(ids[0].id);
        if (room == scene.object_room.end()) {
          parsed.dropped_invalid++;
          continue;
        }
        ids.insert(ids.begin(), IdToken{"room", room->second});
      }
      if (ids.size() != 2 || !KindFits(ids[0], "room") || !KindFits(ids[1], "object")) {
        parsed.dropped_invalid++;
        continue;
      }
      call = GuideCall::Reach(ids[0].id, ids[1].id);
      if (!scene.room_ids.contains(call.first) || !scene.object_ids.contains(call.second)) {
        parsed.dropped_unknown++;
        continue;
      }
    }
    parsed.calls.push_back(call);
  }
  return parsed;
}

}  // namespace sgplan::llm
