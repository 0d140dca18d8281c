// ScenePlanner and the shared workflow registry (workflow_registry.h): recording what clients create, and finding
// a call's scene and mission as the registry has them — this replica's own copy when it is current, else rebuilt
// from the record (the same digest, the same automaton) and kept in this replica's caches. Without a registry the
// lookups are this replica's own, as for a single process.
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "core/common/status_context.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "core/common/wait_polling.h"
#include "core/guide/guide_yaml.h"
#include "server/guide_import.h"
#include "server/log.h"
#include "server/not_found.h"
#include "server/request_limits.h"
#include "server/scene_planner_service.h"
#include "server/scene_versions.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

absl::Status RegistryError(const WorkflowRegistry& registry, const absl::Status& status) {
  if (absl::IsDataLoss(status) || absl::IsAborted(status)) return status;
  return absl::UnavailableError(
      absl::StrCat("the workflow registry ", registry.Describe(), " cannot be reached: ", status.message()));
}

void LogRebuilt(absl::string_view kind, const std::string& scene_id, const std::string& mission_id, absl::Time start) {
  Log(LogLevel::kInfo, "rebuilt from the registry",
      {{"kind", std::string(kind)},
       {"scene", scene_id},
       {"mission", mission_id},
       {"ms", absl::StrCat(absl::ToDoubleMilliseconds(absl::Now() - start))}});
}

// Rebuilds run one at a time on a replica, so that two calls needing the same stale scene or mission neither build
// it twice nor delete each other's fresh copy. A waiting call gives up when its own stop fires.
class RebuildTurn {
 public:
  RebuildTurn(absl::Mutex& mutex, const common::Interrupt* stop) : mutex_(mutex) {
    auto try_lock = [this](absl::Duration period) {
      if (mutex_.TryLock()) return true;
      absl::SleepFor(period);
      return false;
    };
    status_ = common::WaitPolling(stop, try_lock, "waiting for another call's rebuild", "rebuild from the registry");
    held_ = status_.ok();
  }
  ~RebuildTurn() {
    if (held_) mutex_.Unlock();
  }
  RebuildTurn(const RebuildTurn&) = delete;
  RebuildTurn& operator=(const RebuildTurn&) = delete;
  const absl::Status& status() const { return status_; }

 private:
  absl::Mutex& mutex_;
  bool held_ = false;
  absl::Status status_;
};

}  // namespace

absl::StatusOr<std::shared_ptr<const SceneEntry>> ScenePlannerService::FindScene(const std::string& scene_id,
                                                                                 const common::Interrupt* stop) {
  if (registry_ == nullptr) return scenes_.Get(scene_id);
  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find(scene_id, "");
  if (!found.ok()) return RegistryError(*registry_, found.status());
  return SceneFromRecord(scene_id, found->scene, stop);
}

absl::StatusOr<std::shared_ptr<const SceneEntry>> ScenePlannerService::SceneFromRecord(
    const std::string& scene_id, const std::optional<v1::SceneRecord>& record, const common::Interrupt* stop) {
  if (!record.has_value()) {
    // Deleted through another replica: this one's copy goes too.
    if (scenes_.Delete(scene_id)) Log(LogLevel::kInfo, "scene dropped: not in the registry", {{"scene", scene_id}});
    generations_.ForgetScene(scene_id);
    return SceneNotLoaded(scene_id);
  }
  absl::StatusOr<std::shared_ptr<const SceneEntry>> local = scenes_.Get(scene_id);
  const auto same_load = [&] { return local.ok() && generations_.Scene(scene_id) == record->generation(); };
  if (same_load() && (*local)->version == record->info().version()) return local;
  const RebuildTurn turn(rebuild_mutex_, stop);
  SGPLAN_RETURN_IF_ERROR(turn.status());
  local = scenes_.Get(scene_id);  // another call may have rebuilt it while this one waited
  if (same_load() && (*local)->version <= record->info().version()) return CatchUpWithRecord(*local, *record);
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<const SceneEntry> rebuilt,
                          RebuildScene(*record, /*stale_copy=*/local.ok(), stop));
  return CatchUpWithRecord(std::move(rebuilt), *record);
}

