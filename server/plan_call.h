// One Plan call on its planner thread, step by step as the call goes: find its scene and mission (when a
// registry may have to rebuild them), admit it (a running slot), precompute the mission's planner or take a warm
// one, search and stream, give back what it held (quota, slot, then the search's memory), and log it. Made by
// ScenePlannerService::Plan once the request is valid, run by the call's PlanStreamReactor (plan_stream.h); it
// holds the call's own state, the service lends it what calls share (PlanCallServices).
#ifndef SGPLAN_SERVER_PLAN_CALL_H_
#define SGPLAN_SERVER_PLAN_CALL_H_

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "core/common/interrupt.h"
#include "core/plan/mission_planner.h"
#include "core/search/search_tables.h"
#include "server/admission.h"
#include "server/client_quota.h"
#include "server/metrics.h"
#include "server/mission_store.h"
#include "server/plan_budget.h"
#include "server/plan_stream.h"
#include "server/rpc_log.h"
#include "server/scene_registry.h"
#include "server/server_config.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// A plan's scene, mission, start node and, for a mission part-way done, the automaton state there.
struct PlanTarget {
  std::shared_ptr<const SceneEntry> scene;
  std::shared_ptr<const MissionEntry> mission;
  scene::NodeIndex from = 0;
  std::optional<uint32_t> state;  // empty: the mission starts at `from`
};

// What the service lends every Plan call; all of it outlives the calls.
struct PlanCallServices {
  const ServerConfig& config;
  Admission& admission;
  Metrics& metrics;
  const std::atomic<bool>& shutting_down;
  // Finds a request's target, rebuilding from the registry if need be (`stop` bounds that).
  std::function<absl::StatusOr<PlanTarget>(const sgplan::v1::PlanRequest&, const common::Interrupt* stop)> resolve;
};

class PlanCall {
 public:
  // `target` empty: found on the planner thread (Run), where a rebuild may take seconds. `client` names the
  // caller in the log; `ticket` is its share of the per-client limit, held until the plan ends.
  PlanCall(PlanCallServices services, RpcCall call, std::string client, sgplan::v1::PlanRequest request,
           absl::Time call_deadline, std::optional<PlanTarget> target, ClientQuota::Ticket ticket);

  // The whole call; its final status (OK after a final update, or the error the stream ends with).
  absl::Status Run(PlanSink& sink);

 private:
  // Precomputes (or takes a warm planner), searches and gives the planner back; under a slot.
  absl::Status RunAdmitted(PlanSink& sink);
  // A precomputation that did not finish: the deadline, a TIME_LIMIT answer, a cancellation, or an error.
  absl::Status PrecomputeStopped(const absl::Status& status, PlanSink& sink);
  absl::Status Search(plan::MissionPlanner& planner, bool built, PlanSink& sink);
  // The search's end: a final update, or the deadline's or cancellation's status.
  absl::Status SearchEnded(const plan::PlanOutcome& outcome, double preprocessing_s, PlanSink& sink);
  // Gives back the quota and the slot, then frees the search's memory (nobody waits for that).
  void ReleaseAfterPlan(Admission::Slot slot, const PlanSink& sink);
  absl::Status CancelledStatus(absl::string_view why) const;
  void LogEnd(const absl::Status& status) const;
  double SinceRequest() const { return absl::ToDoubleSeconds(absl::Now() - call_.start); }
  double SinceSearch() const { return absl::ToDoubleSeconds(absl::Now() - search_start_); }

  const PlanCallServices services_;
  const RpcCall call_;
  const std::string client_;
  const sgplan::v1::PlanRequest request_;
  const absl::Time call_deadline_;
  const std::string config_name_;
  std::optional<PlanTarget> target_;
  std::optional<ClientQuota::Ticket> ticket_;

  // Set once admitted.
  std::optional<PlanBudget> budget_;
  absl::Time admitted_;
  absl::Time search_start_;
  // The precomputation's stop; its stopped field threads poll it until unfinished_ is freed.
  std::optional<common::Interrupt> precompute_stop_;
  // Freed only once the slot is back: unmapping a large search's tables, or freeing a stopped precomputation's
  // half-built planner and joining its field threads, takes tens of milliseconds.
  search::SearchTables tables_;
  std::unique_ptr<plan::MissionPlanner> unfinished_;

  // What the log and the counters say of it.
  search::SearchStatus outcome_ = search::SearchStatus::kInfeasible;
  uint64_t expansions_ = 0;
  // From the request to the first path streamed and to the proven optimum (for the metrics); absent if none.
  std::optional<double> first_path_s_, optimum_s_;
  bool precomputed_ = false;  // a precomputation ran, finished or not
  // Kept, not derived at the end: by then the deadline has also passed for a plan cancelled just before it.
  bool stopped_at_deadline_ = false;
  std::string stop_ms_;  // how long the planner took to let go once told to stop (empty: it was not)
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLAN_CALL_H_
