// Cost amplification through the LLM endpoint, seen through a real sgplan-server under a 4 GiB address-space cap
// (so that memory exhaustion aborts it, as it would a production process with a memory limit): a gzip reply
// inflating to 3 GB, a chunked reply that never ends and a 10 MB reply are each RESOURCE_EXHAUSTED within seconds
// (--llm-max-response-bytes); a 3 MB reply under the limit that fails validation is echoed into the status and the
// log only as an excerpt; a mission whose guidance needs 6132 prompts is refused before any is sent
// (--llm-max-guidance-prompts), and the cap is in every Guidance reply. After each, the server still plans.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "tests/faults/fault_server.h"
#include "tests/llm/mock_llm_server.h"
#include "tests/support/service_client.h"

namespace sgplan::faults {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::llm::testing::MockLlmServer;
using ::sgplan::llm::testing::MockReply;
using Clock = std::chrono::steady_clock;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SGPLAN_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define SGPLAN_SANITIZED 1
#endif
#endif

// Caps the running server's address space (prlimit on its pid): beyond it allocations fail, and an unbounded one
// ends in std::bad_alloc. Sanitizer builds reserve terabytes of shadow memory up front, so they run uncapped.
void CapAddressSpace(pid_t pid) {
#ifdef SGPLAN_SANITIZED
  (void)pid;
#else
  constexpr uint64_t kAddressSpaceCap = uint64_t{4} << 30;
  const rlimit limit{kAddressSpaceCap, kAddressSpaceCap};
  ASSERT_EQ(prlimit(pid, RLIMIT_AS, &limit, nullptr), 0) << "prlimit on the server failed";
#endif
}

size_t LongestLine(const std::string& text) {
  size_t longest = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) longest = std::max(longest, line.size());
  return longest;
}

class LlmLimitsTest : public ::testing::Test {
 protected:
  void StartServer(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "--llm-base-url", mock_.base_url(),  "--llm-model", "mock-gpt",           "--llm-cache",
        "none",           "--llm-timeout-s", "60",          "--llm-max-attempts", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    server_ = std::make_unique<FaultServer>(args);
    ASSERT_TRUE(server_->Start()) << server_->output();
    CapAddressSpace(server_->pid());
    ASSERT_TRUE(server_->LoadDemo().ok());
  }
  // TranslateMission with the grounding stage answered by `reply`; its status, timed.
  grpc::Status TranslateAnswered(const MockReply& reply) {
    mock_.AddRule(kDemoText, {reply});
    StartServer();
    v1::Mission mission;
    const auto start = Clock::now();
    grpc::Status status = server_->Translate(kDemoText, "translated", &mission);
    elapsed_ms_ = MillisSince(start);
    std::cout << "outcome: " << status.error_code() << " in " << elapsed_ms_ << " ms, message "
              << status.error_message().size() << " chars, longest log line " << LongestLine(server_->output())
              << " bytes: " << status.error_message().substr(0, 200) << "\n";
    return status;
  }
  void ExpectStillPlanning() {
    EXPECT_EQ(server_->Health(), "SERVING") << server_->output().substr(0, 4000);
    EXPECT_EQ(server_->PlanDemo(), "OPTIMAL");
    EXPECT_LT(LongestLine(server_->output()), 10000u) << "a log line echoes an unbounded text";
  }

  MockLlmServer mock_;
  std::unique_ptr<FaultServer> server_;
  long elapsed_ms_ = 0;
};

TEST_F(LlmLimitsTest, GzipReplyInflatingToThreeGigabytesIsResourceExhaustedAndTheServerStillPlans) {
  const grpc::Status status = TranslateAnswered(MockReply::GzipBomb(int64_t{3} << 30));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--llm-max-response-bytes")) << status.error_message();
  EXPECT_LT(elapsed_ms_, 10000);
  ExpectStillPlanning();
}

TEST_F(LlmLimitsTest, EndlessChunkedReplyIsResourceExhaustedAndTheServerStillPlans) {
  const grpc::Status status = TranslateAnswered(MockReply::EndlessChunks());
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_LT(elapsed_ms_, 10000);
  EXPECT_LT(mock_.body_bytes_sent(), int64_t{64} << 20);
  ExpectStillPlanning();
}

TEST_F(LlmLimitsTest, TenMegabyteReplyIsResourceExhaustedWithAShortMessage) {
  const grpc::Status status = TranslateAnswered(MockReply::Answer(std::string(10'000'000, 'x')));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message().substr(0, 400);
  EXPECT_LT(status.error_message().size(), 1000u);
  EXPECT_LT(elapsed_ms_, 10000);
  ExpectStillPlanning();
}

