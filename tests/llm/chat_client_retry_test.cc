// The chat client against the scripted mock: answers parsed, retries on 408/409/429/5xx/transport errors with
// growing delays and Retry-After honoured, no retry on other 4xx, timeouts and cancellation honoured promptly.
#include <thread>

#include "gtest/gtest.h"
#include "llm_client/chat_client.h"
#include "llm_client/curl_transport.h"
#include "nlohmann/json.hpp"
#include "tests/llm/llm_test_config.h"
#include "tests/llm/mock_llm_server.h"

namespace sgplan::llm {
namespace {

using testing::MockConfig;
using testing::MockLlmServer;
using testing::MockReply;

ChatRequest Ask(const std::string& text) {
  ChatRequest request;
  request.messages = {{"system", "You are terse."}, {"user", text}};
  return request;
}

std::vector<absl::Duration> Gaps(const MockLlmServer& server) {
  std::vector<absl::Duration> gaps;
  auto recorded = server.requests();
  for (size_t i = 1; i < recorded.size(); ++i) gaps.push_back(recorded[i].arrived - recorded[i - 1].arrived);
  return gaps;
}

class ChatClientTest : public ::testing::Test {
 protected:
  MockLlmServer server_;
  CurlTransport transport_;
  ChatClient Client(LlmConfig config) { return ChatClient(std::move(config), &transport_, nullptr); }
  ChatClient Client() { return Client(MockConfig(server_.base_url())); }
};

TEST_F(ChatClientTest, SendsTheChatRequestAndParsesContentFinishReasonAndUsage) {
  server_.AddRule("capital", {MockReply::Answer("Paris")});
  LlmConfig config = MockConfig(server_.base_url());
  config.max_tokens = 64;
  config.seed = 7;
  config.api_key = SecretString("sk-visible-only-in-header");
  ChatClient client = Client(config);
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("What is the capital of France?"));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->content, "Paris");
  EXPECT_EQ(response->finish_reason, "stop");
  EXPECT_GT(response->usage.prompt_tokens, 0);
  EXPECT_EQ(response->http_attempts, 1);
  ASSERT_EQ(server_.request_count(), 1);
  const auto sent = nlohmann::json::parse(server_.requests()[0].body);
  EXPECT_EQ(sent["model"], "mock-gpt");
  EXPECT_EQ(sent["temperature"], 0.0);
  EXPECT_EQ(sent["max_tokens"], 64);
  EXPECT_EQ(sent["seed"], 7);
  EXPECT_EQ(sent["messages"].size(), 2u);
  EXPECT_FALSE(sent.contains("response_format"));
  EXPECT_EQ(server_.requests()[0].authorization, "Bearer sk-visible-only-in-header");
}

TEST_F(ChatClientTest, SendsResponseFormatWhenAsked) {
  server_.AddRule("", {MockReply::Answer("{}")});
  ChatClient client = Client();
  ChatRequest request = Ask("json please");
  request.response_format_json = R"({"type":"json_object"})";
  ASSERT_TRUE(client.Complete(request).ok());
  EXPECT_EQ(nlohmann::json::parse(server_.requests()[0].body)["response_format"]["type"], "json_object");
}

TEST_F(ChatClientTest, RetriesServerErrorsWithGrowingDelays) {
  server_.AddRule("", {MockReply::Error(500, "boom"), MockReply::Error(502, "bad gateway"),
                       MockReply::Error(503, "overloaded"), MockReply::Answer("finally")});
  LlmConfig config = MockConfig(server_.base_url());
  config.retry.base_delay = absl::Milliseconds(40);
  ChatClient client = Client(config);
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->content, "finally");
  EXPECT_EQ(response->http_attempts, 4);
  ASSERT_EQ(server_.request_count(), 4);
  std::vector<absl::Duration> gaps = Gaps(server_);
  ASSERT_EQ(gaps.size(), 3u);
  // Delay k is jittered within [base*2^(k-1)/2, base*2^(k-1)]: each is at least its lower bound, and the third
  // (>= 80 ms) necessarily exceeds the first's upper bound (40 ms) plus slack.
  EXPECT_GE(gaps[0], absl::Milliseconds(20));
  EXPECT_GE(gaps[1], absl::Milliseconds(40));
  EXPECT_GE(gaps[2], absl::Milliseconds(80));
  EXPECT_GT(gaps[2], gaps[0]);
  EXPECT_EQ(client.stats().retries, 3);
}

