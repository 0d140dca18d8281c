// ScenePlanner: CompileMission (formula -> automaton over the scene's labels, no LLM).

#include "absl/strings/str_cat.h"
#include "core/common/sha256.h"
#include "core/common/status_context.h"
#include "core/common/status_macros.h"
#include "core/ltl/atom_binding.h"
#include "core/ltl/classify.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/mission.h"
#include "core/ltl/remaining_mission.h"
#include "core/ltl/syntax.h"
#include "server/call_cancellation.h"
#include "server/enum_fields.h"
#include "server/request_limits.h"
#include "server/scene_planner_service.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

constexpr size_t kMaxFormulaBytes = 64 * 1024;

// The call's stop fired (its deadline or cancellation), as opposed to an error of the mission.
bool IsStop(const absl::Status& status) { return absl::IsCancelled(status) || absl::IsDeadlineExceeded(status); }

ltl::Syntax SyntaxOf(v1::FormulaSyntax syntax) {
  switch (syntax) {
    case v1::SPOT_PREFIX:
      return ltl::Syntax::kSpotPrefix;
    case v1::WORD_PREFIX:
      return ltl::Syntax::kWordPrefix;
    default:
      return ltl::Syntax::kInfix;
  }
}

ltl::SceneIds IdsOf(const scene::SceneGraph& graph) {
  ltl::SceneIds ids;
  for (scene::EntityIndex e : graph.rooms()) ids.rooms.push_back(static_cast<int64_t>(graph.entity(e).id));
  for (scene::EntityIndex e : graph.objects()) ids.objects.push_back(static_cast<int64_t>(graph.entity(e).id));
  for (scene::EntityIndex e : graph.floors()) ids.floors.push_back(static_cast<int64_t>(graph.entity(e).id));
  for (scene::EntityIndex e : graph.removed_objects()) {
    ids.removed_objects.push_back(static_cast<int64_t>(graph.entity(e).id));
  }
  return ids;
}

std::string DefaultMissionId(absl::string_view formula_infix) {
  return absl::StrCat("m-", common::Sha256Hex(formula_infix).substr(0, 12));
}

}  // namespace

absl::StatusOr<std::shared_ptr<MissionEntry>> CompileMissionForScene(const SceneEntry& scene, const MissionSpec& spec) {
  if (spec.formula.empty()) return absl::InvalidArgumentError(absl::StrCat(spec.field, " is empty"));
  if (spec.formula.size() > kMaxFormulaBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(spec.field, " has ", spec.formula.size(), " bytes, over the limit of ", kMaxFormulaBytes));
  }
  const scene::SceneGraph& graph = *scene.graph;
  ltl::FormulaStore store;
  const ltl::SceneIds ids = IdsOf(graph);
  absl::StatusOr<ltl::FormulaId> formula = ltl::ParseMission(store, spec.syntax, spec.formula, spec.aliases, &ids);
  if (!formula.ok()) return common::WithContext(spec.field, formula.status());

  auto mission = std::make_shared<MissionEntry>();
  mission->propositions = store.Atoms(*formula);
  absl::StatusOr<scene::Labeling> labeling = scene::ComputeLabeling(graph, mission->propositions);
  if (!labeling.ok()) return common::WithContext(spec.field, labeling.status());
  mission->labeling = *std::move(labeling);

  const bool full_alphabet = mission->propositions.size() <= ltl::kMaxFullAlphabetPropositions;
  ltl::DfaBuildOptions options;
  options.max_states = spec.max_states;
  options.stop = spec.stop;
  absl::StatusOr<ltl::Dfa> dfa = ltl::BuildDfa(
      store, *formula, mission->propositions,
      full_alphabet ? ltl::DfaAlphabet::Full() : ltl::DfaAlphabet::Listed(mission->labeling.label_mask), options);
  if (absl::IsResourceExhausted(dfa.status()) && spec.max_states > 0) {
    return common::WithContext(spec.field, absl::ResourceExhaustedError(absl::StrCat(
                                               dfa.status().message(), " (the server's limit: --max-automaton-states ",
                                               spec.max_states, ")")));
  }
  if (!dfa.ok()) return common::WithContext(spec.field, dfa.status());
  mission->dfa = *std::move(dfa);
  // The tables below are linear in the automaton; one more look at the stop before them.
  if (spec.stop != nullptr && spec.stop->Stopped()) {
    return spec.stop->ToStatus(absl::StrCat(mission->dfa.num_states(), " automaton states"), "mission compilation");
  }

  v1::Mission& reply = mission->reply;
  const std::string infix = ltl::ToInfix(store, *formula);
  mission->mission_id = spec.mission_id.empty() ? DefaultMissionId(infix) : spec.mission_id;
  reply.set_mission_id(mission->mission_id);
  reply.set_scene_id(scene.scene_id);
  reply.set_formula_infix(infix);
  reply.set_formula_prefix(ltl::ToSpotPrefix(store, *formula));
  for (const std::string& p : mission->propositions) reply.add_propositions(p);
  reply.set_automaton_states(mission->dfa.num_states());
  reply.set_co_safe(ltl::IsSyntacticallyCoSafe(store, *formula));
  if (!mission->labeling.label_mask.empty()) {
    absl::StatusOr<std::vector<ltl::RemainingMission>> remaining =
        ltl::ComputeRemainingMissions(mission->dfa, mission->labeling.label_mask, nullptr, spec.stop);
    if (IsStop(remaining.status())) return remaining.status();
    if (remaining.ok()) {
      for (const ltl::RemainingMission& r : *remaining) reply.add_remaining_mission(r.text);
    }
  }
  if (full_alphabet) {
    absl::StatusOr<std::string> hoa = ltl::WriteHoa(mission->dfa, mission->mission_id, spec.stop);
    if (IsStop(hoa.status())) return hoa.status();
    if (hoa.ok()) reply.set_automaton_hoa(*hoa);
  }
  return mission;
}

