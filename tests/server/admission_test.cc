#include "server/admission.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

namespace sgplan::server {
namespace {

TEST(AdmissionTest, RunsUpToLimitThenQueuesThenRefuses) {
  Admission admission(/*max_running=*/2, /*max_queued=*/1);
  auto never = [] { return false; };
  auto a = admission.Acquire(never);
  auto b = admission.Acquire(never);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(admission.running(), 2u);

  std::atomic<bool> third_admitted{false};
  std::thread waiter([&] {
    auto c = admission.Acquire(never);
    EXPECT_TRUE(c.ok());
    third_admitted = true;
  });
  while (admission.queued() != 1) std::this_thread::yield();

  auto refused = admission.Acquire(never);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(refused.status().message().find("--max-plans"), std::string::npos);

  EXPECT_FALSE(third_admitted);
  { Admission::Slot release = std::move(*a); }
  waiter.join();
  EXPECT_TRUE(third_admitted);
  EXPECT_EQ(admission.queued(), 0u);
}

TEST(AdmissionTest, CancelledWaiterLeavesTheQueue) {
  Admission admission(1, 4);
  auto held = admission.Acquire([] { return false; });
  ASSERT_TRUE(held.ok());
  std::atomic<bool> cancel{false};
  std::thread waiter([&] {
    auto slot = admission.Acquire([&] { return cancel.load(); });
    EXPECT_EQ(slot.status().code(), absl::StatusCode::kCancelled);
  });
  while (admission.queued() != 1) std::this_thread::yield();
  cancel = true;
  waiter.join();
  EXPECT_EQ(admission.queued(), 0u);
  EXPECT_EQ(admission.running(), 1u);
}

TEST(AdmissionTest, SlotReleasesOnDestructionAndMove) {
  Admission admission(1, 0);
  {
    auto slot = admission.Acquire(nullptr);
    ASSERT_TRUE(slot.ok());
    Admission::Slot moved = std::move(*slot);
    EXPECT_EQ(admission.running(), 1u);
    EXPECT_EQ(admission.Acquire(nullptr).status().code(), absl::StatusCode::kResourceExhausted);
  }
  EXPECT_EQ(admission.running(), 0u);
  EXPECT_TRUE(admission.Acquire(nullptr).ok());
}

}  // namespace
}  // namespace sgplan::server
