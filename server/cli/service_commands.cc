// Remote commands over the ScenePlanner service: scene load/list/show/delete, mission compile/translate,
// guidance, stats.
#include <cstdio>
#include <fstream>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "server/cli/cli_args.h"
#include "server/cli/rpc_client.h"

namespace sgplan::cli {
namespace {

namespace v1 = ::sgplan::v1;

void PrintSceneInfo(const v1::SceneInfo& info) {
  std::printf("scene %s  digest %.12s  nodes %llu  edges %llu  floors %u  rooms %u  objects %u  memory %.1f MiB"
              "  load %.3f s\n",
              info.scene_id().c_str(), info.digest().c_str(), static_cast<unsigned long long>(info.num_nodes()),
              static_cast<unsigned long long>(info.num_edges()), info.num_floors(), info.num_rooms(),
              info.num_objects(), info.memory_bytes() / 1048576.0, info.load_seconds());
}

int SceneLoad(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"id", "format", "robot-radius", "reach", "inline"});
  if (!args.ok()) return ReportUsage("scene load", std::string(args.status().message()));
  v1::LoadSceneRequest request;
  request.set_scene_id(args->Get("id").value_or(""));
  if (auto inline_file = args->Get("inline")) {
    std::ifstream in(*inline_file, std::ios::binary);
    if (!in) return ReportUsage("scene load", "cannot read " + *inline_file);
    std::stringstream bytes;
    bytes << in.rdbuf();
    const bool ok = absl::EndsWith(*inline_file, ".json")
                        ? google::protobuf::util::JsonStringToMessage(bytes.str(), request.mutable_scene()).ok()
                        : request.mutable_scene()->ParseFromString(bytes.str());
    if (!ok) return ReportUsage("scene load", *inline_file + " is not a native scene (sgplan.v1.SceneGraph)");
  } else if (args->positionals.size() == 1) {
    request.set_path(args->positionals[0]);
  } else {
    return ReportUsage("scene load", "give one server-side PATH, or --inline FILE");
  }
  if (auto format = args->Get("format")) {
    v1::SceneFormat value;
    if (!v1::SceneFormat_Parse(*format, &value)) {
      return ReportUsage("scene load", "--format is one of NATIVE_BINARY, NATIVE_JSON, REFERENCE_GRID");
    }
    request.set_format(value);
  }
  double number = 0;
  if (auto r = args->Get("robot-radius")) {
    if (!absl::SimpleAtod(*r, &number)) return ReportUsage("scene load", "--robot-radius takes metres");
    request.set_robot_radius(number);
  }
  if (auto r = args->Get("reach")) {
    if (!absl::SimpleAtod(*r, &number)) return ReportUsage("scene load", "--reach takes metres");
    request.set_object_reach_distance(number);
  }
  grpc::ClientContext context;
  v1::SceneInfo info;
  const grpc::Status status = PlannerStub(options)->LoadScene(&context, request, &info);
  if (!status.ok()) return ReportRpcError("scene load", status);
  PrintSceneInfo(info);
  return kExitOk;
}

int SceneList(const GlobalOptions& options, const std::vector<std::string>& raw) {
  if (!raw.empty()) return ReportUsage("scene list", "takes no arguments");
  grpc::ClientContext context;
  v1::ListScenesResponse response;
  const grpc::Status status = PlannerStub(options)->ListScenes(&context, {}, &response);
  if (!status.ok()) return ReportRpcError("scene list", status);
  for (const auto& info : response.scenes()) PrintSceneInfo(info);
  if (response.scenes().empty()) std::printf("no scenes loaded\n");
  return kExitOk;
}

int SceneShow(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {}, {"json"});
  if (!args.ok() || args->positionals.size() != 1) return ReportUsage("scene show", "give one SCENE_ID");
  v1::GetSceneRequest request;
  request.set_scene_id(args->positionals[0]);
  grpc::ClientContext context;
  v1::SceneInfo info;
  const grpc::Status status = PlannerStub(options)->GetScene(&context, request, &info);
  if (!status.ok()) return ReportRpcError("scene show", status);
  if (args->Has("json")) {
    std::printf("%s\n", ToJsonLine(info).c_str());
    return kExitOk;
  }
  PrintSceneInfo(info);
  std::printf("attribute hierarchy (%zu bytes, ~%llu tokens):\n%s", info.attribute_hierarchy_yaml().size(),
              static_cast<unsigned long long>(info.hierarchy_tokens()), info.attribute_hierarchy_yaml().c_str());
  return kExitOk;
}

int SceneDelete(const GlobalOptions& options, const std::vector<std::string>& raw) {
  if (raw.size() != 1) return ReportUsage("scene delete", "give one SCENE_ID");
  v1::DeleteSceneRequest request;
  request.set_scene_id(raw[0]);
  grpc::ClientContext context;
  v1::DeleteSceneResponse response;
  const grpc::Status status = PlannerStub(options)->DeleteScene(&context, request, &response);
  if (!status.ok()) return ReportRpcError("scene delete", status);
  std::printf("deleted %s\n", raw[0].c_str());
  return kExitOk;
}

void PrintMission(const v1::Mission& mission) {
  std::printf("mission %s on scene %s\n  infix:  %s\n  prefix: %s\n  propositions:", mission.mission_id().c_str(),
              mission.scene_id().c_str(), mission.formula_infix().c_str(), mission.formula_prefix().c_str());
  for (const auto& p : mission.propositions()) std::printf(" %s", p.c_str());
  std::printf("\n  automaton states: %u  co-safe: %s\n", mission.automaton_states(), mission.co_safe() ? "yes" : "no");
  for (const auto& attempt : mission.attempts()) {
    std::printf("  attempt %u: %s — %s\n    %s\n", attempt.attempt(), attempt.accepted() ? "accepted" : "rejected",
                attempt.verdict().c_str(), attempt.candidate().c_str());
  }
  for (int q = 0; q < mission.remaining_mission_size(); ++q) {
    std::printf("  state %d: %s\n", q, mission.remaining_mission(q).c_str());
  }
}

