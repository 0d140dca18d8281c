// Compact YAML of floors -> rooms (with connected rooms) -> objects: one flow-style line per room.
#include "core/scene/attribute_hierarchy.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sgplan::scene {
namespace {

// Plain scalar when YAML allows it in flow context, else single-quoted.
std::string Scalar(const std::string& text) {
  bool plain = !text.empty() && text.front() != ' ' && text.back() != ' ';
  for (char c : text) {
    if (std::string_view(",:[]{}#&*!|>'\"%@`?-").find(c) != std::string_view::npos) plain = false;
  }
  if (plain) return text;
  std::string quoted = "'";
  for (char c : text) {
    quoted += c;
    if (c == '\'') quoted += '\'';
  }
  return quoted + "'";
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
