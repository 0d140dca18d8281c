// ScenePlanner: TranslateMission (natural language -> LTL through the LLM, then compiled like
// CompileMission) and GenerateGuidance (the LLM's guides for h_LLM, or an imported reference table).
#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "core/guide/guide_yaml.h"
#include "llm_client/guidance_generator.h"
#include "llm_client/ltl_formula_checker.h"
#include "llm_client/mission_translator.h"
#include "llm_client/scene_context_builder.h"
#include "server/call_cancellation.h"
#include "server/guide_import.h"
#include "server/llm_service_state.h"
#include "server/request_limits.h"
#include "server/scene_planner_service.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

constexpr size_t kMaxMissionTextBytes = 16 * 1024;
constexpr size_t kRejectedCandidateChars = 4096;

absl::Status NoEndpoint(absl::string_view rpc) {
  return absl::FailedPreconditionError(
      absl::StrCat(rpc,
                   " needs an LLM endpoint, and none is configured: start sgplan-server with --llm-base-url URL "
                   "(or SGPLAN_LLM_BASE_URL / OPENAI_BASE_URL)"));
}

void FillUsage(int requests, int cache_hits, const llm::TokenUsage& usage, v1::LlmUsage* out) {
  out->set_requests(static_cast<uint32_t>(requests));
  out->set_cache_hits(static_cast<uint32_t>(cache_hits));
  out->set_prompt_tokens(static_cast<uint64_t>(usage.prompt_tokens));
  out->set_completion_tokens(static_cast<uint64_t>(usage.completion_tokens));
  out->set_total_tokens(static_cast<uint64_t>(usage.total_tokens));
}

void FillAttempts(const llm::TranslationResult& result, v1::Mission* reply) {
  for (const llm::TranslationAttempt& a : result.attempts) {
    v1::TranslationAttempt* out = reply->add_attempts();
    const bool grounding = a.stage == llm::TranslationAttempt::Stage::kGrounding;
    out->set_attempt(static_cast<uint32_t>(a.number));
    out->set_stage(grounding ? "grounding" : "translation");
    // A rejected answer is a diagnostic: kept whole, three of them could make the reply larger than clients accept.
    out->set_candidate(a.accepted ? a.candidate : Excerpt(a.candidate, kRejectedCandidateChars));
    out->set_accepted(a.accepted);
    out->set_from_cache(a.from_cache);
    if (!a.accepted) {
      out->set_verdict(Excerpt(a.verdict, kRejectedCandidateChars));
    } else if (grounding) {
      out->set_verdict(absl::StrCat("grounded; entities ", absl::StrJoin(result.mission_entities, ", ")));
    } else {
      out->set_verdict(absl::StrCat("valid formula over the scene; ",
                                    result.formula.co_safe ? "co-safe" : "not syntactically co-safe"));
    }
  }
}

void FillEntries(const guide::GuideTable& table, v1::Guidance* reply) {
  for (const auto& [key, guide] : table.entries()) {
    if (!guide.answered) continue;
    v1::GuideEntry* entry = reply->add_entries();
    entry->set_room_id(static_cast<uint64_t>(key.room));
    entry->set_automaton_state(static_cast<uint32_t>(key.state));
    for (const guide::GuideCall& call : guide.calls) {
      v1::GuideCall* out = entry->add_calls();
      out->set_function(call.kind == guide::GuideCall::Kind::kMove ? "move" : "reach");
      out->set_from_id(static_cast<uint64_t>(call.first));
      out->set_to_id(static_cast<uint64_t>(call.second));
    }
  }
}

}  // namespace

absl::Status ScenePlannerService::DoTranslateMission(const v1::TranslateMissionRequest& request, v1::Mission* response,
                                                     const CallCancellation& call) {
  const llm::CancellationToken* cancel = call.token();
  if (llm_ == nullptr) return NoEndpoint("TranslateMission");
  if (request.scene_id().empty()) return absl::InvalidArgumentError("TranslateMissionRequest.scene_id is required");
  SGPLAN_RETURN_IF_ERROR(CheckRequestId(request.mission_id(), "TranslateMissionRequest.mission_id"));
  if (request.text().find_first_not_of(" \t\r\n") == std::string::npos) {
    return absl::InvalidArgumentError("TranslateMissionRequest.text is empty");
  }
  if (request.text().size() > kMaxMissionTextBytes) {
    return absl::InvalidArgumentError(absl::StrCat("TranslateMissionRequest.text has ", request.text().size(),
                                                   " bytes, over the limit of ", kMaxMissionTextBytes));
  }
  SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const SceneEntry> scene,
                          FindScene(request.scene_id(), &call.interrupt()));

  const llm::SceneContext context = llm::SceneContextFromGraph(*scene->graph, scene->hierarchy);
  const llm::LtlFormulaChecker checker = llm::LtlFormulaChecker::ForScene(context);
  const llm::MissionTranslator translator(&llm_->client(), &llm_->prompts(), &checker,
                                          llm_->config().translation_attempts);
  SGPLAN_ASSIGN_OR_RETURN(const llm::TranslationResult result, translator.Translate(request.text(), context, cancel));

  // The checker's normalised formula (Spot infix) goes through CompileMission's own path and limits: an LLM
  // answer may not make the server build what a client could not ask for directly.
  MissionSpec spec;
  spec.field = "TranslateMissionRequest.text's translated formula";
  spec.formula = result.formula.formula;
  spec.syntax = ltl::Syntax::kInfix;
  spec.mission_id = request.mission_id();
  spec.stop = &call.interrupt();
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<MissionEntry> mission, CompileWithinLimits(*scene, std::move(spec)));
  v1::Mission& reply = mission->reply;
  reply.set_grounded_text(result.mission_unique);
  FillAttempts(result, &reply);
  FillUsage(result.llm_calls, result.cache_hits, result.usage, reply.mutable_llm_usage());
  *response = reply;
  return StoreMission(*scene, std::move(mission));
}

