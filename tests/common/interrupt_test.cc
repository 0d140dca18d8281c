// The one stop condition of long work: it fires for its cancellation or its deadline, stays fired for the first
// cause it saw, prefers the deadline when a poll finds both, and a time limit <= 0 (or of centuries) is none.
#include "core/common/interrupt.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace sgplan::common {
namespace {

using Clock = std::chrono::steady_clock;

TEST(InterruptTest, WithoutAFlagOrADeadlineItNeverFires) {
  const Interrupt never;
  EXPECT_FALSE(never.enabled());
  EXPECT_FALSE(never.Stopped());
  EXPECT_TRUE(never.ToStatus("nothing").ok());
}

TEST(InterruptTest, ATimeLimitOfZeroNegativeOrCenturiesIsNoLimit) {
  for (double limit : {0.0, -1.0, 1e12}) {
    SCOPED_TRACE(limit);
    const Interrupt stop(nullptr, limit);
    EXPECT_FALSE(stop.enabled());
    EXPECT_FALSE(stop.Stopped());
  }
}

TEST(InterruptTest, TheCancellationFiresItAndItStaysFiredForThatCause) {
  std::atomic<bool> cancel{false};
  const Interrupt stop(&cancel, 0);
  EXPECT_FALSE(stop.Stopped());
  cancel = true;
  EXPECT_TRUE(stop.Stopped());
  cancel = false;  // lowering the flag does not undo it: every thread stops for the same reason
  EXPECT_TRUE(stop.Stopped());
  EXPECT_FALSE(stop.StoppedByDeadline());
  EXPECT_EQ(stop.ToStatus("3 fields", "the work").code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(stop.ToStatus("3 fields", "the work").message(), "the work cancelled after 3 fields");
}

TEST(InterruptTest, ATimeLimitFiresItAsTheDeadline) {
  const Interrupt stop(nullptr, 0.001);
  EXPECT_TRUE(stop.enabled());
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_TRUE(stop.Stopped());
  EXPECT_TRUE(stop.StoppedByDeadline());
  EXPECT_EQ(stop.ToStatus("2 of 5 fields").code(), absl::StatusCode::kDeadlineExceeded);
}

TEST(InterruptTest, APollThatFindsTheDeadlinePassedAndTheFlagRaisedStopsForTheDeadline) {
  std::atomic<bool> cancel{true};
  const Interrupt stop(&cancel, 0, Clock::now() - std::chrono::milliseconds(1));
  EXPECT_TRUE(stop.Stopped());
  EXPECT_TRUE(stop.StoppedByDeadline());
}

TEST(InterruptTest, TheEarlierOfTheTimeLimitAndTheDeadlineCounts) {
  const Interrupt limit_first(nullptr, 0.001, Clock::now() + std::chrono::hours(1));
  const Interrupt deadline_first(nullptr, 3600, Clock::now() + std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(3));
  EXPECT_TRUE(limit_first.Stopped());
  EXPECT_TRUE(deadline_first.Stopped());
}

TEST(InterruptTest, PollReadsTheClockOnlyEveryKPollEveryCalls) {
  std::atomic<bool> cancel{true};
  const Interrupt stop(&cancel, 0);
  uint32_t counter = 0;
  for (uint32_t i = 1; i < Interrupt::kPollEvery; ++i) EXPECT_FALSE(stop.Poll(counter)) << i;
  EXPECT_TRUE(stop.Poll(counter));
}

}  // namespace
}  // namespace sgplan::common
