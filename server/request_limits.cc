#include "server/request_limits.h"

#include <string>

#include "absl/strings/str_cat.h"

namespace sgplan::server {
namespace {

absl::Status Over(absl::string_view field, uint64_t count, absl::string_view what, uint64_t limit,
                  absl::string_view flag) {
  return absl::ResourceExhaustedError(
      absl::StrCat(field, " has ", count, " ", what, ", over the server's limit of ", limit, " (", flag, ")"));
}

}  // namespace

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
    if (!graph.ok()) return graph;
    if (absl::Status s = CheckSceneLimits(config, *graph, field); !s.ok()) return s;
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