// Under the limit, the reply is read and fails validation (it names no scene entity): the status quotes it as a
// 200-character excerpt with its size.
TEST_F(LlmLimitsTest, ThreeMegabyteReplyIsEchoedAsAnExcerptInTheStatusAndTheLog) {
  const grpc::Status status = TranslateAnswered(MockReply::Answer(std::string(3'000'000, 'x')));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message().substr(0, 400);
  EXPECT_LT(status.error_message().size(), 1500u);
  EXPECT_TRUE(absl::StrContains(status.error_message(), "(3000000 bytes)")) << status.error_message().substr(0, 400);
  EXPECT_LT(elapsed_ms_, 20000);
  ExpectStillPlanning();
}

// A rejected 3 MB answer, then a good one: the translation succeeds and the reply lists the rejected attempt as an
// excerpt, so three such answers cannot make the reply larger than a client accepts.
TEST_F(LlmLimitsTest, RejectedLargeAnswerIsListedAsAnExcerptInASuccessfulReply) {
  mock_.AddRule(absl::StrCat("Mission: ", kDemoGrounded), {MockReply::Answer(kDemoFormula)});
  mock_.AddRule(kDemoText, {MockReply::Answer(std::string(3'000'000, 'x')), MockReply::Answer(kDemoGrounded)});
  StartServer();
  v1::Mission mission;
  const grpc::Status status = server_->Translate(kDemoText, "translated", &mission);
  ASSERT_TRUE(status.ok()) << status.error_message().substr(0, 400);
  ASSERT_GE(mission.attempts_size(), 2);
  EXPECT_FALSE(mission.attempts(0).accepted());
  EXPECT_LT(mission.attempts(0).candidate().size(), 5000u);
  EXPECT_TRUE(absl::StrContains(mission.attempts(0).candidate(), "(3000000 bytes)"));
  EXPECT_EQ(mission.attempts(1).candidate(), kDemoGrounded);
  ExpectStillPlanning();
}

// Nine independent goals: 2^9 automaton states, 511 of them guided, times the demo's 12 rooms.
std::string NineGoalFormula() {
  std::vector<std::string> goals;
  const v1::SceneGraph demo = sgplan::testing::DemoSceneMessage();
  for (const v1::SceneEntity& entity : demo.entities()) {
    if (entity.kind() == v1::ENTITY_KIND_ROOM && goals.size() < 9) {
      goals.push_back(absl::StrCat("F enter(room_", entity.id(), ")"));
    }
  }
  return absl::StrJoin(goals, " & ");
}

TEST_F(LlmLimitsTest, GuidanceNeedingMorePromptsThanTheCapIsRefusedBeforeAnyIsSent) {
  mock_.AddRule(kGuidancePrompt, {MockReply::Answer("<plan></plan>")});
  StartServer();
  v1::Mission mission;
  ASSERT_TRUE(server_->Compile(NineGoalFormula(), "nine-goals", &mission).ok());
  ASSERT_EQ(mission.automaton_states(), 512u);
  v1::Guidance guidance;
  const auto start = Clock::now();
  const grpc::Status status = server_->Guidance("nine-goals", &guidance);
  std::cout << "outcome: " << status.error_code() << " in " << MillisSince(start) << " ms, " << mock_.request_count()
            << " LLM requests: " << status.error_message() << "\n";
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "6132 prompts")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--llm-max-guidance-prompts")) << status.error_message();
  EXPECT_EQ(mock_.request_count(), 0);
  EXPECT_LT(MillisSince(start), 5000);
  ExpectStillPlanning();
}

TEST_F(LlmLimitsTest, GuidanceReplyCarriesTheCapAndTheFlagSetsIt) {
  mock_.AddRule(kGuidancePrompt, {MockReply::Answer("<plan></plan>")});
  StartServer();
  v1::Mission mission;
  ASSERT_TRUE(server_->Compile("F enter(room_20)", "one-goal", &mission).ok());
  v1::Guidance guidance;
  ASSERT_TRUE(server_->Guidance("one-goal", &guidance).ok());
  EXPECT_EQ(guidance.max_prompts(), 1024u);
  EXPECT_EQ(guidance.prompts_sent(), 12u);

  StartServer({"--llm-max-guidance-prompts", "11"});
  ASSERT_TRUE(server_->Compile("F enter(room_20)", "one-goal", &mission).ok());
  const int sent_before = mock_.request_count();
  const grpc::Status status = server_->Guidance("one-goal", &guidance);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "12 prompts")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "limit of 11")) << status.error_message();
  EXPECT_EQ(mock_.request_count(), sent_before);
}

}  // namespace
}  // namespace sgplan::faults
