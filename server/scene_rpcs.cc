// ScenePlanner: LoadScene, ListScenes, GetScene, DeleteScene, GetStats; and the call plumbing shared by all RPCs.
#include <malloc.h>

#include <cmath>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/confined_files.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "core/scene/grid_import.h"
#include "core/scene/native_format.h"
#include "core/scene/scene_loader.h"
#include "server/data_roots.h"
#include "server/enum_fields.h"
#include "server/forwarded_peer.h"
#include "server/grpc_status.h"
#include "server/llm_service_state.h"
#include "server/log.h"
#include "server/not_found.h"
#include "server/request_limits.h"
#include "server/rpc_log.h"
#include "server/scene_planner_service.h"
#include "server/scene_sources.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

constexpr size_t kMaxSceneIdLength = 128;
constexpr size_t kMaxPathBytes = 4096;  // PATH_MAX

}  // namespace

absl::Status CheckRequestId(absl::string_view id, absl::string_view field) {
  if (id.size() > kMaxSceneIdLength) {
    return absl::InvalidArgumentError(absl::StrCat(field, " is longer than ", kMaxSceneIdLength, " characters"));
  }
  for (char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, " '", id, "' may contain only letters, digits, '-', '_' and '.'"));
    }
  }
  return absl::OkStatus();
}

namespace {

absl::Status CheckDistance(double value, absl::string_view field) {
  if (!std::isfinite(value) || value < 0 || value > 100) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " = ", value, " is not a distance in metres in [0, 100] (0 = default)"));
  }
  return absl::OkStatus();
}

}  // namespace

void FillSceneInfo(const SceneEntry& entry, bool with_hierarchy, UpdatesListed updates, v1::SceneInfo* info) {
  const scene::SceneGraph& graph = *entry.graph;
  info->set_scene_id(entry.scene_id);
  info->set_digest(entry.digest);
  info->set_num_nodes(graph.num_nodes());
  info->set_num_edges(graph.num_edges());
  info->set_num_floors(static_cast<uint32_t>(graph.floors().size()));
  info->set_num_rooms(static_cast<uint32_t>(graph.rooms().size()));
  info->set_num_objects(static_cast<uint32_t>(graph.objects().size()));
  if (with_hierarchy) info->set_attribute_hierarchy_yaml(entry.hierarchy.yaml);
  info->set_memory_bytes(entry.memory_bytes);
  info->set_load_seconds(entry.load_seconds);
  info->set_hierarchy_tokens(entry.hierarchy.approx_tokens);
  info->set_version(entry.version);
  if (updates == UpdatesListed::kAll) {
    for (const auto& update : entry.updates) *info->add_updates() = *update;
  } else if (updates == UpdatesListed::kLast && !entry.updates.empty()) {
    *info->add_updates() = *entry.updates.back();
  }
  info->set_loaded_digest(entry.loaded_digest);
}

