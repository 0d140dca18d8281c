// The sgplan.v1.ScenePlanner gRPC service: a thin layer that maps requests onto the core planner and the LLM
// client. Per-call state lives with each call (a Plan call's in its PlanCall, plan_call.h, run behind its
// PlanStreamReactor, plan_stream.h); state shared between calls — the scene registry with its missions, the plan
// admission pool, the worker pool and the counters — lives here.
// Implementations are split by concern: scene_rpcs.cc, mission_rpcs.cc, plan_rpcs.cc (with plan_call.cc),
// path_rpcs.cc, llm_rpcs.cc and registry_rpcs.cc (the shared workflow registry that lets every replica answer every
// call).
#ifndef SGPLAN_SERVER_SCENE_PLANNER_SERVICE_H_
#define SGPLAN_SERVER_SCENE_PLANNER_SERVICE_H_

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/hash/hash.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/common/interrupt.h"
#include "llm_client/cancellation.h"
#include "server/admission.h"
#include "server/call_cancellation.h"
#include "server/client_quota.h"
#include "server/metrics.h"
#include "server/plan_call.h"
#include "server/planner_memory.h"
#include "server/replica_generations.h"
#include "server/scene_registry.h"
#include "server/server_config.h"
#include "server/worker_pool.h"
#include "server/workflow_registry.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"

namespace sgplan::server {

class LlmServiceState;

// Letters, digits, '-', '_', '.', at most 128 characters (scene and mission ids).
absl::Status CheckRequestId(absl::string_view id, absl::string_view field);
// Which of a scene's updates a SceneInfo lists: GetScene all of them, UpdateScene the one it applied, LoadScene,
// ListScenes and the registry's record none (a robot may send thousands; every version's answer would carry them).
enum class UpdatesListed { kNone, kLast, kAll };
// What LoadScene, GetScene (with the hierarchy), UpdateScene and ListScenes answer of a scene.
void FillSceneInfo(const SceneEntry& entry, bool with_hierarchy, UpdatesListed updates, sgplan::v1::SceneInfo* info);

class ScenePlannerService final : public sgplan::v1::ScenePlanner::CallbackService {
 public:
  // `llm` null: no endpoint configured, TranslateMission/GenerateGuidance answer FAILED_PRECONDITION. `registry`
  // null: scenes and missions live in this process only.
  explicit ScenePlannerService(const ServerConfig& config, std::unique_ptr<LlmServiceState> llm = nullptr,
                               std::unique_ptr<WorkflowRegistry> registry = nullptr);
  ~ScenePlannerService() override;

  // Raised at shutdown: running plans stop at once (CANCELLED) so the server can drain.
  void CancelAll() { shutting_down_.store(true); }
  // Calls that carry `secret` (the HTTP door's, forwarded_peer.h) are logged and counted per client by the peer
  // they forward. Set before the server starts.
  void TrustForwardedPeers(std::string secret) { forwarding_secret_ = std::move(secret); }

