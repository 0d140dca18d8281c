// UpdateScene: a new version of a loaded scene (scene_versions.h), recorded for the other replicas and put in
// place of the current one; plans running on the current version finish on it.
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "core/common/status_macros.h"
#include "server/scene_planner_service.h"
#include "server/scene_versions.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

constexpr size_t kMaxNoteBytes = 1024;

absl::Status CheckUpdateRequest(const v1::UpdateSceneRequest& request) {
  if (request.scene_id().empty()) return absl::InvalidArgumentError("scene_id is empty");
  SGPLAN_RETURN_IF_ERROR(CheckRequestId(request.scene_id(), "scene_id"));
  if (request.note().size() > kMaxNoteBytes) {
    return absl::InvalidArgumentError(absl::StrCat("note is longer than ", kMaxNoteBytes, " bytes"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ScenePlannerService::DoUpdateScene(const v1::UpdateSceneRequest& request, v1::SceneInfo* response,
                                                const common::Interrupt& stop) {
  SGPLAN_RETURN_IF_ERROR(CheckUpdateRequest(request));
  absl::MutexLock lock(&UpdateLockOf(request.scene_id()));
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<const SceneEntry> current, FindScene(request.scene_id(), &stop));
  if (request.has_expected_version() && request.expected_version() != current->version) {
    return absl::AbortedError(absl::StrCat("scene '", request.scene_id(), "' is at version ", current->version,
                                           ", not the expected_version ", request.expected_version()));
  }
  SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<SceneEntry> next,
                          NextSceneVersion(*current, request, scenes_.planner_memory()));
  SGPLAN_RETURN_IF_ERROR(RecordSceneUpdate(*current, *next));
  SGPLAN_RETURN_IF_ERROR(scenes_.Replace(*current, next));
  FillSceneInfo(*next, /*with_hierarchy=*/false, UpdatesListed::kLast, response);
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* ScenePlannerService::UpdateScene(grpc::CallbackServerContext* context,
                                                           const v1::UpdateSceneRequest* request,
                                                           v1::SceneInfo* response) {
  return Offload(context, "UpdateScene", [this, request, response](const CallCancellation& call) {
    return DoUpdateScene(*request, response, call.interrupt());
  });
}

}  // namespace sgplan::server
