#include "server/plan_call.h"

#include <malloc.h>

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "server/plan_wire.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// A search that held at least this much has its freed pages trimmed back to the system at once.
constexpr size_t kTrimAfterSearchBytes = size_t{16} << 20;

// The call's deadline on the steady clock (none when it has none).
std::chrono::steady_clock::time_point SteadyDeadline(absl::Time deadline) {
  if (deadline == absl::InfiniteFuture()) return std::chrono::steady_clock::time_point::max();
  return std::chrono::steady_clock::now() +
         absl::ToChronoNanoseconds(std::max(deadline - absl::Now(), absl::ZeroDuration()));
}

std::string ConfigName(v1::PlannerConfig config) {
  return v1::PlannerConfig_Name(config == v1::PLANNER_CONFIG_UNSPECIFIED ? v1::ALL : config);
}

}  // namespace

PlanCall::PlanCall(PlanCallServices services, RpcCall call, std::string client, v1::PlanRequest request,
                   absl::Time call_deadline, std::optional<PlanTarget> target, ClientQuota::Ticket ticket)
    : services_(std::move(services)),
      call_(std::move(call)),
      client_(std::move(client)),
      request_(std::move(request)),
      call_deadline_(call_deadline),
      config_name_(ConfigName(request_.config())),
      target_(std::move(target)) {
  ticket_.emplace(std::move(ticket));
}

absl::Status PlanCall::Run(PlanSink& sink) {
  if (!target_.has_value()) {
    const common::Interrupt stop(&sink.cancelled(), 0, SteadyDeadline(call_deadline_));
    absl::StatusOr<PlanTarget> found = services_.resolve(request_, &stop);
    if (!found.ok()) {
      ticket_.reset();
      services_.metrics.CountCall("Plan", found.status(), call_.start);
      LogRpc(LogLevel::kInfo, call_, found.status(), {{"client", client_}});
      return found.status();
    }
    target_ = *std::move(found);
  }
  absl::StatusOr<Admission::Slot> slot = services_.admission.Acquire([&sink] { return sink.cancelled().load(); });
  absl::Status status = slot.status();
  if (absl::IsResourceExhausted(status)) services_.metrics.plans_refused.fetch_add(1);
  if (status.ok()) {
    services_.metrics.plans_started.fetch_add(1);
    status = RunAdmitted(sink);
    ReleaseAfterPlan(*std::move(slot), sink);
  }
  ticket_.reset();
  services_.metrics.CountCall("Plan", status, call_.start);
  LogEnd(status);
  target_.reset();  // the call's hold on its scene and mission: the budget may drop the mission once it goes
  return status;
}

absl::Status PlanCall::RunAdmitted(PlanSink& sink) {
  // The time limit covers the whole admitted call: a cold planner's precomputation and then the search.
  admitted_ = absl::Now();
  budget_.emplace(admitted_, request_.time_limit_s() > 0 ? request_.time_limit_s() : services_.config.max_plan_seconds,
                  call_deadline_);
  const MissionEntry& mission = *target_->mission;
  precompute_stop_.emplace(&sink.cancelled(), budget_->PrecomputeSeconds(absl::Now()));
  absl::StatusOr<PlannerPool::Lease> lease =
      mission.planners.Acquire(*target_->scene->graph, mission, &*precompute_stop_, &unfinished_);
  precomputed_ = !lease.ok() || lease->built;
  if (!lease.ok()) return PrecomputeStopped(lease.status(), sink);
  absl::Status status = Search(*lease->planner, lease->built, sink);
  mission.planners.Release(*std::move(lease));
  return status;
}

absl::Status PlanCall::PrecomputeStopped(const absl::Status& status, PlanSink& sink) {
  if ((absl::IsDeadlineExceeded(status) && budget_->deadline_binds()) ||
      (absl::IsCancelled(status) && budget_->DeadlinePassed(absl::Now()))) {
    // The client's deadline, not the request's limit, ended it: the client has given up, nothing to send.
    outcome_ = search::SearchStatus::kTimeLimit;
    stopped_at_deadline_ = true;
    return absl::DeadlineExceededError(
        absl::StrCat("the call's deadline passed during the mission's precomputation (", status.message(), ")"));
  }
  if (absl::IsDeadlineExceeded(status)) {
    // Out of budget before any search: the same answer as a search that found nothing in time (TIME_LIMIT,
    // no path, a hint), not an error — the request was fine, its limit was too short for a cold planner.
    outcome_ = search::SearchStatus::kTimeLimit;
    v1::PlanUpdate last;
    last.set_status(v1::TIME_LIMIT);
    last.set_message(absl::StrCat("no solution within the time limit of ", budget_->time_limit_s(),
                                  " s: the mission's precomputation did not finish (", status.message(),
                                  "); raise PlanRequest.time_limit_s, or plan again once a call has built it"));
    last.set_elapsed_s(SinceRequest());
    last.set_preprocessing_s(absl::ToDoubleSeconds(absl::Now() - admitted_));
    last.set_config(config_name_);
    last.set_scene_version(target_->scene->version);
    sink.Send(std::move(last));
    return absl::OkStatus();
  }
  if (absl::IsCancelled(status)) {
    outcome_ = search::SearchStatus::kCancelled;
    return CancelledStatus(
        absl::StrCat("the plan was cancelled during the mission's precomputation (", status.message(), ")"));
  }
  return status;
}