  grpc::ServerUnaryReactor* LoadScene(grpc::CallbackServerContext* context, const sgplan::v1::LoadSceneRequest* request,
                                      sgplan::v1::SceneInfo* response) override;
  grpc::ServerUnaryReactor* ListScenes(grpc::CallbackServerContext* context,
                                       const sgplan::v1::ListScenesRequest* request,
                                       sgplan::v1::ListScenesResponse* response) override;
  grpc::ServerUnaryReactor* GetScene(grpc::CallbackServerContext* context, const sgplan::v1::GetSceneRequest* request,
                                     sgplan::v1::SceneInfo* response) override;
  grpc::ServerUnaryReactor* DeleteScene(grpc::CallbackServerContext* context,
                                        const sgplan::v1::DeleteSceneRequest* request,
                                        sgplan::v1::DeleteSceneResponse* response) override;
  grpc::ServerUnaryReactor* CompileMission(grpc::CallbackServerContext* context,
                                           const sgplan::v1::CompileMissionRequest* request,
                                           sgplan::v1::Mission* response) override;
  grpc::ServerUnaryReactor* TranslateMission(grpc::CallbackServerContext* context,
                                             const sgplan::v1::TranslateMissionRequest* request,
                                             sgplan::v1::Mission* response) override;
  grpc::ServerUnaryReactor* GenerateGuidance(grpc::CallbackServerContext* context,
                                             const sgplan::v1::GenerateGuidanceRequest* request,
                                             sgplan::v1::Guidance* response) override;
  grpc::ServerWriteReactor<sgplan::v1::PlanUpdate>* Plan(grpc::CallbackServerContext* context,
                                                         const sgplan::v1::PlanRequest* request) override;
  grpc::ServerUnaryReactor* ValidatePath(grpc::CallbackServerContext* context,
                                         const sgplan::v1::ValidatePathRequest* request,
                                         sgplan::v1::ValidatePathResponse* response) override;
  grpc::ServerUnaryReactor* RenderPlan(grpc::CallbackServerContext* context,
                                       const sgplan::v1::RenderPlanRequest* request,
                                       sgplan::v1::RenderPlanResponse* response) override;
  grpc::ServerUnaryReactor* GetStats(grpc::CallbackServerContext* context, const sgplan::v1::GetStatsRequest* request,
                                     sgplan::v1::ServerStats* response) override;
  grpc::ServerUnaryReactor* UpdateScene(grpc::CallbackServerContext* context,
                                        const sgplan::v1::UpdateSceneRequest* request,
                                        sgplan::v1::SceneInfo* response) override;
  grpc::ServerUnaryReactor* GetSceneMap(grpc::CallbackServerContext* context,
                                        const sgplan::v1::GetSceneMapRequest* request,
                                        sgplan::v1::SceneMap* response) override;  // scene_map_rpcs.cc

 private:
  // Runs `work` on the worker pool and finishes the call with its status; logs and counts the call, with what
  // stopped it. `work` gets the call's stop (its deadline, the client's cancellation, the server's shutdown).
  grpc::ServerUnaryReactor* Offload(grpc::CallbackServerContext* context, const char* method,
                                    std::function<absl::Status(const CallCancellation& call)> work);
  grpc::ServerUnaryReactor* Offload(grpc::CallbackServerContext* context, const char* method,
                                    std::function<absl::Status()> work);
  // Finishes at once (cheap calls), logging and counting like Offload.
  grpc::ServerUnaryReactor* Answer(grpc::CallbackServerContext* context, const char* method, const absl::Status& status,
                                   absl::Time start);

  // `interrupt` (the call's deadline and cancellation) is polled through the import.
  absl::Status DoLoadScene(const sgplan::v1::LoadSceneRequest& request, sgplan::v1::SceneInfo* response,
                           const common::Interrupt* interrupt);
  // DoLoadScene's sources: an inline scene message, and a file under the data roots.
  absl::StatusOr<std::shared_ptr<const SceneEntry>> LoadInlineScene(const sgplan::v1::LoadSceneRequest& request);
  absl::StatusOr<std::shared_ptr<const SceneEntry>> LoadScenePath(const sgplan::v1::LoadSceneRequest& request,
                                                                  const common::Interrupt* interrupt);
  // registry_rpcs.cc. The scene (and mission) of a request, as the registry has them when there is one: this
  // replica's copy when current, else rebuilt from the record (`stop`, may be null, bounds the rebuild).
  // NOT_FOUND naming whichever is missing; UNAVAILABLE when the registry cannot be reached.
  absl::StatusOr<std::shared_ptr<const SceneEntry>> FindScene(const std::string& scene_id,
                                                              const common::Interrupt* stop);
  absl::StatusOr<std::pair<std::shared_ptr<const SceneEntry>, std::shared_ptr<const MissionEntry>>> FindMission(
      const std::string& scene_id, const std::string& mission_id, absl::string_view request_name,
      const common::Interrupt* stop);
  absl::StatusOr<std::shared_ptr<const SceneEntry>> SceneFromRecord(
      const std::string& scene_id, const std::optional<sgplan::v1::SceneRecord>& record, const common::Interrupt* stop);
  absl::StatusOr<std::shared_ptr<const SceneEntry>> RebuildScene(const sgplan::v1::SceneRecord& record, bool stale_copy,
                                                                 const common::Interrupt* stop);
  absl::StatusOr<std::shared_ptr<const MissionEntry>> RebuildMission(const SceneEntry& scene,
                                                                     const sgplan::v1::MissionRecord& record,
                                                                     const common::Interrupt* stop);
  absl::Status RefreshGuide(const SceneEntry& scene, const MissionEntry& mission, const common::Interrupt* stop);
  // A plan's scene, mission and start node (plan_rpcs.cc).
  absl::StatusOr<PlanTarget> ResolvePlanTarget(const sgplan::v1::PlanRequest& request, const common::Interrupt* stop);
  // Recording what a call created (no-ops without a registry). A scene id the registry holds with another digest
  // is ALREADY_EXISTS.
  absl::Status RecordScene(const sgplan::v1::LoadSceneRequest& request, const sgplan::v1::SceneInfo& info);
  absl::Status StoreMission(const SceneEntry& scene, std::shared_ptr<MissionEntry> mission);
  // UpdateScene's new version `next` of `current` in the registry, conditional on `current` being its version there.
  absl::Status RecordSceneUpdate(const SceneEntry& current, const SceneEntry& next);
  // `local` brought to the record's version by replaying the updates it lists (registry_rpcs.cc).
  absl::StatusOr<std::shared_ptr<const SceneEntry>> CatchUpWithRecord(std::shared_ptr<const SceneEntry> local,
                                                                      const sgplan::v1::SceneRecord& record);
  // scene_update_rpcs.cc: validates, makes the next version, records it and puts it in place.
  absl::Status DoUpdateScene(const sgplan::v1::UpdateSceneRequest& request, sgplan::v1::SceneInfo* response,
                             const common::Interrupt& stop);
  // A client's mission (CompileMission's, or TranslateMission's translated formula) compiled for `scene` within the
  // server's limits (formula size, automaton states), not yet stored: the caller may add to its reply first.
  absl::StatusOr<std::shared_ptr<MissionEntry>> CompileWithinLimits(const SceneEntry& scene, MissionSpec spec);
  absl::Status RecordGuide(const SceneEntry& scene, const MissionEntry& mission, const guide::GuideTable& table);
  // DeleteScene: here and in the registry; whether either held it.
  absl::StatusOr<bool> ForgetScene(const std::string& scene_id);
  absl::StatusOr<std::vector<sgplan::v1::SceneInfo>> ListRecordedScenes();

