// Loading untrusted YAML without letting anchors and aliases amplify it. yaml-cpp keeps an alias as a shared
// reference, so parsing is linear, but every walk of the tree visits an aliased subtree once per alias: nested
// aliases turn kilobytes into billions of visits. A streaming pass over the parser's events counts the nodes a
// walk would visit (aliases expanded) and refuses the document at a limit before anything is built from it;
// it also refuses an alias inside the node it names (a cycle). Both passes read the text through a buffer that
// polls the caller's Interrupt, so a parse stops within microseconds of a cancel or deadline.
#ifndef SGPLAN_CORE_COMMON_BOUNDED_YAML_H_
#define SGPLAN_CORE_COMMON_BOUNDED_YAML_H_

#include <cstdint>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/interrupt.h"
#include "yaml-cpp/yaml.h"

namespace sgplan::common {

struct YamlLimits {
  uint64_t max_bytes = 16ull << 20;  // text size
  uint64_t max_nodes = 2'000'000;    // scalars, nulls and collections, every alias expanded
  uint64_t max_aliases = 100'000;    // alias uses
};

// InvalidArgument naming the field when a limit is zero.
absl::Status ValidateYamlLimits(const YamlLimits& limits);

// What the counting pass saw.
struct YamlCounts {
  uint64_t nodes = 0;  // aliases expanded
  uint64_t aliases = 0;
};

// The first document of `text`. Errors name `source` and the line: INVALID_ARGUMENT for bad YAML or a cyclic
// alias, RESOURCE_EXHAUSTED (LimitExceededError "yaml_bytes", "yaml_nodes", "yaml_aliases") over a limit,
// CANCELLED / DEADLINE_EXCEEDED when `interrupt` (may be null) fires.
absl::StatusOr<YAML::Node> LoadBoundedYaml(absl::string_view text, absl::string_view source, const YamlLimits& limits,
                                           const Interrupt* interrupt, YamlCounts* counts = nullptr);

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_BOUNDED_YAML_H_
