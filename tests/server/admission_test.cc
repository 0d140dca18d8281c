// Admission (global plan slots and queue) and ClientQuota (per-client plans) with the client keys it uses.
#include "server/admission.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "server/auth_tokens.h"
#include "server/client_quota.h"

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

TEST(ClientQuotaTest, KeysDropThePortAndPreferTheToken) {
  EXPECT_EQ(ClientKeyOf("", "ipv4:10.1.2.3:50000"), "ip:10.1.2.3");
  EXPECT_EQ(ClientKeyOf("", "ipv4:10.1.2.3:50001"), "ip:10.1.2.3");
  EXPECT_EQ(ClientKeyOf("", "ipv6:[::1]:40000"), "ip:::1");
  EXPECT_EQ(ClientKeyOf("", "ipv6:[fe80::1%eth0]:1"), "ip:fe80::1%eth0");
  EXPECT_EQ(ClientKeyOf("", "unix:/run/sgplan.sock"), "peer:unix:/run/sgplan.sock");
  EXPECT_EQ(ClientKeyOf("token:0123456789abcdef", "ipv4:10.1.2.3:50000"), "token:0123456789abcdef");
}

TEST(ClientQuotaTest, TokenIdIsADigestNeverTheToken) {
  const std::string id = ClientIdOfAuthorization("Bearer s3cret-token");
  EXPECT_EQ(id.rfind("token:", 0), 0u) << id;
  EXPECT_EQ(id.size(), 6u + 16u) << id;
  EXPECT_EQ(id.find("s3cret"), std::string::npos) << id;
  EXPECT_EQ(id, ClientIdOfAuthorization("bearer   s3cret-token "));
  EXPECT_NE(id, ClientIdOfAuthorization("Bearer s3cret-token2"));
  EXPECT_EQ(ClientIdOfAuthorization(""), "");
  EXPECT_EQ(ClientIdOfAuthorization("Basic abc"), "");
}

TEST(ClientQuotaTest, EachClientHasItsOwnLimit) {
  ClientQuota quota(2);
  auto a1 = quota.Acquire("ip:10.0.0.1");
  auto a2 = quota.Acquire("ip:10.0.0.1");
  ASSERT_TRUE(a1.ok() && a2.ok());
  auto a3 = quota.Acquire("ip:10.0.0.1");
  EXPECT_EQ(a3.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(a3.status().message().find("--max-plans-per-client 2"), std::string::npos) << a3.status();
  EXPECT_TRUE(quota.Acquire("ip:10.0.0.2").ok());  // another client is not affected
  EXPECT_EQ(quota.held("ip:10.0.0.1"), 2u);
  { ClientQuota::Ticket released = std::move(*a1); }
  EXPECT_EQ(quota.held("ip:10.0.0.1"), 1u);
  EXPECT_TRUE(quota.Acquire("ip:10.0.0.1").ok());
  EXPECT_EQ(quota.held("ip:10.0.0.2"), 0u);
}

TEST(ClientQuotaTest, ZeroIsUnlimited) {
  ClientQuota quota(0);
  std::vector<ClientQuota::Ticket> tickets;
  for (int i = 0; i < 1000; ++i) {
    auto ticket = quota.Acquire("ip:10.0.0.1");
    ASSERT_TRUE(ticket.ok());
    tickets.push_back(*std::move(ticket));
  }
  EXPECT_EQ(quota.held("ip:10.0.0.1"), 1000u);
}

}  // namespace
}  // namespace sgplan::server
