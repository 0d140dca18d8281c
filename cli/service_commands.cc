// Remote commands over the ScenePlanner service: scene load/list/show/delete, mission compile/translate,
// guidance, stats.
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "cli/cli_args.h"
#include "cli/rpc_client.h"
#include "core/scene/spark_dsg_format.h"

namespace sgplan::cli {
namespace {

namespace v1 = ::sgplan::v1;

void PrintSceneInfo(const v1::SceneInfo& info) {
  std::printf(
      "scene %s  digest %.12s  nodes %llu  edges %llu  floors %u  rooms %u  objects %u  memory %.1f MiB"
      "  load %.3f s\n",
      info.scene_id().c_str(), info.digest().c_str(), static_cast<unsigned long long>(info.num_nodes()),
      static_cast<unsigned long long>(info.num_edges()), info.num_floors(), info.num_rooms(), info.num_objects(),
      info.memory_bytes() / 1048576.0, info.load_seconds());
  if (info.dropped_edges() > 0 || info.dropped_nodes() > 0 || info.num_components() > 1) {
    std::printf("  components %u  dropped edges %llu (an end not in the file)  dropped places %llu (robot radius)\n",
                info.num_components(), static_cast<unsigned long long>(info.dropped_edges()),
                static_cast<unsigned long long>(info.dropped_nodes()));
  }
}

int SceneLoad(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"id", "format", "robot-radius", "reach", "inline", "labels"});
  if (!args.ok()) return ReportUsage("scene load", std::string(args.status().message()));
  v1::LoadSceneRequest request;
  request.set_scene_id(args->Get("id").value_or(""));
  if (auto inline_file = args->Get("inline")) {
    std::ifstream in(*inline_file, std::ios::binary);
    if (!in) return ReportUsage("scene load", "cannot read " + *inline_file);
    std::stringstream bytes;
    bytes << in.rdbuf();
    if (scene::LooksLikeSparkDsgJson(bytes.str()) || args->Get("format") == "SPARK_DSG_JSON") {
      request.set_file_content(bytes.str());  // the server imports it
    } else {
      const bool ok = absl::EndsWith(*inline_file, ".json")
                          ? google::protobuf::util::JsonStringToMessage(bytes.str(), request.mutable_scene()).ok()
                          : request.mutable_scene()->ParseFromString(bytes.str());
      if (!ok) return ReportUsage("scene load", *inline_file + " is not a native scene (sgplan.v1.SceneGraph)");
    }
    if (auto labels = args->Get("labels")) {
      std::ifstream label_file(*labels, std::ios::binary);
      if (!label_file) return ReportUsage("scene load", "cannot read " + *labels);
      std::stringstream yaml;
      yaml << label_file.rdbuf();
      request.set_label_space_yaml(yaml.str());
    }
  } else if (args->positionals.size() == 1) {
    request.set_path(args->positionals[0]);
    if (auto labels = args->Get("labels")) request.set_label_space_path(*labels);  // server-side, as PATH
  } else {
    return ReportUsage("scene load", "give one server-side PATH, or --inline FILE");
  }
  if (auto format = args->Get("format")) {
    v1::SceneFormat value;
    if (!v1::SceneFormat_Parse(*format, &value)) {
      return ReportUsage("scene load", "--format is one of NATIVE_BINARY, NATIVE_JSON, REFERENCE_GRID, SPARK_DSG_JSON");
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

// SCENE and TEXT as positionals or as --scene / --text.
int MissionTranslate(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"id", "scene", "text"}, {"json"});
  if (!args.ok()) return ReportUsage("mission translate", std::string(args.status().message()));
  std::vector<std::string> values = args->positionals;
  if (auto text = args->Get("text")) values.insert(values.begin(), *text);
  if (auto scene = args->Get("scene")) values.insert(values.begin(), *scene);
  if (values.size() != 2) return ReportUsage("mission translate", "give SCENE_ID and TEXT (or --scene S --text T)");
  v1::TranslateMissionRequest request;
  request.set_scene_id(values[0]);
  request.set_text(values[1]);
  request.set_mission_id(args->Get("id").value_or(""));
  grpc::ClientContext context;
  v1::Mission mission;
  const grpc::Status status = PlannerStub(options)->TranslateMission(&context, request, &mission);
  if (!status.ok()) return ReportRpcError("mission translate", status);
  if (args->Has("json")) {
    std::printf("%s\n", ToJsonLine(mission).c_str());
    return kExitOk;
  }
  if (!mission.grounded_text().empty()) std::printf("grounded: %s\n", mission.grounded_text().c_str());
  PrintMission(mission);
  const v1::LlmUsage& usage = mission.llm_usage();
  std::printf("  llm: %u requests, %u cache hits, %llu tokens\n", usage.requests(), usage.cache_hits(),
              static_cast<unsigned long long>(usage.total_tokens()));
  return kExitOk;
}

std::optional<std::string> ReadLocalFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// SCENE and MISSION as positionals or as --scene / --mission; --import FILE (llm_heuristic.yaml) with
// optional --automaton FILE (its automaton.aut) and --aliases p1=enter(room_2),..; --yaml prints the table.
int Guidance(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"scene", "mission", "import", "automaton", "aliases"}, {"yaml", "json"});
  if (!args.ok()) return ReportUsage("guidance", std::string(args.status().message()));
  std::vector<std::string> values = args->positionals;
  if (auto mission = args->Get("mission")) values.insert(values.begin(), *mission);
  if (auto scene = args->Get("scene")) values.insert(values.begin(), *scene);
  if (values.size() != 2) return ReportUsage("guidance", "give SCENE_ID and MISSION_ID (or --scene S --mission M)");
  v1::GenerateGuidanceRequest request;
  request.set_scene_id(values[0]);
  request.set_mission_id(values[1]);
  request.set_include_yaml(args->Has("yaml"));
  if (auto file = args->Get("import")) {
    std::optional<std::string> text = ReadLocalFile(*file);
    if (!text) return ReportUsage("guidance", "cannot read " + *file);
    request.set_reference_guide_yaml(*text);
  }
  if (auto file = args->Get("automaton")) {
    std::optional<std::string> text = ReadLocalFile(*file);
    if (!text) return ReportUsage("guidance", "cannot read " + *file);
    request.set_reference_automaton_hoa(*text);
  }
  if (auto aliases = args->Get("aliases")) {
    for (absl::string_view pair : absl::StrSplit(*aliases, ',', absl::SkipWhitespace())) {
      std::vector<std::string> parts = absl::StrSplit(pair, absl::MaxSplits('=', 1));
      if (parts.size() != 2) return ReportUsage("guidance", "--aliases takes p1=enter(room_2),p2=...");
      (*request.mutable_reference_propositions())[parts[0]] = parts[1];
    }
  }
  grpc::ClientContext context;
  v1::Guidance guidance;
  const grpc::Status status = PlannerStub(options)->GenerateGuidance(&context, request, &guidance);
  if (!status.ok()) return ReportRpcError("guidance", status);
  if (args->Has("json")) {
    std::printf("%s\n", ToJsonLine(guidance).c_str());
    return kExitOk;
  }
  if (guidance.imported()) {
    std::printf("guidance for %s imported: %d entries, %u reference entries on unreached states dropped\n",
                guidance.mission_id().c_str(), guidance.entries_size(), guidance.reference_entries_dropped());
  } else {
    std::printf(
        "guidance for %s: %d entries; %u prompts of at most %u (%u answered, %u failed, %u cache hits); calls %u kept, "
        "%u dropped (%u invalid, %u unknown ids); %llu tokens\n",
        guidance.mission_id().c_str(), guidance.entries_size(), guidance.prompts_sent(), guidance.max_prompts(),
        guidance.prompts_answered(), guidance.prompts_failed(), guidance.cache_hits(), guidance.calls_kept(),
        guidance.calls_dropped(), guidance.calls_dropped_invalid(), guidance.calls_dropped_unknown(),
        static_cast<unsigned long long>(guidance.llm_usage().total_tokens()));
    if (!guidance.first_error().empty()) std::printf("  first error: %s\n", guidance.first_error().c_str());
  }
  if (args->Has("yaml")) {
    std::printf("%s", guidance.guide_yaml().c_str());
    return kExitOk;
  }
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
      {{"scene", "load"},
       "PATH | --inline FILE [--id ID] [--format F] [--robot-radius M] [--reach M] [--labels YAML]",
       "load a scene (server-side path under a data root, or a local native or Spark-DSG file)",
       SceneLoad},
      {{"scene", "list"}, "", "list loaded scenes", SceneList},
      {{"scene", "show"}, "SCENE_ID [--json]", "a scene's summary and attribute hierarchy", SceneShow},
      {{"scene", "delete"}, "SCENE_ID", "unload a scene", SceneDelete},
      {{"mission", "compile"},
       "SCENE_ID FORMULA [--syntax S] [--aliases p1=..,..] [--id ID] [--json]",
       "compile an LTL formula to an automaton (no LLM)",
       MissionCompile},
      {{"mission", "translate"},
       "SCENE_ID TEXT | --scene S --text T [--id ID] [--json]",
       "translate natural language with the LLM (prints every attempt and the checker's verdict)",
       MissionTranslate},
      {{"guidance"},
       "SCENE_ID MISSION_ID | --scene S --mission M [--import llm_heuristic.yaml [--automaton A.aut] "
       "[--aliases p1=..]] [--yaml] [--json]",
       "generate the LLM heuristic guides for a mission (or import a reference table)",
       Guidance},
      {{"stats"}, "", "the server's counters", Stats},
  };
}

}  // namespace sgplan::cli
