#include "server/request_limits.h"

#include <optional>
#include <string>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/limit_status.h"
#include "core/common/status_macros.h"

namespace sgplan::server {
namespace {

absl::Status Over(absl::string_view field, uint64_t count, absl::string_view what, uint64_t limit,
                  absl::string_view flag) {
  return absl::ResourceExhaustedError(
      absl::StrCat(field, " has ", count, " ", what, ", over the server's limit of ", limit, " (", flag, ")"));
}

// Core's limit names -> the flags that set them.
const char* FlagOfLimit(absl::string_view limit) {
  static constexpr std::pair<const char*, const char*> kFlags[] = {
      {"scene_nodes", "--max-scene-nodes"},       {"scene_edges", "--max-scene-edges"},
      {"scene_entities", "--max-scene-entities"}, {"grid_cells", "--max-grid-cells"},
      {"yaml_bytes", "--max-yaml-bytes"},         {"yaml_nodes", "--max-yaml-nodes"},
      {"yaml_aliases", "--max-yaml-aliases"},     {"file_bytes", "--max-scene-file-bytes"},
  };
  for (const auto& [name, flag] : kFlags) {
    if (limit == name) return flag;
  }
  return nullptr;
}

}  // namespace

scene::SceneSizeLimits SceneSizeLimitsOf(const ServerConfig& config) {
  scene::SceneSizeLimits limits;
  limits.max_nodes = config.max_scene_nodes;
  limits.max_edges = config.max_scene_edges;
  limits.max_entities = config.max_scene_entities;
  limits.max_grid_cells = config.max_grid_cells;
  return limits;
}

common::YamlLimits YamlLimitsOf(const ServerConfig& config) {
  common::YamlLimits limits;
  limits.max_bytes = config.max_yaml_bytes;
  limits.max_nodes = config.max_yaml_nodes;
  limits.max_aliases = config.max_yaml_aliases;
  return limits;
}

common::FileAccess SceneFileAccessOf(const ServerConfig& config) {
  common::FileAccess access;
  access.confined = true;
  access.roots = config.data_roots;
  access.max_file_bytes = config.max_scene_file_bytes;
  return access;
}

absl::Status NameLimit(const absl::Status& status, absl::string_view field) {
  const std::optional<std::string> limit = common::ExceededLimit(status);
  if (!limit) return status;
  const char* flag = FlagOfLimit(*limit);
  const bool named = absl::StartsWith(status.message(), field);  // the field was the parser's source name
  return absl::ResourceExhaustedError(absl::StrCat(named ? "" : absl::StrCat(field, ": "), status.message(),
                                                   flag != nullptr ? absl::StrCat(" (", flag, ")") : ""));
}

absl::Status CheckSceneLimits(const ServerConfig& config, const scene::SceneGraph& graph, absl::string_view field) {
  if (graph.num_nodes() > config.max_scene_nodes) {
    return Over(field, graph.num_nodes(), "nodes", config.max_scene_nodes, "--max-scene-nodes");
  }
  if (graph.num_edges() > config.max_scene_edges) {
    return Over(field, graph.num_edges(), "directed edges", config.max_scene_edges, "--max-scene-edges");
  }
  if (graph.num_entities() > config.max_scene_entities) {
    return Over(field, graph.num_entities(), "entities", config.max_scene_entities, "--max-scene-entities");
  }
  return absl::OkStatus();
}

SceneRegistry::Loader WithSceneLimits(const ServerConfig& config, SceneRegistry::Loader loader,
                                      absl::string_view field) {
  return [&config, loader = std::move(loader), field = std::string(field)]() -> absl::StatusOr<scene::SceneGraph> {
    absl::StatusOr<scene::SceneGraph> graph = loader();
    if (!graph.ok()) return NameLimit(graph.status(), field);
    SGPLAN_RETURN_IF_ERROR(CheckSceneLimits(config, *graph, field));
    return graph;
  };
}

absl::Status CheckFormulaLimit(const ServerConfig& config, size_t formula_bytes, absl::string_view field) {
  if (formula_bytes <= config.max_formula_bytes) return absl::OkStatus();
  return Over(field, formula_bytes, "bytes", config.max_formula_bytes, "--max-formula-bytes");
}

absl::Status CheckAutomatonLimit(const ServerConfig& config, uint32_t automaton_states, absl::string_view field) {
  if (automaton_states <= config.max_automaton_states) return absl::OkStatus();
  return Over(field, automaton_states, "automaton states", config.max_automaton_states, "--max-automaton-states");
}

}  // namespace sgplan::server
