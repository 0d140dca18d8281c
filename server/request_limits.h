// Configurable size limits on what a client may make the server build: scene node/edge/entity counts and
// mission formula length and automaton states. Each error is RESOURCE_EXHAUSTED and names the request field
// and the server flag that sets the limit, so an operator knows what to raise.
#ifndef SGPLAN_SERVER_REQUEST_LIMITS_H_
#define SGPLAN_SERVER_REQUEST_LIMITS_H_

#include <cstddef>
#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/common/bounded_yaml.h"
#include "core/common/confined_files.h"
#include "core/scene/grid_import.h"
#include "server/scene_registry.h"
#include "server/server_config.h"

namespace sgplan::server {

absl::Status CheckSceneLimits(const ServerConfig& config, const scene::SceneGraph& graph, absl::string_view field);

// The same limits as core options, for the importers to check before they build: scene sizes, YAML expansion,
// and file access confined to the data roots with the per-file size cap.
scene::SceneSizeLimits SceneSizeLimitsOf(const ServerConfig& config);
common::YamlLimits YamlLimitsOf(const ServerConfig& config);
common::FileAccess SceneFileAccessOf(const ServerConfig& config);

// A core limit refusal (common::LimitExceededError) prefixed with `field` and suffixed with the server flag that
// sets the limit; any other status is returned as is.
absl::Status NameLimit(const absl::Status& status, absl::string_view field);

// `loader` followed by CheckSceneLimits: an oversized scene is refused before the registry keeps it.
SceneRegistry::Loader WithSceneLimits(const ServerConfig& config, SceneRegistry::Loader loader,
                                      absl::string_view field);

// Before compiling (`field` names the formula, e.g. "CompileMissionRequest.formula") ...
absl::Status CheckFormulaLimit(const ServerConfig& config, size_t formula_bytes, absl::string_view field);
// ... and after: the automaton is built over a bounded formula, then refused if too large to keep.
absl::Status CheckAutomatonLimit(const ServerConfig& config, uint32_t automaton_states, absl::string_view field);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_REQUEST_LIMITS_H_