namespace {

bool StoppedByAnotherCall(const absl::Status& status, const common::Interrupt* interrupt) {
  return (absl::IsCancelled(status) || absl::IsDeadlineExceeded(status)) && interrupt != nullptr &&
         !interrupt->Stopped();
}

// The checks of a LoadSceneRequest that come before its source is looked at.
absl::Status CheckLoadSceneRequest(const v1::LoadSceneRequest& request) {
  SGPLAN_RETURN_IF_ERROR(CheckRequestId(request.scene_id(), "LoadSceneRequest.scene_id"));
  SGPLAN_RETURN_IF_ERROR(CheckEnumField(request.format(), "LoadSceneRequest.format"));
  SGPLAN_RETURN_IF_ERROR(CheckDistance(request.robot_radius(), "LoadSceneRequest.robot_radius"));
  SGPLAN_RETURN_IF_ERROR(CheckDistance(request.object_reach_distance(), "LoadSceneRequest.object_reach_distance"));
  return absl::OkStatus();
}

// The grid import's options: the request's distances where set, the server's limits.
scene::GridImportOptions GridImportOptionsFor(const v1::LoadSceneRequest& request, const ServerConfig& config,
                                              const common::Interrupt* interrupt) {
  scene::GridImportOptions grid_options;
  if (request.robot_radius() > 0) grid_options.robot_radius = request.robot_radius();
  if (request.object_reach_distance() > 0) grid_options.default_reach_distance = request.object_reach_distance();
  // Every file the import reads is confined to the data roots as the request's own path is.
  grid_options.files = SceneFileAccessOf(config);
  grid_options.yaml = YamlLimitsOf(config);
  grid_options.limits = SceneSizeLimitsOf(config);
  grid_options.interrupt = interrupt;
  return grid_options;
}

// The scene in the file at `path` (resolved under the data roots), read as `format`.
absl::StatusOr<scene::SceneGraph> ImportSceneFile(const v1::LoadSceneRequest& request, const std::string& path,
                                                  v1::SceneFormat format, const scene::GridImportOptions& grid_options,
                                                  const ServerConfig& config, const common::Interrupt* interrupt) {
  if (format == v1::REFERENCE_GRID) return scene::ImportReferenceGrid(path, grid_options);
  if (format == v1::SPARK_DSG_JSON) {
    SGPLAN_ASSIGN_OR_RETURN(scene::SparkDsgImportOptions options, SparkDsgOptions(request, config));
    options.files = grid_options.files;
    options.interrupt = interrupt;
    return LoadSparkDsgPath(path, options);
  }
  SGPLAN_ASSIGN_OR_RETURN(const std::string bytes,
                          common::ReadRegularFile(path, grid_options.files, "LoadSceneRequest.path", interrupt));
  absl::StatusOr<scene::SceneGraph> graph = scene::ParseScene(
      bytes, format == v1::NATIVE_JSON ? scene::NativeEncoding::kJson : scene::NativeEncoding::kBinary, request.path());
  if (!graph.ok() || request.object_reach_distance() <= 0) return graph;
  v1::SceneGraph message;
  scene::ToProto(*graph, &message);
  message.set_default_reach_distance(request.object_reach_distance());
  return scene::FromProto(message);
}

}  // namespace

ScenePlannerService::ScenePlannerService(const ServerConfig& config, std::unique_ptr<LlmServiceState> llm,
                                         std::unique_ptr<WorkflowRegistry> registry)
    : config_(config),
      planner_memory_(config.planner_memory_budget_bytes, config.heuristic_table_budget_bytes,
                      config.level_field_budget_bytes),
      scenes_(config.scene_memory_budget_bytes, &planner_memory_),
      plan_admission_(config.max_plans, config.max_queued_plans),
      client_quota_(static_cast<uint32_t>(config.max_plans_per_client)),
      llm_(std::move(llm)),
      registry_(std::move(registry)),
      workers_(static_cast<int>(config.worker_threads), /*max_queued=*/256) {}

ScenePlannerService::~ScenePlannerService() = default;

grpc::ServerUnaryReactor* ScenePlannerService::Answer(grpc::CallbackServerContext* context, const char* method,
                                                      const absl::Status& status, absl::Time start) {
  metrics_.CountCall(method, status, start);
  LogRpc(status.ok() ? LogLevel::kDebug : LogLevel::kInfo,
         RpcCall{method, next_request_id_.fetch_add(1), EffectivePeer(*context, forwarding_secret_), start}, status);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(ToGrpcStatus(status));
  return reactor;
}

grpc::ServerUnaryReactor* ScenePlannerService::Offload(grpc::CallbackServerContext* context, const char* method,
                                                       std::function<absl::Status()> work) {
  return Offload(context, method, [work = std::move(work)](const CallCancellation&) { return work(); });
}