  absl::Status DoValidatePath(const sgplan::v1::ValidatePathRequest& request,
                              sgplan::v1::ValidatePathResponse* response, const common::Interrupt& stop);
  absl::Status DoRenderPlan(const sgplan::v1::RenderPlanRequest& request, sgplan::v1::RenderPlanResponse* response,
                            const common::Interrupt& stop);
  absl::Status DoCompileMission(const sgplan::v1::CompileMissionRequest& request, sgplan::v1::Mission* response,
                                const common::Interrupt& stop);
  absl::Status DoTranslateMission(const sgplan::v1::TranslateMissionRequest& request, sgplan::v1::Mission* response,
                                  const CallCancellation& call);
  // `interrupt` (the call's deadline and cancellation) is polled through a reference guide's import.
  absl::Status DoGenerateGuidance(const sgplan::v1::GenerateGuidanceRequest& request, sgplan::v1::Guidance* response,
                                  const llm::CancellationToken* cancel, const common::Interrupt* interrupt);

  const ServerConfig& config_;
  const absl::Time started_ = absl::Now();
  std::atomic<bool> shutting_down_{false};
  std::atomic<uint64_t> next_request_id_{1};
  std::string forwarding_secret_;  // empty: no call's forwarded peer is believed
  PlannerMemory planner_memory_;   // before the scenes: their missions' planners give their counts back to it
  SceneRegistry scenes_;
  Admission plan_admission_;
  ClientQuota client_quota_;
  Metrics metrics_;
  std::unique_ptr<LlmServiceState> llm_;
  const std::unique_ptr<WorkflowRegistry> registry_;
  ReplicaGenerations generations_;
  absl::Mutex rebuild_mutex_;  // one rebuild from the registry at a time (registry_rpcs.cc)
  // One UpdateScene per scene at a time, so its versions follow each other; scenes share a lock only when their
  // ids hash to the same one of these (a bounded set: nothing to clean up when scenes go).
  std::array<absl::Mutex, 64> update_locks_;
  absl::Mutex& UpdateLockOf(const std::string& scene_id) {
    return update_locks_[absl::HashOf(scene_id) % update_locks_.size()];
  }
  WorkerPool workers_;  // last: joined first on destruction, while the rest still exists
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SCENE_PLANNER_SERVICE_H_
