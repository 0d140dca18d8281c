#include "core/plan/planner_config.h"

#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace sgplan::plan {

absl::string_view PlannerConfigName(PlannerConfig config) {
  switch (config) {
    case PlannerConfig::kAll:
      return "ALL";
    case PlannerConfig::kNoLlm:
      return "NO_LLM";
    case PlannerConfig::kAStar:
      return "ASTAR";
    case PlannerConfig::kOcc:
      return "OCC";
    case PlannerConfig::kObj:
      return "OBJ";
    case PlannerConfig::kRoom:
      return "ROOM";
    case PlannerConfig::kFlr:
      return "FLR";
  }
  return "UNKNOWN";
}

absl::StatusOr<PlannerConfig> ParsePlannerConfig(absl::string_view text) {
  std::string t = absl::AsciiStrToUpper(text);
  for (char& c : t) {
    if (c == '-') c = '_';
  }
  if (t == "A_STAR" || t == "A*") t = "ASTAR";
  for (PlannerConfig c : kAllPlannerConfigs) {
    if (PlannerConfigName(c) == t) return c;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown planner config '", text, "'; expected ALL, NO_LLM, ASTAR, OCC, OBJ, ROOM or FLR"));
}

bool UsesLlm(PlannerConfig config) { return config != PlannerConfig::kNoLlm && config != PlannerConfig::kAStar; }

std::vector<search::QueueSpec> QueuesFor(PlannerConfig config, const ProductDomain& domain, search::Heuristic* ltl,
                                         search::Heuristic* llm) {
  std::vector<search::QueueSpec> queues;
  if (config == PlannerConfig::kAStar) return queues;
  auto llm_at = [&](absl::string_view level_name) {
    if (llm == nullptr) return false;
    switch (config) {
      case PlannerConfig::kAll:
        return true;
      case PlannerConfig::kOcc:
        return level_name == "occupancy";
      case PlannerConfig::kObj:
        return level_name == "object";
      case PlannerConfig::kRoom:
        return level_name == "room";
      case PlannerConfig::kFlr:
        return level_name == "floor";
      default:
        return false;
    }
  };
  // The occupancy level's h_LTL queue would duplicate the anchor; it only gets an h_LLM queue.
  if (llm_at("occupancy")) queues.push_back({0, llm, "occupancy/llm"});
  for (int k = 1; k < domain.NumLevels(); ++k) {
    const std::string& name = domain.level(k).name;
    queues.push_back({k, ltl, name + "/ltl"});
    if (llm_at(name)) queues.push_back({k, llm, name + "/llm"});
  }
  return queues;
}

}  // namespace sgplan::plan
