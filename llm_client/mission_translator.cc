#include "llm_client/mission_translator.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "llm_client/entity_mentions.h"

namespace sgplan::llm {
namespace {

constexpr char kRephraseAdvice[] =
    "please rephrase the mission: name each room and object so it can be found in the scene, and say plainly "
    "in which order things must happen and what must always be avoided";

// The grounded mission: code fences, a leading "Mission:" label and wrapping quotes removed.
std::string CleanGroundedMission(absl::string_view answer) {
  std::string text = StripCodeFences(answer);
  absl::string_view view = text;
  absl::ConsumePrefix(&view, "Mission:");
  view = absl::StripAsciiWhitespace(view);
  if (view.size() >= 2 && (view.front() == '"' || view.front() == '\'') && view.back() == view.front()) {
    view = view.substr(1, view.size() - 2);
  }
  return std::string(view);
}

std::vector<ChatMessage> Concat(std::vector<ChatMessage> a, const std::vector<ChatMessage>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::string ExtractFormulaCandidate(absl::string_view answer) {
  std::string text = StripCodeFences(answer);
  absl::string_view view = text;
  absl::ConsumePrefix(&view, "LTL:");
  size_t open = view.find('[');
  size_t close = view.rfind(']');
  if (open != absl::string_view::npos && close != absl::string_view::npos && close > open) {
    return std::string(view.substr(open, close - open + 1));
  }
  return std::string(absl::StripAsciiWhitespace(view));
}

MissionTranslator::MissionTranslator(ChatClient* client, const PromptLibrary* prompts, const FormulaChecker* checker,
                                     int max_attempts)
    : client_(client), prompts_(prompts), checker_(checker), max_attempts_(max_attempts) {}

absl::StatusOr<ChatResponse> MissionTranslator::Ask(const std::vector<ChatMessage>& messages,
                                                    const std::string& version, const CancellationToken* cancel,
                                                    TranslationResult* result) const {
  ChatRequest request;
  request.messages = messages;
  request.temperature = 0.0;
  request.template_version = version;
  SGPLAN_ASSIGN_OR_RETURN(ChatResponse response, client_->Complete(std::move(request), cancel));
  result->llm_calls++;
  if (response.from_cache) {
    result->cache_hits++;
  } else {
    result->usage += response.usage;
  }
  return response;
}

absl::Status MissionTranslator::Ground(absl::string_view mission, const SceneContext& scene,
                                       const CancellationToken* cancel, TranslationResult* result) const {
  SGPLAN_ASSIGN_OR_RETURN(const PromptTemplate* grounding, prompts_->Get("grounding"));
  SGPLAN_ASSIGN_OR_RETURN(const PromptTemplate* correction, prompts_->Get("grounding_correction"));
  SGPLAN_ASSIGN_OR_RETURN(
      std::vector<ChatMessage> messages,
      RenderPrompt(*grounding, {{"hierarchy", scene.hierarchy_yaml}, {"mission", std::string(mission)}}));
  std::string version = grounding->VersionTag();

  for (int attempt = 1; attempt <= max_attempts_; ++attempt) {
    absl::StatusOr<ChatResponse> response = Ask(messages, version, cancel, result);
    if (!response.ok()) {
      return absl::Status(response.status().code(), absl::StrCat("mission grounding: ", response.status().message()));
    }
    TranslationAttempt record{TranslationAttempt::Stage::kGrounding,
                              attempt,
                              CleanGroundedMission(response->content),
                              false,
                              "",
                              response->from_cache};
    std::vector<EntityMention> mentions = ExtractEntityMentions(record.candidate);
    std::string problem;
    if (mentions.empty()) {
      problem = "no entity ids: write every room, object or floor as room_<id>, object_<id> or floor_<id>";
    } else if (std::string unknown = UnknownEntities(mentions, scene); !unknown.empty()) {
      problem = absl::StrCat("ids that are not in the scene: ", unknown);
    }
    if (problem.empty()) {
      record.accepted = true;
      result->mission_unique = record.candidate;
      for (const EntityMention& m : mentions) result->mission_entities.push_back(m.text);
      result->attempts.push_back(std::move(record));
      return absl::OkStatus();
    }
    record.verdict = problem;
    SGPLAN_ASSIGN_OR_RETURN(std::vector<ChatMessage> retry, RenderPrompt(*correction, {{"problem", problem}}));
    messages.push_back({"assistant", response->content});
    messages = Concat(std::move(messages), retry);
    version = absl::StrCat(grounding->VersionTag(), "+", correction->VersionTag());
    result->attempts.push_back(std::move(record));
  }
  const TranslationAttempt& last = result->attempts.back();
  return absl::InvalidArgumentError(absl::StrCat("the mission could not be grounded to scene entities in ",
                                                 max_attempts_, " attempts; ", kRephraseAdvice, ". Last attempt: \"",
                                                 Excerpt(last.candidate), "\" (", Excerpt(last.verdict), ")"));
}

absl::Status MissionTranslator::TranslateGrounded(const SceneContext& scene, const CancellationToken* cancel,
                                                  TranslationResult* result) const {
  SGPLAN_ASSIGN_OR_RETURN(const PromptTemplate* translation, prompts_->Get("translation"));
  SGPLAN_ASSIGN_OR_RETURN(const PromptTemplate* correction, prompts_->Get("translation_correction"));
  const std::string entities = absl::StrCat("[", absl::StrJoin(result->mission_entities, ", "), "]");
  SGPLAN_ASSIGN_OR_RETURN(std::vector<ChatMessage> messages,
                          RenderPrompt(*translation, {{"mission", result->mission_unique}, {"entities", entities}}));
  std::string version = translation->VersionTag();

  for (int attempt = 1; attempt <= max_attempts_; ++attempt) {
    absl::StatusOr<ChatResponse> response = Ask(messages, version, cancel, result);
    if (!response.ok()) {
      return absl::Status(response.status().code(), absl::StrCat("mission translation: ", response.status().message()));
    }
    TranslationAttempt record{TranslationAttempt::Stage::kTranslation,
                              attempt,
                              ExtractFormulaCandidate(response->content),
                              false,
                              "",
                              response->from_cache};
    absl::StatusOr<CheckedFormula> checked = checker_->Check(record.candidate);
    if (checked.ok()) {
      std::vector<EntityMention> mentions = ExtractEntityMentions(absl::StrJoin(checked->propositions, " "));
      if (std::string unknown = UnknownEntities(mentions, scene); !unknown.empty()) {
        checked = absl::InvalidArgumentError(absl::StrCat("unknown entity ids (not in the scene): ", unknown));
      }
    }
    if (checked.ok()) {
      record.accepted = true;
      result->candidate = record.candidate;
      result->formula = *std::move(checked);
      result->attempts.push_back(std::move(record));
      return absl::OkStatus();
    }
    record.verdict = std::string(checked.status().message());
    SGPLAN_ASSIGN_OR_RETURN(
        std::vector<ChatMessage> retry,
        RenderPrompt(*correction, {{"candidate", record.candidate}, {"checker_message", record.verdict}}));
    messages.push_back({"assistant", response->content});
    messages = Concat(std::move(messages), retry);
    version = absl::StrCat(translation->VersionTag(), "+", correction->VersionTag());
    result->attempts.push_back(std::move(record));
  }
  const TranslationAttempt& last = result->attempts.back();
  return absl::InvalidArgumentError(
      absl::StrCat("the mission could not be translated into a valid LTL formula in ", max_attempts_, " attempts; ",
                   kRephraseAdvice, ". Grounded mission: \"", Excerpt(result->mission_unique),
                   "\". Last candidate: ", Excerpt(last.candidate), " — rejected: ", Excerpt(last.verdict)));
}

absl::StatusOr<TranslationResult> MissionTranslator::Translate(absl::string_view mission, const SceneContext& scene,
                                                               const CancellationToken* cancel) const {
  if (absl::StripAsciiWhitespace(mission).empty()) {
    return absl::InvalidArgumentError("mission text is empty");
  }
  TranslationResult result;
  SGPLAN_RETURN_IF_ERROR(Ground(mission, scene, cancel, &result));
  SGPLAN_RETURN_IF_ERROR(TranslateGrounded(scene, cancel, &result));
  return result;
}

}  // namespace sgplan::llm