absl::Status ScenePlannerService::DoCompileMission(const v1::CompileMissionRequest& request, v1::Mission* response,
                                                   const common::Interrupt& stop) {
  if (request.scene_id().empty()) return absl::InvalidArgumentError("CompileMissionRequest.scene_id is required");
  SGPLAN_RETURN_IF_ERROR(CheckRequestId(request.mission_id(), "CompileMissionRequest.mission_id"));
  SGPLAN_RETURN_IF_ERROR(CheckEnumField(request.syntax(), "CompileMissionRequest.syntax"));
  SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const SceneEntry> scene, FindScene(request.scene_id(), &stop));
  MissionSpec spec;
  spec.field = "CompileMissionRequest.formula";
  spec.formula = request.formula();
  spec.syntax = SyntaxOf(request.syntax());
  spec.mission_id = request.mission_id();
  spec.stop = &stop;
  for (const auto& [alias, proposition] : request.propositions()) spec.aliases[alias] = proposition;
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<MissionEntry> mission, CompileWithinLimits(*scene, std::move(spec)));
  *response = mission->reply;
  return StoreMission(*scene, std::move(mission));
}

absl::StatusOr<std::shared_ptr<MissionEntry>> ScenePlannerService::CompileWithinLimits(const SceneEntry& scene,
                                                                                       MissionSpec spec) {
  spec.max_states = config_.max_automaton_states;
  SGPLAN_RETURN_IF_ERROR(CheckFormulaLimit(config_, spec.formula.size(), spec.field));
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<MissionEntry> mission, CompileMissionForScene(scene, spec));
  SGPLAN_RETURN_IF_ERROR(CheckAutomatonLimit(config_, mission->dfa.num_states(), spec.field));
  return mission;
}

grpc::ServerUnaryReactor* ScenePlannerService::CompileMission(grpc::CallbackServerContext* context,
                                                              const v1::CompileMissionRequest* request,
                                                              v1::Mission* response) {
  return Offload(context, "CompileMission", [this, request, response](const CallCancellation& call) {
    return DoCompileMission(*request, response, call.interrupt());
  });
}

}  // namespace sgplan::server