absl::Status PlanCall::Search(plan::MissionPlanner& planner, bool built, PlanSink& sink) {
  const double preprocessing_s = planner.preprocess_stats().seconds;
  plan::PlanOptions options;
  options.config = PlannerConfigOf(request_.config());
  options.keep_tables = &tables_;
  // The search's time counts from here, where its stop's time limit starts.
  search_start_ = absl::Now();
  const common::Interrupt stop(&sink.cancelled(), budget_->SearchSeconds(search_start_, built),
                               budget_->SteadyDeadline(search_start_));
  const PlanTarget& target = *target_;
  auto send = [&](const plan::PlanUpdate& update) {
    v1::PlanUpdate wire = ToWire(update, *target.scene->graph, *target.mission, SinceRequest(), SinceSearch(),
                                 preprocessing_s, config_name_);
    wire.set_scene_version(target.scene->version);
    if (!first_path_s_) first_path_s_ = wire.elapsed_s();
    sink.Send(std::move(wire));
  };
  SGPLAN_ASSIGN_OR_RETURN(const plan::PlanOutcome outcome,
                          target.state.has_value() ? planner.PlanFrom(target.from, *target.state, options, send, &stop)
                                                   : planner.Plan(target.from, options, send, &stop));
  return SearchEnded(outcome, preprocessing_s, sink);
}

absl::Status PlanCall::SearchEnded(const plan::PlanOutcome& outcome, double preprocessing_s, PlanSink& sink) {
  outcome_ = outcome.status;
  expansions_ = outcome.stats.expansions;
  // TIME_LIMIT under a binding deadline is the deadline (it comes before the limit); CANCELLED after it is the
  // deadline's cancellation arriving first.
  stopped_at_deadline_ = (outcome.status == search::SearchStatus::kTimeLimit && budget_->deadline_binds()) ||
                         (outcome.status == search::SearchStatus::kCancelled && budget_->DeadlinePassed(absl::Now()));
  if (stopped_at_deadline_) {
    return absl::DeadlineExceededError(absl::StrCat("the call's deadline passed; the planner stopped at it after ",
                                                    expansions_, " expansions, the paths found were streamed"));
  }
  v1::PlanUpdate last = FinalUpdate(outcome, *target_->scene->graph, *target_->mission, SinceRequest(), SinceSearch(),
                                    preprocessing_s, budget_->time_limit_s(), config_name_);
  last.set_scene_version(target_->scene->version);
  if (outcome.status == search::SearchStatus::kOptimal) {
    optimum_s_ = last.elapsed_s();
    if (!first_path_s_) first_path_s_ = optimum_s_;  // the walk's proven path is the first as well
  }
  sink.Send(std::move(last));
  if (outcome.status == search::SearchStatus::kCancelled) return CancelledStatus("the plan was cancelled");
  return absl::OkStatus();
}

absl::Status PlanCall::CancelledStatus(absl::string_view why) const {
  return services_.shutting_down.load() ? absl::UnavailableError("the server is shutting down")
                                        : absl::CancelledError(why);
}

void PlanCall::ReleaseAfterPlan(Admission::Slot slot, const PlanSink& sink) {
  Metrics& metrics = services_.metrics;
  metrics.AddPlan(expansions_, outcome_ == search::SearchStatus::kOptimal, first_path_s_, optimum_s_);
  // The client's quota and then the slot go back before the stream's last write (so whoever the slot goes to next
  // sees the quota already free) and before the search's tables or a stopped precomputation's planner are freed
  // (nobody waits for that); then freed pages go back to the system — glibc keeps them otherwise, and a server
  // that ran one big plan would look as large as at its peak for ever.
  ticket_.reset();
  slot = Admission::Slot();
  const absl::Time stopped = absl::Now();
  metrics.last_plan_stopped_unix_s.store(absl::ToDoubleSeconds(stopped - absl::UnixEpoch()));
  // How long the planner took to let go once it was told to, or once the deadline passed (the log's stop_ms).
  absl::Time told = sink.cancelled_at();
  if (stopped_at_deadline_ && (told == absl::InfinitePast() || budget_->planner_deadline() < told)) {
    told = budget_->planner_deadline();
  }
  if (told != absl::InfinitePast()) stop_ms_ = absl::StrCat(absl::ToDoubleMilliseconds(stopped - told));
  const size_t search_bytes = tables_.MemoryBytes();
  tables_.Release();
  unfinished_.reset();
  // Trimming walks the allocator under its lock (milliseconds, stalling every thread with one arena): worth it
  // after a plan that freed much — a precomputation, a large search — not after every small one.
  if (precomputed_ || search_bytes >= kTrimAfterSearchBytes) malloc_trim(0);
  metrics.last_plan_freed_unix_s.store(absl::ToDoubleSeconds(absl::Now() - absl::UnixEpoch()));
}

void PlanCall::LogEnd(const absl::Status& status) const {
  LogRpc(status.ok() ? LogLevel::kInfo : LogLevel::kWarning, call_, status,
         {{"client", client_},
          {"scene", target_->scene->scene_id},
          {"mission", target_->mission->mission_id},
          {"outcome", std::string(search::SearchStatusName(outcome_))},
          {"expansions", absl::StrCat(expansions_)},
          {"stop_ms", stop_ms_}});
}

}  // namespace sgplan::server
