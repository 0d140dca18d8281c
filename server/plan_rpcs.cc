// ScenePlanner: Plan — validates the request and the caller's quota, then hands the call to a PlanCall
// (plan_call.h) on its own planner thread, behind a PlanStreamReactor that streams the improved solutions and
// ends with OPTIMAL / TIME_LIMIT / CANCELLED / INFEASIBLE.
#include <cmath>
#include <memory>

#include "absl/strings/str_cat.h"
#include "core/common/status_context.h"
#include "core/common/status_macros.h"
#include "core/plan/start_cell.h"
#include "core/plan/start_position.h"
#include "server/auth_tokens.h"
#include "server/enum_fields.h"
#include "server/forwarded_peer.h"
#include "server/grpc_status.h"
#include "server/mission_walks.h"
#include "server/plan_call.h"
#include "server/plan_stream.h"
#include "server/scene_planner_service.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// A stream that ends at once with an error (request rejected before planning).
class RejectedStream final : public grpc::ServerWriteReactor<v1::PlanUpdate> {
 public:
  explicit RejectedStream(const absl::Status& status) { Finish(ToGrpcStatus(status)); }
  void OnDone() override { delete this; }
};

absl::StatusOr<scene::NodeIndex> ResolveStart(const scene::SceneGraph& graph, const v1::PlanRequest& request,
                                              double max_start_distance_m) {
  switch (request.start_case()) {
    case v1::PlanRequest::kStartNode:
      if (request.start_node() >= graph.num_nodes()) {
        return absl::InvalidArgumentError(absl::StrCat("PlanRequest.start_node ", request.start_node(),
                                                       " is not a node (the scene has ", graph.num_nodes(), ")"));
      }
      return static_cast<scene::NodeIndex>(request.start_node());
    case v1::PlanRequest::kStartCell: {
      const v1::GridCell& cell = request.start_cell();
      if (cell.floor() < 0) return absl::InvalidArgumentError("PlanRequest.start_cell.floor is negative");
      absl::StatusOr<scene::NodeIndex> node =
          plan::ResolveStartCell(graph, cell.row(), cell.col(), static_cast<uint64_t>(cell.floor()));
      if (!node.ok()) return common::WithContext("PlanRequest.start_cell", node.status());
      return node;
    }
    case v1::PlanRequest::kStartPosition: {
      const v1::Point& p = request.start_position();
      absl::StatusOr<scene::NodeIndex> node = plan::ResolveStartPosition(
          graph, Eigen::Vector3d(p.x(), p.y(), p.z()), max_start_distance_m, "--max-start-distance-m");
      if (!node.ok()) return common::WithContext("PlanRequest.start_position", node.status());
      return node;
    }
    default:
      return absl::InvalidArgumentError(
          "PlanRequest.start: set start_node, start_cell or start_position (or progress.travelled)");
  }
}

// "token:<digest>" of the call's bearer token (already checked by the credentials), "" without one: the
// token itself goes no further than this.
std::string AuthenticatedId(const grpc::CallbackServerContext& context, bool auth_on) {
  if (!auth_on) return "";
  const auto& metadata = context.client_metadata();
  auto it = metadata.find("authorization");
  if (it == metadata.end()) return "";
  return ClientIdOfAuthorization(absl::string_view(it->second.data(), it->second.size()));
}

// The request's own fields, before anything is looked up: its time limit (within the server's cap) and config.
absl::Status CheckPlanRequest(const v1::PlanRequest& request, double max_plan_seconds) {
  if (!std::isfinite(request.time_limit_s()) || request.time_limit_s() < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("PlanRequest.time_limit_s = ", request.time_limit_s(), " must be >= 0 (0 = until optimal)"));
  }
  SGPLAN_RETURN_IF_ERROR(CheckEnumField(request.config(), "PlanRequest.config"));
  if (request.time_limit_s() > max_plan_seconds) {
    return absl::InvalidArgumentError(absl::StrCat("PlanRequest.time_limit_s = ", request.time_limit_s(),
                                                   " exceeds the server's cap of ", max_plan_seconds,
                                                   " s (--max-plan-seconds)"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<PlanTarget> ScenePlannerService::ResolvePlanTarget(const v1::PlanRequest& request,
                                                                  const common::Interrupt* stop) {
  SGPLAN_ASSIGN_OR_RETURN(auto found, FindMission(request.scene_id(), request.mission_id(), "PlanRequest", stop));
  PlanTarget target;
  target.scene = std::move(found.first);
  target.mission = std::move(found.second);
  // A travelled path may stand for the start: the plan goes on from its last node.
  const bool start_given = request.start_case() != v1::PlanRequest::START_NOT_SET;
  const bool travelled = request.progress().progress_case() == v1::MissionProgress::kTravelled;
  if (start_given || !travelled) {
    SGPLAN_ASSIGN_OR_RETURN(target.from, ResolveStart(*target.scene->graph, request, config_.max_start_distance_m));
  }
  SGPLAN_RETURN_IF_ERROR(ApplyMissionProgress(request, start_given, &target));
  if (target.scene->edits != nullptr && target.scene->edits->blocked(target.from)) {
    return absl::FailedPreconditionError(absl::StrCat("the start node ", target.from, " is blocked in version ",
                                                      target.scene->version, " of scene '", request.scene_id(),
                                                      "' (UpdateScene); unblock it or start elsewhere"));
  }
  return target;
}

grpc::ServerWriteReactor<v1::PlanUpdate>* ScenePlannerService::Plan(grpc::CallbackServerContext* context,
                                                                    const v1::PlanRequest* request) {
  const RpcCall call{"Plan", next_request_id_.fetch_add(1), EffectivePeer(*context, forwarding_secret_), absl::Now()};
  // With a registry, finding the scene and mission may mean rebuilding them (seconds): the plan's own thread does
  // that, before it asks for a slot. Without one they are looked up now, and a bad request starts no thread.
  std::optional<PlanTarget> target;
  absl::Status valid;
  if (registry_ == nullptr) {
    absl::StatusOr<PlanTarget> found = ResolvePlanTarget(*request, nullptr);
    valid = found.status();
    if (found.ok()) target = *std::move(found);
  }
  if (valid.ok()) valid = CheckPlanRequest(*request, config_.max_plan_seconds);
  const std::string client =
      ClientKeyOf(AuthenticatedId(*context, AuthEnabled(config_)), EffectivePeer(*context, forwarding_secret_));
  absl::StatusOr<ClientQuota::Ticket> ticket =
      valid.ok() ? client_quota_.Acquire(client) : absl::StatusOr<ClientQuota::Ticket>(valid);
  if (!ticket.ok()) {
    if (absl::IsResourceExhausted(ticket.status())) metrics_.plans_refused.fetch_add(1);
    metrics_.CountCall("Plan", ticket.status(), call.start);
    LogRpc(LogLevel::kInfo, call, ticket.status(), {{"client", client}});
    return new RejectedStream(ticket.status());
  }
  PlanCallServices services{
      config_, plan_admission_, metrics_, shutting_down_,
      [this](const v1::PlanRequest& r, const common::Interrupt* stop) { return ResolvePlanTarget(r, stop); }};
  // Shared: the reactor's body is a copyable std::function.
  auto plan_call =
      std::make_shared<PlanCall>(std::move(services), call, client, *request, absl::FromChrono(context->deadline()),
                                 std::move(target), *std::move(ticket));
  return new PlanStreamReactor([plan_call](PlanSink& sink) { return plan_call->Run(sink); }, &shutting_down_);
}

}  // namespace sgplan::server