grpc::ServerUnaryReactor* ScenePlannerService::Offload(grpc::CallbackServerContext* context, const char* method,
                                                       std::function<absl::Status(const CallCancellation&)> work) {
  const RpcCall call_id{method, next_request_id_.fetch_add(1), EffectivePeer(*context, forwarding_secret_),
                        absl::Now()};
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  const bool queued = workers_.TrySubmit([this, context, reactor, call_id, work = std::move(work)] {
    absl::Status status;
    const char* stopped_by = "none";
    {
      // Watches the call only while its work runs; gone (its thread joined) before the call is finished.
      CallCancellation call(context, &shutting_down_);
      status = call.Explain(context->IsCancelled() || shutting_down_.load()
                                ? absl::CancelledError("the call ended before its work started")
                                : work(call));
      if (absl::IsCancelled(status) || absl::IsDeadlineExceeded(status) || absl::IsUnavailable(status)) {
        stopped_by = CallCancellation::CauseName(call.cause());
      }
    }
    metrics_.CountCall(call_id.method, status, call_id.start);
    LogRpc(status.ok() ? LogLevel::kInfo : LogLevel::kWarning, call_id, status, {{"stopped_by", stopped_by}});
    reactor->Finish(ToGrpcStatus(status));
    // Offloaded calls (imports, compiles, translations, renders) leave large temporaries behind; give the freed
    // pages back after answering, as Plan does, or the server keeps each call's peak as its size.
    malloc_trim(0);
  });
  if (!queued) {
    const absl::Status busy = absl::ResourceExhaustedError(
        absl::StrCat("server busy: the work queue is full (--worker-threads ", config_.worker_threads, ")"));
    metrics_.CountCall(method, busy, call_id.start);
    LogRpc(LogLevel::kInfo, call_id, busy, {{"stopped_by", "none"}});
    reactor->Finish(ToGrpcStatus(busy));
  }
  return reactor;
}

absl::Status ScenePlannerService::DoLoadScene(const v1::LoadSceneRequest& request, v1::SceneInfo* response,
                                              const common::Interrupt* interrupt) {
  SGPLAN_RETURN_IF_ERROR(CheckLoadSceneRequest(request));
  absl::StatusOr<std::shared_ptr<const SceneEntry>> entry;
  switch (request.source_case()) {
    case v1::LoadSceneRequest::kScene:
      entry = LoadInlineScene(request);
      break;
    case v1::LoadSceneRequest::kPath:
      entry = LoadScenePath(request, interrupt);
      break;
    case v1::LoadSceneRequest::kFileContent:
      entry =
          scenes_.Load(request.scene_id(), "",
                       WithSceneLimits(config_, FileContentLoader(request, config_), "LoadSceneRequest.file_content"));
      break;
    default:
      return absl::InvalidArgumentError(
          "LoadSceneRequest.source: set 'scene' (inline native), 'file_content' (inline file) or 'path'");
  }
  if (!entry.ok()) return entry.status();
  FillSceneInfo(**entry, /*with_hierarchy=*/false, UpdatesListed::kNone, response);
  FillImportInfo(*(*entry)->graph, /*with_symbols=*/false, response);
  return absl::OkStatus();
}

// LoadSceneRequest.scene: a native scene message, with the request's reach distance when it sets one.
absl::StatusOr<std::shared_ptr<const SceneEntry>> ScenePlannerService::LoadInlineScene(
    const v1::LoadSceneRequest& request) {
  if (request.format() == v1::REFERENCE_GRID || request.format() == v1::SPARK_DSG_JSON) {
    return absl::InvalidArgumentError(absl::StrCat("LoadSceneRequest.format = ", v1::SceneFormat_Name(request.format()),
                                                   " needs LoadSceneRequest.path or file_content (an inline scene "
                                                   "message is native)"));
  }
  const SceneRegistry::Loader load_inline = [&]() -> absl::StatusOr<scene::SceneGraph> {
    return scene::FromProto(request.scene(), request.object_reach_distance());
  };
  return scenes_.Load(request.scene_id(), "", WithSceneLimits(config_, load_inline, "LoadSceneRequest.scene"));
}

