// llm_client: LLM guidance generation (paper §IV-D, Fig. 4). For every room and every automaton state that
// is neither accepting nor a sink, one prompt with the attribute hierarchy, the motion functions, a worked
// example and that state's remaining mission; answers parsed tolerantly (guidance_parser.h) into the guide
// table the planner's h_LLM reads. Several requests are in flight at once (bounded by `concurrency`).
#ifndef SGPLAN_LLM_CLIENT_GUIDANCE_GENERATOR_H_
#define SGPLAN_LLM_CLIENT_GUIDANCE_GENERATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/guide/guide_table.h"
#include "llm_client/cancellation.h"
#include "llm_client/chat_client.h"
#include "llm_client/prompt_template.h"
#include "llm_client/scene_context.h"

namespace sgplan::llm {

// One automaton state to guide from, with its remaining-mission text (from the LTL module).
struct GuidanceState {
  int32_t state = 0;
  std::string remaining_mission;
};

struct GuidanceJob {
  const SceneContext* scene = nullptr;
  std::string mission;                // μ_unique
  std::vector<int64_t> rooms;         // the rooms to guide from (all rooms of the scene, usually)
  std::vector<GuidanceState> states;  // non-accepting, non-sink states only
};

struct GuidanceStats {
  int requests = 0;
  int answered = 0;
  int failed = 0;  // requests that ended in an error; their guides are left unanswered
  int cache_hits = 0;
  int calls_kept = 0;
  int calls_dropped_invalid = 0;
  int calls_dropped_unknown = 0;
  TokenUsage usage;         // tokens the endpoint spent
  std::string first_error;  // of the failed requests
};

struct GuidanceResult {
  guide::GuideTable table;
  GuidanceStats stats;
};

class GuidanceGenerator {
 public:
  GuidanceGenerator(ChatClient* client, const PromptLibrary* prompts, int concurrency);

  // Fails when the job is malformed, when it needs more prompts than the client's max_guidance_prompts
  // (RESOURCE_EXHAUSTED, before any is sent), when cancelled, or when every request failed; otherwise partial
  // failures are reported in the stats.
  absl::StatusOr<GuidanceResult> Generate(const GuidanceJob& job, const CancellationToken* cancel = nullptr) const;

 private:
  ChatClient* const client_;
  const PromptLibrary* const prompts_;
  const int concurrency_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_GUIDANCE_GENERATOR_H_