TEST_F(ChatClientTest, RetriesRateLimitHonouringRetryAfter) {
  MockReply limited = MockReply::Error(429, "slow down");
  limited.headers = {{"Retry-After", "1"}};
  server_.AddRule("", {limited, MockReply::Answer("ok")});
  ChatClient client = Client();  // base delay 20 ms: the wait comes from Retry-After
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  ASSERT_TRUE(response.ok()) << response.status();
  ASSERT_EQ(server_.request_count(), 2);
  EXPECT_GE(Gaps(server_)[0], absl::Milliseconds(950));
}

TEST_F(ChatClientTest, RetriesTimeoutAndConflictStatuses) {
  server_.AddRule(
      "", {MockReply::Error(408, "request timeout"), MockReply::Error(409, "conflict"), MockReply::Answer("ok")});
  ChatClient client = Client();
  ASSERT_TRUE(client.Complete(Ask("hello")).ok());
  EXPECT_EQ(server_.request_count(), 3);
}

TEST_F(ChatClientTest, RetryAfterBeyondTheLimitFailsAtOnce) {
  MockReply limited = MockReply::Error(429, "come back tomorrow");
  limited.headers = {{"Retry-After", "86400"}};
  server_.AddRule("", {limited});
  ChatClient client = Client();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_NE(response.status().message().find("come back tomorrow"), std::string::npos);
  EXPECT_NE(response.status().message().find("retry after"), std::string::npos);
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_F(ChatClientTest, DoesNotRetryBadRequest) {
  server_.AddRule("", {MockReply::Error(400, "maximum context length exceeded")});
  ChatClient client = Client();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(response.status().message().find("maximum context length exceeded"), std::string::npos);
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_F(ChatClientTest, DoesNotRetryUnauthorized) {
  server_.AddRule("", {MockReply::Error(401, "invalid api key")});
  ChatClient client = Client();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_F(ChatClientTest, GivesUpAfterMaxAttempts) {
  server_.AddRule("", {MockReply::Error(503, "overloaded")});
  LlmConfig config = MockConfig(server_.base_url());
  config.retry.max_attempts = 3;
  ChatClient client = Client(config);
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(response.status().message().find("gave up after 3 attempts"), std::string::npos);
  EXPECT_NE(response.status().message().find("overloaded"), std::string::npos);
  EXPECT_EQ(server_.request_count(), 3);
  EXPECT_EQ(client.stats().failures, 1);
}

TEST_F(ChatClientTest, ErrorObjectInSuccessfulBodyCarriesTheServerMessage) {
  MockReply reply;
  reply.raw_body = R"({"error": {"message": "model 'mock-gpt' is not loaded"}})";
  server_.AddRule("", {reply});
  ChatClient client = Client();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  ASSERT_FALSE(response.ok());
  EXPECT_NE(response.status().message().find("model 'mock-gpt' is not loaded"), std::string::npos);
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_F(ChatClientTest, MalformedJsonIsRetried) {
  MockReply garbage;
  garbage.raw_body = R"({"choices": [{"message": {"content": "trunc)";
  server_.AddRule("", {garbage, MockReply::Answer("whole")});
  ChatClient client = Client();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->content, "whole");
  EXPECT_EQ(response->http_attempts, 2);
}

TEST_F(ChatClientTest, PersistentNonsenseEndsInDataLoss) {
  MockReply garbage;
  garbage.raw_body = "<html>proxy error</html>";
  server_.AddRule("", {garbage});
  LlmConfig config = MockConfig(server_.base_url());
  config.retry.max_attempts = 2;
  ChatClient client = Client(config);
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(server_.request_count(), 2);
}

TEST_F(ChatClientTest, DroppedConnectionIsRetried) {
  MockReply dropped;
  dropped.drop_connection = true;
  server_.AddRule("", {dropped, MockReply::Answer("reconnected")});
  ChatClient client = Client();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->content, "reconnected");
  EXPECT_EQ(server_.request_count(), 2);
}

TEST_F(ChatClientTest, RefusedConnectionEndsUnavailable) {
  int dead_port = 0;
  {
    MockLlmServer gone;
    dead_port = gone.port();
  }
  LlmConfig config = MockConfig("http://127.0.0.1:" + std::to_string(dead_port) + "/v1");
  config.retry.max_attempts = 2;
  ChatClient client = Client(config);
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(client.stats().http_attempts, 2);
}

TEST_F(ChatClientTest, SlowAnswerPastTheTimeoutFailsPromptly) {
  MockReply slow = MockReply::Answer("too late");
  slow.delay = absl::Seconds(4);
  server_.AddRule("", {slow});
  LlmConfig config = MockConfig(server_.base_url());
  config.request_timeout = absl::Milliseconds(200);
  config.retry.max_attempts = 1;
  ChatClient client = Client(config);
  absl::Time start = absl::Now();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  EXPECT_EQ(response.status().code(), absl::StatusCode::kDeadlineExceeded) << response.status();
  EXPECT_LT(absl::Now() - start, absl::Seconds(2));  // generous: the server would answer after 4 s
}

TEST_F(ChatClientTest, TimedOutAttemptsAreRetried) {
  MockReply slow = MockReply::Answer("too late");
  slow.delay = absl::Seconds(2);
  server_.AddRule("", {slow, MockReply::Answer("in time")});
  LlmConfig config = MockConfig(server_.base_url());
  config.request_timeout = absl::Milliseconds(200);
  ChatClient client = Client(config);
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"));
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->content, "in time");
}