// LoadSceneRequest.path: a file under the data roots, deduplicated by its path, format and import options.
absl::StatusOr<std::shared_ptr<const SceneEntry>> ScenePlannerService::LoadScenePath(
    const v1::LoadSceneRequest& request, const common::Interrupt* interrupt) {
  // No longer path can be opened; the bound also keeps the path's echo in later errors short.
  if (request.path().size() > kMaxPathBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("LoadSceneRequest.path has ", request.path().size(), " bytes, over the limit of ", kMaxPathBytes));
  }
  SGPLAN_ASSIGN_OR_RETURN(const std::string path,
                          ResolveUnderDataRoots(request.path(), config_.data_roots, "LoadSceneRequest.path"));
  const scene::GridImportOptions grid_options = GridImportOptionsFor(request, config_, interrupt);
  v1::SceneFormat format = request.format();
  if (format == v1::SCENE_FORMAT_UNSPECIFIED) format = DetectFileFormat(path);
  // Spark-DSG places are filtered by the radius as given (0 keeps all), not by the grid default.
  const double radius = format == v1::SPARK_DSG_JSON ? request.robot_radius() : grid_options.robot_radius;
  const std::string key = absl::StrCat(path, "|", v1::SceneFormat_Name(format), "|r=", radius,
                                       "|reach=", request.object_reach_distance(), LabelSpaceKey(request));
  const SceneRegistry::Loader load_path = [&]() -> absl::StatusOr<scene::SceneGraph> {
    return ImportSceneFile(request, path, format, grid_options, config_, interrupt);
  };
  const SceneRegistry::Loader limited = WithSceneLimits(config_, load_path, "LoadSceneRequest.path");
  absl::StatusOr<std::shared_ptr<const SceneEntry>> entry = scenes_.Load(request.scene_id(), key, limited, interrupt);
  // A concurrent load of the same source shares its result, even when that call's own deadline or cancel
  // stopped it: this call, not stopped, imports for itself.
  if (StoppedByAnotherCall(entry.status(), interrupt)) {
    entry = scenes_.Load(request.scene_id(), key, limited, interrupt);
  }
  return entry;
}

grpc::ServerUnaryReactor* ScenePlannerService::LoadScene(grpc::CallbackServerContext* context,
                                                         const v1::LoadSceneRequest* request, v1::SceneInfo* response) {
  return Offload(context, "LoadScene", [this, request, response](const CallCancellation& call) {
    absl::Status status = DoLoadScene(*request, response, &call.interrupt());
    call.LogIfStopped("LoadScene", status);
    if (status.ok()) status = RecordScene(*request, *response);
    return status;
  });
}

grpc::ServerUnaryReactor* ScenePlannerService::ListScenes(grpc::CallbackServerContext* context,
                                                          const v1::ListScenesRequest*,
                                                          v1::ListScenesResponse* response) {
  const absl::Time start = absl::Now();
  if (registry_ == nullptr) {
    for (const auto& entry : scenes_.List())
      FillSceneInfo(*entry, /*with_hierarchy=*/false, UpdatesListed::kNone, response->add_scenes());
    return Answer(context, "ListScenes", absl::OkStatus(), start);
  }
  // Every replica lists what the registry holds, as the replica that loaded each scene answered.
  absl::StatusOr<std::vector<v1::SceneInfo>> recorded = ListRecordedScenes();
  if (recorded.ok()) {
    for (v1::SceneInfo& info : *recorded) *response->add_scenes() = std::move(info);
  }
  return Answer(context, "ListScenes", recorded.status(), start);
}