absl::Status ScenePlannerService::DoGenerateGuidance(const v1::GenerateGuidanceRequest& request, v1::Guidance* response,
                                                     const llm::CancellationToken* cancel,
                                                     const common::Interrupt* interrupt) {
  const bool import = !request.reference_guide_yaml().empty();
  if (!import && llm_ == nullptr) {
    return absl::FailedPreconditionError(
        absl::StrCat(NoEndpoint("GenerateGuidance").message(),
                     "; or give GenerateGuidanceRequest.reference_guide_yaml to import a table"));
  }
  if (!request.reference_automaton_hoa().empty() && !import) {
    return absl::InvalidArgumentError(
        "GenerateGuidanceRequest.reference_automaton_hoa is given without reference_guide_yaml");
  }
  SGPLAN_ASSIGN_OR_RETURN(const auto found,
                          FindMission(request.scene_id(), request.mission_id(), "GenerateGuidanceRequest", interrupt));
  const auto& [scene, mission] = found;
  response->set_scene_id(scene->scene_id);
  response->set_mission_id(mission->mission_id);

  guide::GuideTable table;
  if (import) {
    ltl::AtomAliases aliases(request.reference_propositions().begin(), request.reference_propositions().end());
    guide::GuideYamlOptions yaml_options;
    yaml_options.limits = YamlLimitsOf(config_);
    yaml_options.interrupt = interrupt;
    absl::StatusOr<ImportedGuide> imported =
        ImportReferenceGuide(*scene->graph, *mission, request.reference_guide_yaml(), request.reference_automaton_hoa(),
                             aliases, yaml_options);
    if (!imported.ok()) return NameLimit(imported.status(), "GenerateGuidanceRequest.reference_guide_yaml");
    table = std::move(imported->table);
    response->set_imported(true);
    response->set_reference_entries_dropped(imported->entries_dropped);
  } else {
    const llm::SceneContext context = llm::SceneContextFromGraph(*scene->graph, scene->hierarchy);
    llm::GuidanceJob job;
    job.scene = &context;
    // mu_unique when the mission was translated; otherwise the formula, which names the same ids.
    job.mission =
        mission->reply.grounded_text().empty() ? mission->reply.formula_infix() : mission->reply.grounded_text();
    job.rooms.assign(context.room_ids.begin(), context.room_ids.end());
    std::sort(job.rooms.begin(), job.rooms.end());
    for (uint32_t q = 0; q < mission->dfa.num_states(); ++q) {
      if (mission->dfa.is_accepting(q) || mission->dfa.is_sink(q)) continue;
      const int remaining = mission->reply.remaining_mission_size();
      job.states.push_back({static_cast<int32_t>(q), static_cast<int>(q) < remaining
                                                         ? mission->reply.remaining_mission(static_cast<int>(q))
                                                         : mission->reply.formula_infix()});
    }
    response->set_max_prompts(static_cast<uint32_t>(llm_->config().max_guidance_prompts));
    const llm::GuidanceGenerator generator(&llm_->client(), &llm_->prompts(), llm_->config().guidance_concurrency);
    SGPLAN_ASSIGN_OR_RETURN(llm::GuidanceResult result, generator.Generate(job, cancel));
    const llm::GuidanceStats& stats = result.stats;
    response->set_prompts_sent(static_cast<uint32_t>(stats.requests));
    response->set_prompts_answered(static_cast<uint32_t>(stats.answered));
    response->set_prompts_failed(static_cast<uint32_t>(stats.failed));
    response->set_cache_hits(static_cast<uint32_t>(stats.cache_hits));
    response->set_calls_kept(static_cast<uint32_t>(stats.calls_kept));
    response->set_calls_dropped_invalid(static_cast<uint32_t>(stats.calls_dropped_invalid));
    response->set_calls_dropped_unknown(static_cast<uint32_t>(stats.calls_dropped_unknown));
    response->set_calls_dropped(static_cast<uint32_t>(stats.calls_dropped_invalid + stats.calls_dropped_unknown));
    response->set_first_error(stats.first_error);
    FillUsage(stats.requests, stats.cache_hits, stats.usage, response->mutable_llm_usage());
    table = std::move(result.table);
  }
  FillEntries(table, response);
  if (request.include_yaml()) response->set_guide_yaml(guide::GuideTableToYaml(table));
  // Plans started from now on use h_LLM with this table (idle planners built without it are dropped), on every
  // replica once it is recorded.
  SGPLAN_RETURN_IF_ERROR(RecordGuide(*scene, *mission, table));
  mission->planners.SetGuide(std::make_shared<const guide::GuideTable>(std::move(table)));
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* ScenePlannerService::TranslateMission(grpc::CallbackServerContext* context,
                                                                const v1::TranslateMissionRequest* request,
                                                                v1::Mission* response) {
  return Offload(context, "TranslateMission", [this, request, response](const CallCancellation& call) {
    return DoTranslateMission(*request, response, call);
  });
}

grpc::ServerUnaryReactor* ScenePlannerService::GenerateGuidance(grpc::CallbackServerContext* context,
                                                                const v1::GenerateGuidanceRequest* request,
                                                                v1::Guidance* response) {
  return Offload(context, "GenerateGuidance", [this, request, response](const CallCancellation& call) {
    absl::Status status = DoGenerateGuidance(*request, response, call.token(), &call.interrupt());
    call.LogIfStopped("GenerateGuidance", status);
    return status;
  });
}

}  // namespace sgplan::server