absl::StatusOr<std::shared_ptr<const SceneEntry>> ScenePlannerService::CatchUpWithRecord(
    std::shared_ptr<const SceneEntry> local, const v1::SceneRecord& record) {
  if (local->version >= record.info().version()) return local;
  absl::StatusOr<std::vector<v1::SceneUpdate>> updates =
      registry_->FindSceneUpdates(record.scene_id(), local->version, record.info().version() - local->version);
  if (!updates.ok()) return RegistryError(*registry_, updates.status());
  for (const v1::SceneUpdate& update : *updates) {
    SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<SceneEntry> next,
                            ReplaySceneUpdate(*local, update, scenes_.planner_memory()));
    SGPLAN_RETURN_IF_ERROR(scenes_.Replace(*local, next));
    local = std::move(next);
  }
  if (local->digest != record.info().digest()) {  // the list of a later load of the scene
    return absl::AbortedError(absl::StrCat("scene '", record.scene_id(), "': its recorded updates give digest ",
                                           local->digest, " at version ", local->version, ", not the record's ",
                                           record.info().digest(), ": it was loaded again meanwhile; retry"));
  }
  return local;
}

absl::StatusOr<std::shared_ptr<const SceneEntry>> ScenePlannerService::RebuildScene(const v1::SceneRecord& record,
                                                                                    bool stale_copy,
                                                                                    const common::Interrupt* stop) {
  const absl::Time start = absl::Now();
  const std::string& id = record.scene_id();
  if (stale_copy) scenes_.Delete(id);
  absl::StatusOr<std::optional<v1::LoadSceneRequest>> request = registry_->FindSceneRequest(id);
  if (!request.ok()) return RegistryError(*registry_, request.status());
  if (!request->has_value()) return SceneNotLoaded(id);
  v1::SceneInfo info;
  const std::string what = absl::StrCat("loading scene '", id, "' again from the registry's record");
  if (absl::Status s = DoLoadScene(**request, &info, stop); !s.ok()) return common::WithContext(what, s);
  // The record's digest is its version's; the load is checked against the digest the scene was loaded with.
  const std::string& loaded_digest =
      record.info().loaded_digest().empty() ? record.info().digest() : record.info().loaded_digest();
  if (info.digest() != loaded_digest) {
    scenes_.Delete(id);
    return absl::FailedPreconditionError(
        absl::StrCat(what, ": its source now gives digest ", info.digest(), ", not the ", loaded_digest,
                     " it had when it was loaded (the file changed); DeleteScene and LoadScene it again"));
  }
  generations_.SetScene(id, record.generation());
  LogRebuilt("scene", id, "", start);
  return scenes_.Get(id);
}

absl::StatusOr<std::pair<std::shared_ptr<const SceneEntry>, std::shared_ptr<const MissionEntry>>>
ScenePlannerService::FindMission(const std::string& scene_id, const std::string& mission_id,
                                 absl::string_view request_name, const common::Interrupt* stop) {
  if (scene_id.empty()) return absl::InvalidArgumentError(absl::StrCat(request_name, ".scene_id is required"));
  if (mission_id.empty()) return absl::InvalidArgumentError(absl::StrCat(request_name, ".mission_id is required"));
  // No scene or mission has an id these checks refuse; they keep an over-long one out of the NotFound message.
  SGPLAN_RETURN_IF_ERROR(CheckRequestId(scene_id, absl::StrCat(request_name, ".scene_id")));
  SGPLAN_RETURN_IF_ERROR(CheckRequestId(mission_id, absl::StrCat(request_name, ".mission_id")));
  if (registry_ == nullptr) {
    SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<const SceneEntry> scene, scenes_.Get(scene_id));
    SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<const MissionEntry> mission, scene->missions->Get(mission_id, scene_id));
    return std::make_pair(std::move(scene), std::move(mission));
  }
  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find(scene_id, mission_id);
  if (!found.ok()) return RegistryError(*registry_, found.status());
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<const SceneEntry> scene, SceneFromRecord(scene_id, found->scene, stop));
  if (!found->mission.has_value()) {
    return MissionNotCompiled(mission_id, scene_id);
  }
  auto current = [&](const absl::StatusOr<std::shared_ptr<const MissionEntry>>& copy) {
    return copy.ok() && generations_.Mission(scene_id, mission_id) == found->mission->generation() &&
           (found->guide_generation.empty() || generations_.Guide(scene_id, mission_id) == found->guide_generation);
  };
  absl::StatusOr<std::shared_ptr<const MissionEntry>> mission = scene->missions->Get(mission_id, scene_id);
  if (!current(mission)) {
    const RebuildTurn turn(rebuild_mutex_, stop);
    SGPLAN_RETURN_IF_ERROR(turn.status());
    mission = scene->missions->Get(mission_id, scene_id);  // rebuilt by another call meanwhile?
    if (!mission.ok() || generations_.Mission(scene_id, mission_id) != found->mission->generation()) {
      SGPLAN_ASSIGN_OR_RETURN(mission, RebuildMission(*scene, *found->mission, stop));
    }
    if (!found->guide_generation.empty() && generations_.Guide(scene_id, mission_id) != found->guide_generation) {
      SGPLAN_RETURN_IF_ERROR(RefreshGuide(*scene, **mission, stop));
    }
  }
  return std::make_pair(std::move(scene), *std::move(mission));
}

