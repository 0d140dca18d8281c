// llm_client: natural-language mission -> LTL formula (paper §III, Fig. 2). (a) a grounding prompt with the
// attribute hierarchy rewrites the mission with unique ids (μ_unique); (b) a regex lists its entities
// (μ_regex); (c) a translation prompt with μ_unique, μ_regex and prefix-notation examples asks for the
// formula; (d) the FormulaChecker and the scene's id set judge it, and the LLM is re-prompted with the exact
// verdict, up to max_attempts; then the user is told what to rephrase, with the last candidate.
#ifndef SGPLAN_LLM_CLIENT_MISSION_TRANSLATOR_H_
#define SGPLAN_LLM_CLIENT_MISSION_TRANSLATOR_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "llm_client/cancellation.h"
#include "llm_client/chat_client.h"
#include "llm_client/formula_checker.h"
#include "llm_client/prompt_template.h"
#include "llm_client/scene_context.h"

namespace sgplan::llm {

struct TranslationAttempt {
  enum class Stage { kGrounding, kTranslation };
  Stage stage = Stage::kTranslation;
  int number = 0;         // 1-based within its stage
  std::string candidate;  // the model's answer after cleaning
  bool accepted = false;
  std::string verdict;  // the checker's message when rejected
  bool from_cache = false;
};

struct TranslationResult {
  std::string mission_unique;                 // μ_unique
  std::vector<std::string> mission_entities;  // μ_regex
  std::string candidate;                      // the accepted formula as the model wrote it
  CheckedFormula formula;
  std::vector<TranslationAttempt> attempts;
  TokenUsage usage;  // tokens the endpoint spent (cached answers cost none)
  int llm_calls = 0;
  int cache_hits = 0;
};

class MissionTranslator {
 public:
  // All pointers must outlive the translator.
  MissionTranslator(ChatClient* client, const PromptLibrary* prompts, const FormulaChecker* checker, int max_attempts);

  absl::StatusOr<TranslationResult> Translate(absl::string_view mission, const SceneContext& scene,
                                              const CancellationToken* cancel = nullptr) const;

 private:
  absl::Status Ground(absl::string_view mission, const SceneContext& scene, const CancellationToken* cancel,
                      TranslationResult* result) const;
  absl::Status TranslateGrounded(const SceneContext& scene, const CancellationToken* cancel,
                                 TranslationResult* result) const;
  absl::StatusOr<ChatResponse> Ask(const std::vector<ChatMessage>& messages, const std::string& version,
                                   const CancellationToken* cancel, TranslationResult* result) const;

  ChatClient* const client_;
  const PromptLibrary* const prompts_;
  const FormulaChecker* const checker_;
  const int max_attempts_;
};

// The formula part of a translation answer: code fences dropped, and the bracketed list when there is one.
std::string ExtractFormulaCandidate(absl::string_view answer);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_MISSION_TRANSLATOR_H_