TEST_F(ChatClientTest, CancellationAbortsATransferInFlight) {
  MockReply slow = MockReply::Answer("never read");
  slow.delay = absl::Seconds(4);
  server_.AddRule("", {slow});
  ChatClient client = Client();
  CancellationToken cancel;
  std::thread canceller([&] {
    absl::SleepFor(absl::Milliseconds(100));
    cancel.Cancel();
  });
  absl::Time start = absl::Now();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"), &cancel);
  canceller.join();
  EXPECT_EQ(response.status().code(), absl::StatusCode::kCancelled) << response.status();
  EXPECT_LT(absl::Now() - start, absl::Seconds(2));
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_F(ChatClientTest, CancellationInterruptsTheBackoffWait) {
  MockReply limited = MockReply::Error(429, "wait");
  limited.headers = {{"Retry-After", "4"}};
  server_.AddRule("", {limited});
  ChatClient client = Client();
  CancellationToken cancel;
  std::thread canceller([&] {
    absl::SleepFor(absl::Milliseconds(150));
    cancel.Cancel();
  });
  absl::Time start = absl::Now();
  absl::StatusOr<ChatResponse> response = client.Complete(Ask("hello"), &cancel);
  canceller.join();
  EXPECT_EQ(response.status().code(), absl::StatusCode::kCancelled);
  EXPECT_LT(absl::Now() - start, absl::Seconds(2));
  EXPECT_EQ(server_.request_count(), 1);
}

TEST_F(ChatClientTest, KeepAliveReusesOneConnection) {
  server_.AddRule("", {MockReply::Answer("one")});
  ChatClient client = Client();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(client.Complete(Ask("hello " + std::to_string(i))).ok());
  EXPECT_EQ(server_.request_count(), 3);
  EXPECT_EQ(transport_.connections_opened(), 1);
}

}  // namespace
}  // namespace sgplan::llm