absl::StatusOr<std::shared_ptr<const MissionEntry>> ScenePlannerService::RebuildMission(const SceneEntry& scene,
                                                                                        const v1::MissionRecord& record,
                                                                                        const common::Interrupt* stop) {
  const absl::Time start = absl::Now();
  MissionSpec spec;
  spec.field = absl::StrCat("the registry's record of mission '", record.mission_id(), "'");
  spec.formula = record.formula_infix();
  spec.syntax = ltl::Syntax::kInfix;
  spec.mission_id = record.mission_id();
  spec.max_states = config_.max_automaton_states;
  spec.stop = stop;
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<MissionEntry> mission, CompileMissionForScene(scene, spec));
  if (mission->dfa.num_states() != record.reply().automaton_states()) {
    return absl::InternalError(absl::StrCat(spec.field, " compiled to ", mission->dfa.num_states(),
                                            " automaton states, not the recorded ", record.reply().automaton_states()));
  }
  mission->reply = record.reply();  // what the compiling call answered, translation details included
  std::shared_ptr<const MissionEntry> held = scene.missions->Put(mission);
  generations_.SetMission(scene.scene_id, record.mission_id(), record.generation());
  LogRebuilt("mission", scene.scene_id, record.mission_id(), start);
  return held;
}

absl::Status ScenePlannerService::RefreshGuide(const SceneEntry& scene, const MissionEntry& mission,
                                               const common::Interrupt* stop) {
  const absl::Time start = absl::Now();
  absl::StatusOr<std::optional<v1::GuideRecord>> guide = registry_->FindGuide(scene.scene_id, mission.mission_id);
  if (!guide.ok()) return RegistryError(*registry_, guide.status());
  if (!guide->has_value()) return absl::OkStatus();  // the mission was compiled again meanwhile: no guide
  guide::GuideYamlOptions options;
  options.limits = YamlLimitsOf(config_);
  options.interrupt = stop;
  absl::StatusOr<ImportedGuide> imported =
      ImportReferenceGuide(*scene.graph, mission, (*guide)->guide_yaml(), "", {}, options);
  if (!imported.ok()) {
    return common::WithContext(absl::StrCat("the registry's guide of mission '", mission.mission_id, "'"),
                               imported.status());
  }
  mission.planners.SetGuide(std::make_shared<const guide::GuideTable>(std::move(imported->table)));
  generations_.SetGuide(scene.scene_id, mission.mission_id, (*guide)->generation());
  LogRebuilt("guide", scene.scene_id, mission.mission_id, start);
  return absl::OkStatus();
}

