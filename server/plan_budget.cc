#include "server/plan_budget.h"

#include <algorithm>

namespace sgplan::server {

PlanBudget::PlanBudget(absl::Time admitted, double time_limit_s, absl::Time call_deadline)
    : admitted_(admitted),
      time_limit_s_(time_limit_s),
      call_deadline_(call_deadline),
      deadline_binds_(call_deadline < admitted + absl::Seconds(time_limit_s)),
      planner_deadline_(deadline_binds_ ? call_deadline - DeadlineLead(call_deadline - admitted) : call_deadline) {}

absl::Duration PlanBudget::DeadlineLead(absl::Duration remaining) {
  // One unit of the header's rounding, and a margin for the request's way in: the server's deadline counts from
  // when the request arrived, so a request that took longer to arrive than the client's cancel takes moves the
  // server's deadline past the cancel's arrival by the difference (milliseconds to tens of them on a loaded
  // machine). The margin is a fiftieth of the time left, 1 to 25 ms, so short calls keep most of their search.
  absl::Duration unit = absl::Seconds(1);
  if (remaining < absl::Seconds(1)) {
    unit = absl::Milliseconds(1);
  } else if (remaining < absl::Seconds(10)) {
    unit = absl::Milliseconds(10);
  } else if (remaining < absl::Seconds(100)) {
    unit = absl::Milliseconds(100);
  }
  const absl::Duration transit = std::clamp(remaining / 50, absl::Milliseconds(1), absl::Milliseconds(25));
  return unit + transit;
}

double PlanBudget::PrecomputeSeconds(absl::Time now) const {
  if (!deadline_binds_) return time_limit_s_;
  return std::clamp(absl::ToDoubleSeconds(planner_deadline() - now), 1e-6, time_limit_s_);
}

double PlanBudget::SearchSeconds(absl::Time now, bool built) const {
  return built ? std::max(1e-3, time_limit_s_ - absl::ToDoubleSeconds(now - admitted_)) : time_limit_s_;
}

std::chrono::steady_clock::time_point PlanBudget::SteadyDeadline(absl::Time now) const {
  if (!deadline_binds_) return std::chrono::steady_clock::time_point::max();
  // Bounded by the time limit (at most a day), so the conversion cannot overflow.
  return std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                absl::ToChronoNanoseconds(planner_deadline() - now));
}

}  // namespace sgplan::server
