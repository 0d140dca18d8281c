// How long one admitted Plan call may work: its time limit (the request's, else --max-plan-seconds) or the
// client's deadline, whichever comes first. A deadline that comes first is handed to the planner itself — as
// the precomputation's limit and the search's own deadline — so the planner stops at it on its own clock
// instead of waiting for the call's cancellation to reach it through gRPC, and the call then ends
// DEADLINE_EXCEEDED like any call whose deadline passed. It stops a lead before the deadline: the grpc-timeout
// header rounds the client's remaining time up to its unit (milliseconds below 1 s, 10 ms below 10 s, 100 ms
// below 100 s, seconds beyond), so the server's deadline may be up to that much later than the client's, whose
// own cancellation at its deadline would otherwise reach the planner first; and the server's deadline counts
// from the request's arrival, later than the client's by however longer the request took than its cancel will.
#ifndef SGPLAN_SERVER_PLAN_BUDGET_H_
#define SGPLAN_SERVER_PLAN_BUDGET_H_

#include <chrono>

#include "absl/time/time.h"

namespace sgplan::server {

class PlanBudget {
 public:
  // How far before the call's deadline the planner stops, for a call with `remaining` time at admission.
  static absl::Duration DeadlineLead(absl::Duration remaining);

  // `time_limit_s` > 0 counts from `admitted`; `call_deadline` may be absl::InfiniteFuture().
  PlanBudget(absl::Time admitted, double time_limit_s, absl::Time call_deadline);

  double time_limit_s() const { return time_limit_s_; }
  absl::Time call_deadline() const { return call_deadline_; }
  // The client's deadline comes before the time limit runs out.
  bool deadline_binds() const { return deadline_binds_; }
  // Where the planner stops when the deadline binds: DeadlineLead() before it.
  absl::Time planner_deadline() const { return planner_deadline_; }

  // The limit for a cold planner's precomputation started at `now`: the time limit, or what is left before the
  // planner's deadline when that binds (at least 1 µs: 0 would mean none).
  double PrecomputeSeconds(absl::Time now) const;
  // The search's time limit: the whole limit for a warm planner, what the precomputation left of it after one
  // was `built` (at least 1 ms, never 0, which is unlimited).
  double SearchSeconds(absl::Time now, bool built) const;
  // planner_deadline() on the steady clock the planner reads, when the deadline binds; time_point::max() (none)
  // otherwise.
  std::chrono::steady_clock::time_point SteadyDeadline(absl::Time now) const;
  bool DeadlinePassed(absl::Time now) const { return deadline_binds_ && now >= planner_deadline(); }

 private:
  absl::Time admitted_;
  double time_limit_s_;
  absl::Time call_deadline_;
  bool deadline_binds_;
  absl::Time planner_deadline_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLAN_BUDGET_H_