int MissionCompile(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"syntax", "aliases", "id"}, {"json"});
  if (!args.ok()) return ReportUsage("mission compile", std::string(args.status().message()));
  if (args->positionals.size() != 2) return ReportUsage("mission compile", "give SCENE_ID and FORMULA");
  v1::CompileMissionRequest request;
  request.set_scene_id(args->positionals[0]);
  request.set_formula(args->positionals[1]);
  request.set_mission_id(args->Get("id").value_or(""));
  const std::string syntax = args->Get("syntax").value_or("infix");
  if (syntax == "infix") {
    request.set_syntax(v1::INFIX);
  } else if (syntax == "spot-prefix") {
    request.set_syntax(v1::SPOT_PREFIX);
  } else if (syntax == "word-prefix") {
    request.set_syntax(v1::WORD_PREFIX);
  } else {
    return ReportUsage("mission compile", "--syntax is infix, spot-prefix or word-prefix");
  }
  if (auto aliases = args->Get("aliases")) {
    for (absl::string_view pair : absl::StrSplit(*aliases, ',', absl::SkipWhitespace())) {
      std::vector<std::string> parts = absl::StrSplit(pair, absl::MaxSplits('=', 1));
      if (parts.size() != 2) return ReportUsage("mission compile", "--aliases takes p1=enter(room_2),p2=...");
      (*request.mutable_propositions())[parts[0]] = parts[1];
    }
  }
  grpc::ClientContext context;
  v1::Mission mission;
  const grpc::Status status = PlannerStub(options)->CompileMission(&context, request, &mission);
  if (!status.ok()) return ReportRpcError("mission compile", status);
  if (args->Has("json")) {
    std::printf("%s\n", ToJsonLine(mission).c_str());
  } else {
    PrintMission(mission);
  }
  return kExitOk;
}

int MissionTranslate(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"id"}, {"json"});
  if (!args.ok() || args->positionals.size() != 2) return ReportUsage("mission translate", "give SCENE_ID and TEXT");
  v1::TranslateMissionRequest request;
  request.set_scene_id(args->positionals[0]);
  request.set_text(args->positionals[1]);
  request.set_mission_id(args->Get("id").value_or(""));
  grpc::ClientContext context;
  v1::Mission mission;
  const grpc::Status status = PlannerStub(options)->TranslateMission(&context, request, &mission);
  if (!status.ok()) return ReportRpcError("mission translate", status);
  if (args->Has("json")) {
    std::printf("%s\n", ToJsonLine(mission).c_str());
  } else {
    PrintMission(mission);
  }
  return kExitOk;
}

int Guidance(const GlobalOptions& options, const std::vector<std::string>& raw) {
  if (raw.size() != 2) return ReportUsage("guidance", "give SCENE_ID and MISSION_ID");
  v1::GenerateGuidanceRequest request;
  request.set_scene_id(raw[0]);
  request.set_mission_id(raw[1]);
  grpc::ClientContext context;
  v1::Guidance guidance;
  const grpc::Status status = PlannerStub(options)->GenerateGuidance(&context, request, &guidance);
  if (!status.ok()) return ReportRpcError("guidance", status);
  std::printf("guidance for %s: %d entries, %u prompts, %u cache hits, %u calls dropped\n",
              guidance.mission_id().c_str(), guidance.entries_size(), guidance.prompts_sent(), guidance.cache_hits(),
              guidance.calls_dropped());
  for (const auto& entry : guidance.entries()) {
    std::printf("  room_%llu state %u:", static_cast<unsigned long long>(entry.room_id()), entry.automaton_state());
    for (const auto& call : entry.calls()) {
      std::printf(" %s(%llu, %llu)", call.function().c_str(), static_cast<unsigned long long>(call.from_id()),
                  static_cast<unsigned long long>(call.to_id()));
    }
    std::printf("\n");
  }
  return kExitOk;
}

int Stats(const GlobalOptions& options, const std::vector<std::string>& raw) {
  if (!raw.empty()) return ReportUsage("stats", "takes no arguments");
  grpc::ClientContext context;
  v1::ServerStats stats;
  const grpc::Status status = PlannerStub(options)->GetStats(&context, {}, &stats);
  if (!status.ok()) return ReportRpcError("stats", status);
  std::printf("%s\n", ToJsonLine(stats).c_str());
  return kExitOk;
}

}  // namespace

std::vector<CliCommand> ServiceCommands() {
  return {
      {{"scene", "load"}, "PATH | --inline FILE [--id ID] [--format F] [--robot-radius M] [--reach M]",
       "load a scene (server-side path under a data root, or a local native file)", SceneLoad},
      {{"scene", "list"}, "", "list loaded scenes", SceneList},
      {{"scene", "show"}, "SCENE_ID [--json]", "a scene's summary and attribute hierarchy", SceneShow},
      {{"scene", "delete"}, "SCENE_ID", "unload a scene", SceneDelete},
      {{"mission", "compile"}, "SCENE_ID FORMULA [--syntax S] [--aliases p1=..,..] [--id ID] [--json]",
       "compile an LTL formula to an automaton (no LLM)", MissionCompile},
      {{"mission", "translate"}, "SCENE_ID TEXT [--id ID] [--json]", "translate natural language with the LLM",
       MissionTranslate},
      {{"guidance"}, "SCENE_ID MISSION_ID", "generate the LLM heuristic guides for a mission", Guidance},
      {{"stats"}, "", "the server's counters", Stats},
  };
}

}  // namespace sgplan::cli
