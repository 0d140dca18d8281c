#include "core/guide/guide_yaml.h"

#include <fstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "core/common/confined_files.h"
#include "core/common/status_macros.h"
#include "yaml-cpp/yaml.h"

namespace sgplan::guide {
namespace {

std::string Where(absl::string_view source, const YAML::Node& node) {
  return absl::StrCat(source, ":", node.Mark().line + 1);
}

// yaml-cpp throws on conversions; every call below goes through this so no exception leaves the module.
template <typename T>
bool ScalarAs(const YAML::Node& node, T* out) {
  if (!node.IsScalar()) return false;
  return absl::SimpleAtoi(node.Scalar(), out);
}

absl::StatusOr<GuideTable> ParseTree(const YAML::Node& root, absl::string_view source,
                                     const common::Interrupt* interrupt) {
  GuideTable table;
  uint32_t poll_counter = 0;
  size_t calls_read = 0;
  if (!root || root.IsNull()) return table;
  if (!root.IsMap()) {
    return absl::InvalidArgumentError(absl::StrCat(Where(source, root), ": expected a map of room id -> states"));
  }
  for (const auto& room_entry : root) {
    int64_t room = 0;
    if (!ScalarAs(room_entry.first, &room)) {
      return absl::InvalidArgumentError(absl::StrCat(Where(source, room_entry.first), ": room key '",
                                                     room_entry.first.Scalar(), "' is not an integer id"));
    }
    const YAML::Node& states = room_entry.second;
    if (states.IsNull()) continue;
    if (!states.IsMap()) {
      return absl::InvalidArgumentError(
          absl::StrCat(Where(source, states), ": room ", room, ": expected a map of automaton state -> calls"));
    }
    for (const auto& state_entry : states) {
      if (interrupt != nullptr && interrupt->Poll(poll_counter)) {
        return interrupt->ToStatus(absl::StrCat(calls_read, " guide calls"), "guide import");
      }
      int32_t state = 0;
      if (!ScalarAs(state_entry.first, &state)) {
        return absl::InvalidArgumentError(absl::StrCat(Where(source, state_entry.first), ": room ", room,
                                                       ": state key '", state_entry.first.Scalar(),
                                                       "' is not an integer"));
      }
      const YAML::Node& calls = state_entry.second;
      Guide guide;
      if (calls.IsNull()) {
        guide.answered = false;
      } else if (!calls.IsSequence()) {
        return absl::InvalidArgumentError(
            absl::StrCat(Where(source, calls), ": room ", room, " state ", state, ": expected a list of calls"));
      } else {
        for (const auto& call_node : calls) {
          if (interrupt != nullptr && interrupt->Poll(poll_counter)) {
            return interrupt->ToStatus(absl::StrCat(calls_read, " guide calls"), "guide import");
          }
          ++calls_read;
          if (!call_node.IsScalar()) {
            return absl::InvalidArgumentError(absl::StrCat(Where(source, call_node), ": room ", room, " state ", state,
                                                           ": a call must be a string like move(2, 9)"));
          }
          absl::StatusOr<GuideCall> call = ParseGuideCall(call_node.Scalar());
          if (!call.ok()) {
            return absl::InvalidArgumentError(absl::StrCat(Where(source, call_node), ": room ", room, " state ", state,
                                                           ": ", call.status().message()));
          }
          guide.calls.push_back(*call);
        }
      }
      if (table.Find(room, state) != nullptr) {
        return absl::InvalidArgumentError(
            absl::StrCat(Where(source, state_entry.first), ": duplicate guide for room ", room, " state ", state));
      }
      table.Set(room, state, std::move(guide));
    }
  }
  return table;
}

}  // namespace

absl::StatusOr<GuideTable> ParseGuideTableYaml(absl::string_view yaml_text, absl::string_view source,
                                               const GuideYamlOptions& options) {
  SGPLAN_ASSIGN_OR_RETURN(YAML::Node root,
                          common::LoadBoundedYaml(yaml_text, source, options.limits, options.interrupt));
  try {
    return ParseTree(root, source, options.interrupt);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(source, ":", e.mark.line + 1, ": invalid YAML: ", e.msg));
  }
}

absl::StatusOr<GuideTable> ReadGuideTableFile(const std::string& path) {
  common::FileAccess access;  // a local tool's file: any path, but a regular file of bounded size
  access.max_file_bytes = GuideYamlOptions().limits.max_bytes;
  SGPLAN_ASSIGN_OR_RETURN(std::string text, common::ReadRegularFile(path, access, "guide table file"));
  return ParseGuideTableYaml(text, path);
}

std::string GuideTableToYaml(const GuideTable& table) {
  // Written by hand to match the reference layout exactly (yaml-cpp's emitter indents sequences differently).
  std::string out;
  bool first_room = true;
  int64_t current_room = 0;
  for (const auto& [key, guide] : table.entries()) {
    if (first_room || key.room != current_room) {
      absl::StrAppend(&out, key.room, ":\n");
      first_room = false;
      current_room = key.room;
    }
    if (!guide.answered) {
      absl::StrAppend(&out, "  ", key.state, ":\n");
    } else if (guide.calls.empty()) {
      absl::StrAppend(&out, "  ", key.state, ": []\n");
    } else {
      absl::StrAppend(&out, "  ", key.state, ":\n");
      for (const GuideCall& call : guide.calls) absl::StrAppend(&out, "  - ", FormatGuideCall(call), "\n");
    }
  }
  return out;
}

absl::Status WriteGuideTableFile(const GuideTable& table, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return absl::PermissionDeniedError(absl::StrCat("guide table file '", path, "' cannot be written"));
  out << GuideTableToYaml(table);
  out.close();
  if (!out) return absl::DataLossError(absl::StrCat("guide table file '", path, "': write failed"));
  return absl::OkStatus();
}

}  // namespace sgplan::guide