grpc::ServerUnaryReactor* ScenePlannerService::GetScene(grpc::CallbackServerContext* context,
                                                        const v1::GetSceneRequest* request, v1::SceneInfo* response) {
  const absl::Time start = absl::Now();
  auto describe = [this, request, response](const common::Interrupt* stop) {
    SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const SceneEntry> entry, FindScene(request->scene_id(), stop));
    FillSceneInfo(*entry, /*with_hierarchy=*/true, UpdatesListed::kAll, response);
    FillImportInfo(*entry->graph, /*with_symbols=*/true, response);
    return absl::OkStatus();
  };
  // With a registry this replica may have to load the scene first: that is worker's work.
  if (registry_ != nullptr) {
    return Offload(context, "GetScene",
                   [describe](const CallCancellation& call) { return describe(&call.interrupt()); });
  }
  return Answer(context, "GetScene", describe(nullptr), start);
}

grpc::ServerUnaryReactor* ScenePlannerService::DeleteScene(grpc::CallbackServerContext* context,
                                                           const v1::DeleteSceneRequest* request,
                                                           v1::DeleteSceneResponse* response) {
  const absl::Time start = absl::Now();
  absl::StatusOr<bool> deleted = ForgetScene(request->scene_id());
  if (!deleted.ok()) return Answer(context, "DeleteScene", deleted.status(), start);
  response->set_deleted(*deleted);
  return Answer(context, "DeleteScene", *deleted ? absl::OkStatus() : SceneNotLoaded(request->scene_id()), start);
}

grpc::ServerUnaryReactor* ScenePlannerService::GetStats(grpc::CallbackServerContext* context,
                                                        const v1::GetStatsRequest*, v1::ServerStats* response) {
  const absl::Time start = absl::Now();
  for (const auto& [method, counts] : metrics_.CallCounts()) FillMethodStats(method, counts, response->add_methods());
  const auto [first_path, optimum] = metrics_.PlanTimes();
  FillHistogram(first_path, response->mutable_plan_first_path_s());
  FillHistogram(optimum, response->mutable_plan_optimum_s());
  response->set_plans_started(metrics_.plans_started.load());
  response->set_plans_refused(metrics_.plans_refused.load());
  response->set_last_plan_stopped_unix_s(metrics_.last_plan_stopped_unix_s.load());
  response->set_last_plan_freed_unix_s(metrics_.last_plan_freed_unix_s.load());
  response->set_plans_finished(metrics_.plans_finished.load());
  response->set_plans_optimal(metrics_.plans_optimal.load());
  response->set_plans_running(plan_admission_.running());
  response->set_plans_queued(plan_admission_.queued());
  response->set_expansions(metrics_.expansions.load());
  response->set_llm_requests(metrics_.llm_requests.load());
  response->set_llm_cache_hits(metrics_.llm_cache_hits.load());
  if (llm_ != nullptr) FillLlmStats(*llm_, response);
  const auto scenes = scenes_.List();
  response->set_scenes_loaded(static_cast<uint32_t>(scenes.size()));
  response->set_scene_memory_bytes(scenes_.memory_bytes());
  const PlannerMemory::Stats planners = planner_memory_.stats();
  response->set_planner_memory_bytes(planners.idle_bytes + planners.in_use_bytes);
  response->set_planner_memory_budget_bytes(planners.budget_bytes);
  response->set_planners_idle(planners.idle);
  response->set_planners_in_use(planners.in_use);
  response->set_planners_evicted(planners.evicted);
  response->set_planner_bytes_evicted(planners.evicted_bytes);
  response->set_missions_compiled(planners.missions);
  response->set_mission_memory_bytes(planners.mission_bytes);
  response->set_missions_evicted(planners.missions_evicted);
  response->set_mission_bytes_evicted(planners.mission_bytes_evicted);
  response->set_uptime_s(absl::ToDoubleSeconds(absl::Now() - started_));
  response->set_log_lines_dropped(LogLinesDropped());
  return Answer(context, "GetStats", absl::OkStatus(), start);
}

}  // namespace sgplan::server
