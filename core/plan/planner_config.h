// The planner configurations of the paper's Tables III–IV as options over one domain (no rebuilds):
//   ASTAR   anchor only (h_LTL, occupancy actions; weighted then decaying: ARA*-like)
//   NO_LLM  anchor + one h_LTL queue per hierarchy level (object, room, floor)
//   OCC, OBJ, ROOM, FLR   NO_LLM + an h_LLM queue at that one level
//   ALL     NO_LLM + an h_LLM queue at every level
#ifndef SGPLAN_CORE_PLAN_PLANNER_CONFIG_H_
#define SGPLAN_CORE_PLAN_PLANNER_CONFIG_H_

#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/plan/product_domain.h"
#include "core/search/search_options.h"

namespace sgplan::plan {

enum class PlannerConfig { kAll, kNoLlm, kAStar, kOcc, kObj, kRoom, kFlr };
inline constexpr PlannerConfig kAllPlannerConfigs[] = {
    PlannerConfig::kAll, PlannerConfig::kNoLlm, PlannerConfig::kAStar, PlannerConfig::kOcc,
    PlannerConfig::kObj, PlannerConfig::kRoom,  PlannerConfig::kFlr};

absl::string_view PlannerConfigName(PlannerConfig config);  // "ALL", "NO_LLM", "ASTAR", "OCC", ...
// Accepts the names above and the paper's spellings ("A_STAR", "NO-LLM", "A*"), case-insensitively.
absl::StatusOr<PlannerConfig> ParsePlannerConfig(absl::string_view text);
bool UsesLlm(PlannerConfig config);

// The inadmissible queues of `config`. Hierarchy levels are recognised by name ("object", "room", "floor");
// `llm` may be null, and then no h_LLM queue is made.
std::vector<search::QueueSpec> QueuesFor(PlannerConfig config, const ProductDomain& domain, search::Heuristic* ltl,
                                         search::Heuristic* llm);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_PLANNER_CONFIG_H_
