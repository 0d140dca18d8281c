// core/guide: import and export of guide tables in the reference `llm_heuristic.yaml` format:
//   <room id>:
//     <automaton state>:
//     - move(2, 9)
//     - reach(9, 14)
// An empty guide is `[]`; a guide without an answer is an empty value (`null`).
#pragma once

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/guide/guide_table.h"

namespace sgplan::guide {

// `source` names the input in error messages (a file path or "<request>").
absl::StatusOr<GuideTable> ParseGuideTableYaml(absl::string_view yaml_text, absl::string_view source);
absl::StatusOr<GuideTable> ReadGuideTableFile(const std::string& path);

std::string GuideTableToYaml(const GuideTable& table);
absl::Status WriteGuideTableFile(const GuideTable& table, const std::string& path);

}  // namespace sgplan::guide
