// ScenePlanner: Plan — validates the request, then streams the anytime planner's improved solutions from a
// planner thread (admission-controlled) through a PlanStreamReactor, ending with OPTIMAL / TIME_LIMIT /
// CANCELLED / INFEASIBLE.
#include <malloc.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/status_context.h"
#include "core/plan/start_cell.h"
#include "core/plan/start_position.h"
#include "core/scene/spark_dsg_format.h"
#include "server/auth_tokens.h"
#include "server/enum_fields.h"
#include "server/grpc_status.h"
#include "server/log.h"
#include "server/plan_budget.h"
#include "server/plan_stream.h"
#include "server/scene_planner_service.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// A search that held at least this much has its freed pages trimmed back to the system at once.
constexpr size_t kTrimAfterSearchBytes = size_t{16} << 20;

// A stream that ends at once with an error (request rejected before planning).
class RejectedStream final : public grpc::ServerWriteReactor<v1::PlanUpdate> {
 public:
  explicit RejectedStream(const absl::Status& status) { Finish(ToGrpcStatus(status)); }
  void OnDone() override { delete this; }
};

// A Plan call that ended before planning (refused, or its scene or mission not found), for the log.
void LogPlanRefused(uint64_t request_id, const std::string& peer, const std::string& client,
                    const absl::Status& status) {
  Log(LogLevel::kInfo, "rpc",
      {{"method", "Plan"},
       {"request_id", absl::StrCat(request_id)},
       {"peer", peer},
       {"client", client},
       {"code", absl::StatusCodeToString(status.code())},
       {"error", std::string(status.message())}});
}

// The call's deadline on the steady clock (none when it has none).
std::chrono::steady_clock::time_point SteadyDeadline(absl::Time deadline) {
  if (deadline == absl::InfiniteFuture()) return std::chrono::steady_clock::time_point::max();
  return std::chrono::steady_clock::now() +
         absl::ToChronoNanoseconds(std::max(deadline - absl::Now(), absl::ZeroDuration()));
}

plan::PlannerConfig ConfigOf(v1::PlannerConfig config) {
  switch (config) {
    case v1::NO_LLM:
      return plan::PlannerConfig::kNoLlm;
    case v1::ASTAR:
      return plan::PlannerConfig::kAStar;
    case v1::OCC:
      return plan::PlannerConfig::kOcc;
    case v1::OBJ:
      return plan::PlannerConfig::kObj;
    case v1::ROOM:
      return plan::PlannerConfig::kRoom;
    case v1::FLR:
      return plan::PlannerConfig::kFlr;
    default:
      return plan::PlannerConfig::kAll;
  }
}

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
      return absl::InvalidArgumentError("PlanRequest.start: set start_node, start_cell or start_position");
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

v1::PlanStatus StatusOf(plan::SearchStatus status) {
  switch (status) {
    case plan::SearchStatus::kOptimal:
      return v1::OPTIMAL;
    case plan::SearchStatus::kTimeLimit:
      return v1::TIME_LIMIT;
    case plan::SearchStatus::kCancelled:
      return v1::CANCELLED;
    case plan::SearchStatus::kInfeasible:
      return v1::INFEASIBLE;
  }
  return v1::INFEASIBLE;
}

}  // namespace

// Converts a planner update to the wire form; `since_request` is added to its search time.
v1::PlanUpdate ToWire(const plan::PlanUpdate& update, const scene::SceneGraph& graph, const MissionEntry& mission,
                      double since_request_s, double preprocessing_s, const std::string& config) {
  v1::PlanUpdate out;
  out.set_iteration(update.iteration);
  out.set_cost(update.cost);
  out.set_suboptimality_bound(update.bound);
  out.set_elapsed_s(since_request_s);
  out.set_search_s(update.elapsed_s);
  out.set_preprocessing_s(preprocessing_s);
  out.set_expansions(update.stats.expansions);
  for (uint64_t e : update.stats.queue_expansions) out.add_queue_expansions(e);
  out.set_config(config);
  out.set_status(v1::IMPROVED);
  for (const plan::Waypoint& w : update.path) {
    v1::Waypoint* waypoint = out.add_path();
    waypoint->set_node(w.node);
    waypoint->mutable_position()->set_x(w.position.x());
    waypoint->mutable_position()->set_y(w.position.y());
    waypoint->mutable_position()->set_z(w.position.z());
    waypoint->set_floor_id(w.floor_id);
    waypoint->set_room_id(w.room_id);
    waypoint->set_automaton_state(w.automaton_state);
    if (auto symbol = graph.FindNodeExternalId(w.node)) waypoint->set_node_symbol(scene::FormatNodeSymbol(*symbol));
    if (const scene::EntityIndex room = graph.node_room(w.node); room != scene::kNoEntity) {
      waypoint->set_room_name(graph.entity(room).name);
    }
    const uint64_t mask = mission.labeling.MaskOf(w.node);
    for (size_t i = 0; i < mission.propositions.size(); ++i) {
      if ((mask >> i) & 1) waypoint->add_propositions(mission.propositions[i]);
    }
    if (auto cell = graph.CellOfNode(w.node)) {
      waypoint->mutable_cell()->set_row(cell->row);
      waypoint->mutable_cell()->set_col(cell->col);
      const scene::Entity& floor = graph.entity(graph.grid_floors()[cell->grid_floor].floor);
      waypoint->mutable_cell()->set_floor(static_cast<int32_t>(floor.external_id >= 0 ? floor.external_id : floor.id));
    }
  }
  for (uint64_t id : update.entities_entered) out.add_entities_entered(id);
  return out;
}