absl::Status ScenePlannerService::RecordScene(const v1::LoadSceneRequest& request, const v1::SceneInfo& info) {
  if (registry_ == nullptr) return absl::OkStatus();
  const std::string& id = info.scene_id();
  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find(id, "");
  if (!found.ok()) return RegistryError(*registry_, found.status());
  if (found->scene.has_value()) {
    const v1::SceneInfo& recorded = found->scene->info();
    if (info.digest() != recorded.digest() && info.digest() != recorded.loaded_digest()) {
      return absl::AlreadyExistsError(
          absl::StrCat("scene_id '", id, "' is loaded (through another replica) with digest ",
                       found->scene->info().digest(), ", not ", info.digest(), "; DeleteScene it first"));
    }
    if (generations_.Scene(id).empty()) generations_.SetScene(id, found->scene->generation());
    return absl::OkStatus();  // the same scene again: its record, missions and guides stay
  }
  v1::SceneRecord record;
  record.set_scene_id(id);
  *record.mutable_info() = info;
  record.set_generation(NewRecordGeneration());
  record.set_loaded_unix_s(absl::ToDoubleSeconds(absl::Now() - absl::UnixEpoch()));
  v1::LoadSceneRequest again = request;
  again.set_scene_id(id);
  if (absl::Status s = registry_->PutScene(record, again); !s.ok()) return RegistryError(*registry_, s);
  generations_.SetScene(id, record.generation());
  return absl::OkStatus();
}

absl::Status ScenePlannerService::StoreMission(const SceneEntry& scene, std::shared_ptr<MissionEntry> mission) {
  if (registry_ != nullptr) {
    v1::MissionRecord record;
    record.set_mission_id(mission->mission_id);
    record.set_generation(NewRecordGeneration());
    record.set_formula_infix(mission->reply.formula_infix());
    *record.mutable_reply() = mission->reply;
    if (absl::Status s = registry_->PutMission(scene.scene_id, record); !s.ok()) {
      return RegistryError(*registry_, s);
    }
    generations_.SetMission(scene.scene_id, mission->mission_id, record.generation());
  }
  scene.missions->Put(std::move(mission));
  return absl::OkStatus();
}

absl::Status ScenePlannerService::RecordGuide(const SceneEntry& scene, const MissionEntry& mission,
                                              const guide::GuideTable& table) {
  if (registry_ == nullptr) return absl::OkStatus();
  v1::GuideRecord record;
  record.set_generation(NewRecordGeneration());
  record.set_guide_yaml(guide::GuideTableToYaml(table));
  if (absl::Status s = registry_->PutGuide(scene.scene_id, mission.mission_id, record); !s.ok()) {
    return RegistryError(*registry_, s);
  }
  generations_.SetGuide(scene.scene_id, mission.mission_id, record.generation());
  return absl::OkStatus();
}

absl::Status ScenePlannerService::RecordSceneUpdate(const SceneEntry& current, const SceneEntry& next) {
  if (registry_ == nullptr) return absl::OkStatus();
  v1::SceneRecord record;
  record.set_scene_id(next.scene_id);
  FillSceneInfo(next, /*with_hierarchy=*/false, UpdatesListed::kNone, record.mutable_info());
  record.set_generation(generations_.Scene(next.scene_id));
  if (absl::Status s = registry_->PutSceneUpdate(record, *next.updates.back(), current.version); !s.ok()) {
    return s.code() == absl::StatusCode::kAborted ? s : RegistryError(*registry_, s);
  }
  return absl::OkStatus();
}

absl::StatusOr<bool> ScenePlannerService::ForgetScene(const std::string& scene_id) {
  bool recorded = false;
  if (registry_ != nullptr) {
    absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find(scene_id, "");
    if (!found.ok()) return RegistryError(*registry_, found.status());
    recorded = found->scene.has_value();
    if (absl::Status s = registry_->DeleteScene(scene_id); !s.ok()) return RegistryError(*registry_, s);
    generations_.ForgetScene(scene_id);
  }
  const bool local = scenes_.Delete(scene_id);
  return recorded || local;
}

absl::StatusOr<std::vector<v1::SceneInfo>> ScenePlannerService::ListRecordedScenes() {
  std::vector<v1::SceneInfo> scenes;
  absl::StatusOr<std::vector<v1::SceneRecord>> records = registry_->ListScenes();
  if (!records.ok()) return RegistryError(*registry_, records.status());
  for (v1::SceneRecord& record : *records) scenes.push_back(std::move(*record.mutable_info()));
  std::sort(scenes.begin(), scenes.end(),
            [](const v1::SceneInfo& a, const v1::SceneInfo& b) { return a.scene_id() < b.scene_id(); });
  return scenes;
}

}  // namespace sgplan::server
