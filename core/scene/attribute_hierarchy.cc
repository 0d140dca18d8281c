// Compact YAML of floors -> rooms (with connected rooms) -> objects: one flow-style line per room.
#include "core/scene/attribute_hierarchy.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sgplan::scene {
namespace {

// YAML 1.1 words a loader reads as a boolean or null when plain (compared ignoring case).
constexpr std::array<absl::string_view, 9> kYamlWords = {"y", "yes", "n", "no", "true", "false", "on", "off", "null"};

// A name that reads back as the same string when written plain: a letter first (no number, '.inf', '~', '-' or
// indicator), then letters, digits, blanks and _ . / ( ) -, no trailing blank, and not one of kYamlWords.
bool PlainIsSafe(absl::string_view text) {
  if (text.empty() || !std::isalpha(static_cast<unsigned char>(text.front())) || text.back() == ' ') return false;
  for (char c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) &&
        absl::string_view(" _./()-").find(c) == absl::string_view::npos) {
      return false;
    }
  }
  for (absl::string_view word : kYamlWords) {
    if (absl::EqualsIgnoreCase(text, word)) return false;
  }
  return true;
}

// The name as a YAML scalar that means the same string to any loader: plain when that is safe (the compact
// form, for the prompt's token count), else double-quoted by yaml-cpp's emitter, which escapes what must be.
std::string Scalar(const std::string& text) {
  if (PlainIsSafe(text)) return text;
  YAML::Emitter out;
  out << YAML::DoubleQuoted << text;
  return out.c_str();
}

// Children of `parent` of one kind, by id.
std::vector<EntityIndex> ChildrenOfKind(const SceneGraph& graph, EntityIndex parent, EntityKind kind) {
  std::vector<EntityIndex> out;
  for (EntityIndex c : graph.children(parent)) {
    if (graph.entity(c).kind == kind) out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [&](EntityIndex a, EntityIndex b) { return graph.entity(a).id < graph.entity(b).id; });
  return out;
}

}  // namespace

AttributeHierarchy BuildAttributeHierarchy(const SceneGraph& graph) {
  std::string out = "floors:\n";
  for (EntityIndex f : graph.floors()) {
    const Entity& floor = graph.entity(f);
    absl::StrAppend(&out, "- id: ", floor.id, "\n");
    if (!floor.name.empty()) absl::StrAppend(&out, "  name: ", Scalar(floor.name), "\n");
    absl::StrAppend(&out, "  rooms:\n");
    for (EntityIndex r : ChildrenOfKind(graph, f, EntityKind::kRoom)) {
      const Entity& room = graph.entity(r);
      std::vector<uint64_t> connected;
      for (EntityIndex c : graph.connected(r)) connected.push_back(graph.entity(c).id);
      std::sort(connected.begin(), connected.end());
      absl::StrAppend(&out, "  - {id: ", room.id, ", name: ", Scalar(room.name), ", conn: [",
                      absl::StrJoin(connected, ", "), "]");
      const std::vector<EntityIndex> objects = ChildrenOfKind(graph, r, EntityKind::kObject);
      if (!objects.empty()) {
        absl::StrAppend(&out, ", objs: [");
        for (size_t k = 0; k < objects.size(); ++k) {
          const Entity& o = graph.entity(objects[k]);
          absl::StrAppend(&out, k ? ", " : "", "{id: ", o.id, ", name: ", Scalar(o.name), "}");
        }
        absl::StrAppend(&out, "]");
      }
      absl::StrAppend(&out, "}\n");
    }
  }
  AttributeHierarchy h;
  h.bytes = out.size();
  h.approx_tokens = (out.size() + 3) / 4;
  h.yaml = std::move(out);
  return h;
}

}  // namespace sgplan::scene