// The stream's last update: the outcome's best path (if any) with how the search ended.
v1::PlanUpdate FinalUpdate(const plan::PlanOutcome& outcome, const scene::SceneGraph& graph,
                           const MissionEntry& mission, double since_request_s, double preprocessing_s,
                           double time_limit_s, const std::string& config) {
  v1::PlanUpdate last;
  if (outcome.has_solution) last = ToWire(outcome.best, graph, mission, since_request_s, preprocessing_s, config);
  last.set_status(StatusOf(outcome.status));
  last.set_message(outcome.reason);
  last.set_preprocessing_s(preprocessing_s);
  if (!outcome.has_solution && outcome.reason.empty() && outcome.status == plan::SearchStatus::kTimeLimit) {
    // Without this the client gets a bare TIME_LIMIT with no path and no hint of what to change.
    last.set_message(absl::StrCat("no solution within the time limit of ", time_limit_s, " s (",
                                  outcome.stats.expansions, " expansions); raise PlanRequest.time_limit_s"));
  }
  last.set_expansions(outcome.stats.expansions);
  last.set_elapsed_s(since_request_s);
  last.set_search_s(outcome.stats.elapsed_s);
  last.set_config(config);
  return last;
}

absl::StatusOr<ScenePlannerService::PlanTarget> ScenePlannerService::ResolvePlanTarget(const v1::PlanRequest& request,
                                                                                       const common::Interrupt* stop) {
  auto found = FindMission(request.scene_id(), request.mission_id(), "PlanRequest", stop);
  if (!found.ok()) return found.status();
  absl::StatusOr<scene::NodeIndex> start_node =
      ResolveStart(*found->first->graph, request, config_.max_start_distance_m);
  if (!start_node.ok()) return start_node.status();
  return PlanTarget{std::move(found->first), std::move(found->second), *start_node};
}

