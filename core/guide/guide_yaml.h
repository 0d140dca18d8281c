// core/guide: import and export of guide tables in the reference `llm_heuristic.yaml` format:
//   <room id>:
//     <automaton state>:
//     - move(2, 9)
//     - reach(9, 14)
// An empty guide is `[]`; a guide without an answer is an empty value (`null`).
#ifndef SGPLAN_CORE_GUIDE_GUIDE_YAML_H_
#define SGPLAN_CORE_GUIDE_GUIDE_YAML_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/bounded_yaml.h"
#include "core/common/interrupt.h"
#include "core/guide/guide_table.h"

namespace sgplan::guide {

// What a parse of untrusted text may cost: its size and the nodes it expands to (bounded_yaml.h), and the
// caller's stop condition (null: none), polled through the parse and the walk of the tree.
struct GuideYamlOptions {
  common::YamlLimits limits;
  const common::Interrupt* interrupt = nullptr;
};

// `source` names the input in error messages (a file path or "<request>").
absl::StatusOr<GuideTable> ParseGuideTableYaml(absl::string_view yaml_text, absl::string_view source,
                                               const GuideYamlOptions& options = {});
absl::StatusOr<GuideTable> ReadGuideTableFile(const std::string& path);

std::string GuideTableToYaml(const GuideTable& table);
absl::Status WriteGuideTableFile(const GuideTable& table, const std::string& path);

}  // namespace sgplan::guide

#endif  // SGPLAN_CORE_GUIDE_GUIDE_YAML_H_
