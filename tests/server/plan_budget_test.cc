// PlanBudget: a client deadline sooner than the plan's time limit becomes the planner's own deadline (a little
// before the call's, so the planner's clock stops it first); a later or absent one leaves the time limit alone.
#include "server/plan_budget.h"

#include <chrono>

#include <gtest/gtest.h>

#include "absl/time/clock.h"

namespace sgplan::server {
namespace {

TEST(PlanBudgetTest, ADeadlineBeforeTheLimitBindsAndBoundsThePrecomputationAndTheSearch) {
  const absl::Time admitted = absl::Now();
  const PlanBudget budget(admitted, 600, admitted + absl::Seconds(2));
  EXPECT_TRUE(budget.deadline_binds());
  // 2 s left: grpc-timeout carried it in 10 ms units, and the request's way in may take 25 ms longer than the
  // client's cancel: the planner stops 35 ms early.
  EXPECT_EQ(budget.planner_deadline(), admitted + absl::Seconds(2) - absl::Milliseconds(35));
  EXPECT_NEAR(budget.PrecomputeSeconds(admitted), 2.0 - 0.035, 1e-9);
  // The search's steady-clock deadline is about 2 s away (it is read against the real clock, hence the slack).
  const auto steady = budget.SteadyDeadline(admitted);
  const double in_s = std::chrono::duration<double>(steady - std::chrono::steady_clock::now()).count();
  EXPECT_GT(in_s, 1.5);
  EXPECT_LT(in_s, 2.0);
  EXPECT_FALSE(budget.DeadlinePassed(admitted + absl::Seconds(1)));
  EXPECT_TRUE(budget.DeadlinePassed(admitted + absl::Seconds(2)));
  // A precomputation that started after the deadline still gets a positive limit (0 would be none).
  EXPECT_GT(budget.PrecomputeSeconds(admitted + absl::Seconds(3)), 0.0);
}

TEST(PlanBudgetTest, TheLeadIsOneUnitOfTheTimeoutHeaderAndAFiftiethOfTheTimeLeftWithin1To25Ms) {
  EXPECT_EQ(PlanBudget::DeadlineLead(absl::Milliseconds(20)), absl::Milliseconds(2));
  EXPECT_EQ(PlanBudget::DeadlineLead(absl::Milliseconds(500)), absl::Milliseconds(11));
  EXPECT_EQ(PlanBudget::DeadlineLead(absl::Milliseconds(900)), absl::Milliseconds(19));
  EXPECT_EQ(PlanBudget::DeadlineLead(absl::Milliseconds(1500)), absl::Milliseconds(35));
  EXPECT_EQ(PlanBudget::DeadlineLead(absl::Seconds(30)), absl::Milliseconds(125));
  EXPECT_EQ(PlanBudget::DeadlineLead(absl::Seconds(300)), absl::Milliseconds(1025));
}

TEST(PlanBudgetTest, ALaterOrNoDeadlineLeavesTheTimeLimit) {
  const absl::Time admitted = absl::Now();
  for (const absl::Time deadline : {admitted + absl::Seconds(11), absl::InfiniteFuture()}) {
    const PlanBudget budget(admitted, 10, deadline);
    EXPECT_FALSE(budget.deadline_binds());
    EXPECT_EQ(budget.PrecomputeSeconds(admitted + absl::Seconds(4)), 10.0);
    EXPECT_EQ(budget.SteadyDeadline(admitted), std::chrono::steady_clock::time_point::max());
    EXPECT_FALSE(budget.DeadlinePassed(admitted + absl::Seconds(20)));
  }
}

TEST(PlanBudgetTest, TheSearchGetsWhatAColdPrecomputationLeftOfTheLimit) {
  const absl::Time admitted = absl::Now();
  const PlanBudget budget(admitted, 10, absl::InfiniteFuture());
  EXPECT_EQ(budget.SearchSeconds(admitted + absl::Seconds(4), /*built=*/false), 10.0);
  EXPECT_NEAR(budget.SearchSeconds(admitted + absl::Seconds(4), /*built=*/true), 6.0, 1e-9);
  EXPECT_EQ(budget.SearchSeconds(admitted + absl::Seconds(12), /*built=*/true), 1e-3);
}

}  // namespace
}  // namespace sgplan::server