grpc::ServerWriteReactor<v1::PlanUpdate>* ScenePlannerService::Plan(grpc::CallbackServerContext* context,
                                                                    const v1::PlanRequest* request) {
  const absl::Time start = absl::Now();
  const uint64_t request_id = next_request_id_.fetch_add(1);
  // With a registry, finding the scene and mission may mean rebuilding them here (seconds): the plan's own thread
  // does that, before it asks for a slot. Without one they are looked up now, and a bad request starts no thread.
  const bool resolve_on_plan_thread = registry_ != nullptr;
  absl::StatusOr<PlanTarget> target =
      resolve_on_plan_thread ? absl::StatusOr<PlanTarget>(PlanTarget{}) : ResolvePlanTarget(*request, nullptr);
  absl::Status valid = target.status();
  if (valid.ok() && (!std::isfinite(request->time_limit_s()) || request->time_limit_s() < 0)) {
    valid = absl::InvalidArgumentError(
        absl::StrCat("PlanRequest.time_limit_s = ", request->time_limit_s(), " must be >= 0 (0 = until optimal)"));
  }
  if (valid.ok()) valid = CheckEnumField(request->config(), "PlanRequest.config");
  if (valid.ok() && request->time_limit_s() > config_.max_plan_seconds) {
    valid = absl::InvalidArgumentError(absl::StrCat("PlanRequest.time_limit_s = ", request->time_limit_s(),
                                                    " exceeds the server's cap of ", config_.max_plan_seconds,
                                                    " s (--max-plan-seconds)"));
  }
  const std::string client = ClientKeyOf(AuthenticatedId(*context, AuthEnabled(config_)), context->peer());
  absl::StatusOr<ClientQuota::Ticket> ticket =
      valid.ok() ? client_quota_.Acquire(client) : absl::StatusOr<ClientQuota::Ticket>(valid);
  if (!ticket.ok()) {
    if (absl::IsResourceExhausted(ticket.status())) metrics_.plans_refused.fetch_add(1);
    metrics_.CountCall("Plan", false);
    LogPlanRefused(request_id, context->peer(), client, ticket.status());
    return new RejectedStream(ticket.status());
  }
  // Shared so the body stays copyable; reset when the plan ends, before the stream finishes.
  auto held = std::make_shared<ClientQuota::Ticket>(*std::move(ticket));

  PlanTarget resolved = *std::move(target);
  const v1::PlanRequest copy = *request;
  const std::string peer = context->peer();
  const absl::Time call_deadline = absl::FromChrono(context->deadline());
  PlanBody body = [this, resolved, copy, start, request_id, peer, client, held,
                   call_deadline](PlanSink& sink) mutable -> absl::Status {
    if (resolved.mission == nullptr) {
      const common::Interrupt stop(&sink.cancelled(), 0, SteadyDeadline(call_deadline));
      absl::StatusOr<PlanTarget> found = ResolvePlanTarget(copy, &stop);
      if (!found.ok()) {
        held.reset();
        metrics_.CountCall("Plan", false);
        LogPlanRefused(request_id, peer, client, found.status());
        return found.status();
      }
      resolved = *std::move(found);
    }
    const std::shared_ptr<const SceneEntry>& scene = resolved.scene;
    const std::shared_ptr<const MissionEntry>& mission = resolved.mission;
    const scene::NodeIndex from = resolved.from;
    absl::StatusOr<Admission::Slot> slot = plan_admission_.Acquire([&sink] { return sink.cancelled().load(); });
    absl::Status status = slot.status();
    plan::SearchStatus outcome_status = plan::SearchStatus::kInfeasible;
    uint64_t expansions = 0;
    std::string stop_ms;  // set when the plan was cancelled or reached the call's deadline while it held its slot
    if (absl::IsResourceExhausted(status)) metrics_.plans_refused.fetch_add(1);
    if (status.ok()) {
      metrics_.plans_started.fetch_add(1);
      // The time limit covers the whole admitted call: a cold planner's precomputation and then the search.
      const absl::Time admitted = absl::Now();
      const PlanBudget budget(admitted, copy.time_limit_s() > 0 ? copy.time_limit_s() : config_.max_plan_seconds,
                              call_deadline);
      const double time_limit_s = budget.time_limit_s();
      // Kept, not derived at the end: by then budget.DeadlinePassed() also holds for a plan cancelled just before it.
      bool stopped_at_deadline = false;
      const std::string config_name =
          v1::PlannerConfig_Name(copy.config() == v1::PLANNER_CONFIG_UNSPECIFIED ? v1::ALL : copy.config());
      // Freed only once the slot is back (below): unmapping a large search's tables takes tens of milliseconds.
      plan::SearchTables tables;
      // Likewise a stopped precomputation's half-built planner: freeing it and joining its field threads takes
      // as long.
      std::unique_ptr<plan::MissionPlanner> unfinished;
      absl::StatusOr<PlannerPool::Lease> lease = mission->planners.Acquire(
          *scene->graph, *mission, &sink.cancelled(), budget.PrecomputeSeconds(absl::Now()), &unfinished);
      status = lease.status();
      const bool precomputed = !lease.ok() || lease->built;  // a precomputation ran, finished or not
      if ((absl::IsDeadlineExceeded(status) && budget.deadline_binds()) ||
          (absl::IsCancelled(status) && budget.DeadlinePassed(absl::Now()))) {
        // The client's deadline, not the request's limit, ended it: the client has given up, nothing to send.
        outcome_status = plan::SearchStatus::kTimeLimit;
        stopped_at_deadline = true;
        status = absl::DeadlineExceededError(
            absl::StrCat("the call's deadline passed during the mission's precomputation (", status.message(), ")"));
      } else if (absl::IsDeadlineExceeded(status)) {
        // Out of budget before any search: the same answer as a search that found nothing in time (TIME_LIMIT,
        // no path, a hint), not an error — the request was fine, its limit was too short for a cold planner.
        outcome_status = plan::SearchStatus::kTimeLimit;
        v1::PlanUpdate last;
        last.set_status(v1::TIME_LIMIT);
        last.set_message(absl::StrCat("no solution within the time limit of ", time_limit_s,
                                      " s: the mission's precomputation did not finish (", status.message(),
                                      "); raise PlanRequest.time_limit_s, or plan again once a call has built it"));
        last.set_elapsed_s(absl::ToDoubleSeconds(absl::Now() - start));
        last.set_preprocessing_s(absl::ToDoubleSeconds(absl::Now() - admitted));
        last.set_config(config_name);
        sink.Send(std::move(last));
        status = absl::OkStatus();
      } else if (absl::IsCancelled(status)) {
        outcome_status = plan::SearchStatus::kCancelled;
        status = shutting_down_.load()
                     ? absl::UnavailableError("the server is shutting down")
                     : absl::CancelledError(absl::StrCat("the plan was cancelled during the mission's precomputation (",
                                                         status.message(), ")"));
      } else if (status.ok()) {
        const double preprocessing_s = lease->planner->preprocess_stats().seconds;
        plan::PlanOptions options;
        options.config = ConfigOf(copy.config());
        const absl::Time search_start = absl::Now();
        options.time_limit_s = budget.SearchSeconds(search_start, lease->built);
        options.deadline = budget.SteadyDeadline(search_start);
        options.cancel = &sink.cancelled();
        options.keep_tables = &tables;
        auto send = [&](const plan::PlanUpdate& update) {
          sink.Send(ToWire(update, *scene->graph, *mission, absl::ToDoubleSeconds(absl::Now() - start), preprocessing_s,
                           config_name));
        };
        absl::StatusOr<plan::PlanOutcome> outcome = lease->planner->Plan(from, options, send);
        status = outcome.status();
        if (outcome.ok()) {
          outcome_status = outcome->status;
          expansions = outcome->stats.expansions;
          // TIME_LIMIT under a binding deadline is the deadline (it comes before the limit); CANCELLED after it is
          // the deadline's cancellation arriving first.
          stopped_at_deadline =
              (outcome->status == plan::SearchStatus::kTimeLimit && budget.deadline_binds()) ||
              (outcome->status == plan::SearchStatus::kCancelled && budget.DeadlinePassed(absl::Now()));
          if (stopped_at_deadline) {
            status =
                absl::DeadlineExceededError(absl::StrCat("the call's deadline passed; the planner stopped at it after ",
                                                         expansions, " expansions, the paths found were streamed"));
          } else {
            sink.Send(FinalUpdate(*outcome, *scene->graph, *mission, absl::ToDoubleSeconds(absl::Now() - start),
                                  preprocessing_s, time_limit_s, config_name));
            if (outcome->status == plan::SearchStatus::kCancelled) {
              status = shutting_down_.load() ? absl::UnavailableError("the server is shutting down")
                                             : absl::CancelledError("the plan was cancelled");
            }
          }
        }
        mission->planners.Release(*std::move(lease));
      }
      metrics_.AddPlan(expansions, outcome_status == plan::SearchStatus::kOptimal);
      // The client's quota and then the slot go back before the stream's last write (so whoever the slot goes to
      // next sees the quota already free) and before the search's tables or a stopped precomputation's planner are
      // freed (nobody waits for that); then freed pages go back to the system — glibc keeps them otherwise, and a
      // server that ran one big plan would look as large as at its peak for ever.
      held.reset();
      *slot = Admission::Slot();
      const absl::Time stopped = absl::Now();
      metrics_.last_plan_stopped_unix_s.store(absl::ToDoubleSeconds(stopped - absl::UnixEpoch()));
      // How long the planner took to let go once it was told to, or once the deadline passed (the log's stop_ms).
      absl::Time told = sink.cancelled_at();
      if (stopped_at_deadline && (told == absl::InfinitePast() || budget.planner_deadline() < told)) {
        told = budget.planner_deadline();
      }
      if (told != absl::InfinitePast()) stop_ms = absl::StrCat(absl::ToDoubleMilliseconds(stopped - told));
      const size_t search_bytes = tables.MemoryBytes();
      tables.Release();
      unfinished.reset();
      // Trimming walks the allocator under its lock (milliseconds, stalling every thread with one arena): worth
      // it after a plan that freed much — a precomputation, a large search — not after every small one.
      if (precomputed || search_bytes >= kTrimAfterSearchBytes) malloc_trim(0);
      metrics_.last_plan_freed_unix_s.store(absl::ToDoubleSeconds(absl::Now() - absl::UnixEpoch()));
    }
    held.reset();
    metrics_.CountCall("Plan", status.ok());
    Log(status.ok() ? LogLevel::kInfo : LogLevel::kWarning, "rpc",
        {{"method", "Plan"},
         {"request_id", absl::StrCat(request_id)},
         {"peer", peer},
         {"client", client},
         {"scene", scene->scene_id},
         {"mission", mission->mission_id},
         {"outcome", std::string(plan::SearchStatusName(outcome_status))},
         {"expansions", absl::StrCat(expansions)},
         {"code", absl::StatusCodeToString(status.code())},
         {"ms", absl::StrCat(absl::ToDoubleMilliseconds(absl::Now() - start))},
         {"stop_ms", stop_ms},
         {"error", std::string(status.message())}});
    return status;
  };
  return new PlanStreamReactor(std::move(body), &shutting_down_);
}

}  // namespace sgplan::server
