// The chat client's response body limit against the scripted mock: a gzip body that inflates to gigabytes, a
// chunked body that never ends, a compressed one that never ends but decodes to nothing, and a reply over the limit
// (compressed or with its Content-Length) are each stopped at max_response_bytes
// (RESOURCE_EXHAUSTED, one attempt, no retry) within seconds and without the process growing; a reply under the
// limit is read whole. And untrusted text echoed into errors (the endpoint's error message) is cut to an excerpt
// that states its full size.
#include <sys/resource.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>

#include "core/common/text_excerpt.h"
#include "gtest/gtest.h"
#include "llm_client/chat_client.h"
#include "llm_client/curl_transport.h"
#include "llm_client/llm_config.h"
#include "tests/llm/llm_test_config.h"
#include "tests/llm/mock_llm_server.h"

namespace sgplan::llm {
namespace {

using testing::MockConfig;
using testing::MockLlmServer;
using testing::MockReply;
using Clock = std::chrono::steady_clock;

constexpr int64_t kLimit = int64_t{4} << 20;

ChatRequest Ask() {
  ChatRequest request;
  request.messages = {{"user", "answer"}};
  return request;
}

// Peak resident set of this process so far, in bytes.
int64_t PeakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return int64_t{usage.ru_maxrss} * 1024;
}

class ResponseLimitTest : public ::testing::Test {
 protected:
  absl::StatusOr<ChatResponse> Complete() {
    LlmConfig config = MockConfig(server_.base_url());
    config.max_response_bytes = kLimit;
    config.request_timeout = absl::Seconds(30);  // the limit, not the timeout, must end an oversized body
    ChatClient client(config, &transport_, nullptr);
    const auto start = Clock::now();
    absl::StatusOr<ChatResponse> response = client.Complete(Ask());
    elapsed_ms_ = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count();
    return response;
  }
  void ExpectStoppedAtTheLimit(const absl::StatusOr<ChatResponse>& response) {
    EXPECT_TRUE(absl::IsResourceExhausted(response.status())) << response.status();
    EXPECT_NE(response.status().message().find("over the limit of 4194304 bytes"), absl::string_view::npos)
        << response.status();
    EXPECT_NE(response.status().message().find("--llm-max-response-bytes"), absl::string_view::npos);
    EXPECT_EQ(server_.request_count(), 1) << "an oversized body is not retried";
    EXPECT_LT(elapsed_ms_, 10000);
  }

  MockLlmServer server_;
  CurlTransport transport_;
  long elapsed_ms_ = 0;
};

TEST_F(ResponseLimitTest, GzipBodyInflatingToThreeGigabytesStopsAtTheDecodedLimit) {
  server_.AddRule("", {MockReply::GzipBomb(int64_t{3} << 30)});
  const int64_t peak_before = PeakRssBytes();
  absl::StatusOr<ChatResponse> response = Complete();
  ExpectStoppedAtTheLimit(response);
  EXPECT_NE(response.status().message().find("decoded"), absl::string_view::npos) << response.status();
  EXPECT_LT(PeakRssBytes() - peak_before, int64_t{256} << 20) << "the body was inflated beyond the limit";
}

// The same construction, small: proves the mock's gzip body is valid and decoded (zeros are not JSON).
TEST_F(ResponseLimitTest, GzipBodyUnderTheLimitIsInflatedWhole) {
  server_.AddRule("", {MockReply::GzipBomb(int64_t{2} << 20)});
  absl::StatusOr<ChatResponse> response = Complete();
  EXPECT_TRUE(absl::IsDataLoss(response.status())) << response.status();
  EXPECT_NE(response.status().message().find("(2097152 bytes)"), absl::string_view::npos) << response.status();
}

TEST_F(ResponseLimitTest, EndlessChunkedBodyStopsAtTheLimit) {
  server_.AddRule("", {MockReply::EndlessChunks()});
  absl::StatusOr<ChatResponse> response = Complete();
  ExpectStoppedAtTheLimit(response);
  EXPECT_LT(server_.body_bytes_sent(), int64_t{64} << 20);
}

// Decoded, this body never grows: only the count of bytes as received can stop it before the timeout.
TEST_F(ResponseLimitTest, EndlessCompressedBodyThatDecodesToNothingStopsAtTheReceivedLimit) {
  server_.AddRule("", {MockReply::EndlessEmptyGzip()});
  absl::StatusOr<ChatResponse> response = Complete();
  ExpectStoppedAtTheLimit(response);
  EXPECT_NE(response.status().message().find("as received"), absl::string_view::npos) << response.status();
  EXPECT_LT(server_.body_bytes_sent(), int64_t{64} << 20);
}

// Sent compressed (the mock compresses JSON for clients that accept gzip): stopped as it is decoded.
TEST_F(ResponseLimitTest, TenMegabyteReplyStopsAtTheDecodedLimit) {
  server_.AddRule("", {MockReply::Answer(std::string(10'000'000, 'x'))});
  ExpectStoppedAtTheLimit(Complete());
}

// Sent uncompressed: refused from its Content-Length before any of the body is read.
TEST_F(ResponseLimitTest, TenMegabyteUncompressedReplyIsRefusedFromItsContentLength) {
  MockReply reply = MockReply::Answer(std::string(10'000'000, 'x'));
  reply.content_type = "application/octet-stream";
  server_.AddRule("", {reply});
  absl::StatusOr<ChatResponse> response = Complete();
  ExpectStoppedAtTheLimit(response);
  EXPECT_NE(response.status().message().find("Content-Length"), absl::string_view::npos) << response.status();
}

TEST_F(ResponseLimitTest, ReplyUnderTheLimitIsReadWhole) {
  server_.AddRule("", {MockReply::Answer(std::string(3'000'000, 'x'))});
  absl::StatusOr<ChatResponse> response = Complete();
  ASSERT_TRUE(response.ok()) << response.status();
  EXPECT_EQ(response->content.size(), 3'000'000u);
}

TEST_F(ResponseLimitTest, HugeEndpointErrorMessageIsEchoedAsAnExcerpt) {
  server_.AddRule("", {MockReply::Error(400, std::string(3'000'000, 'e'))});
  absl::StatusOr<ChatResponse> response = Complete();
  EXPECT_TRUE(absl::IsInvalidArgument(response.status())) << response.status().code();
  EXPECT_LT(response.status().message().size(), 400u);
  EXPECT_NE(response.status().message().find("(3000000 bytes)"), absl::string_view::npos)
      << response.status().message().substr(0, 400);
}

TEST(LlmLimitSettingsTest, EnvironmentSetsTheLimitsAndOutOfRangeValuesNameTheVariable) {
  std::map<std::string, std::string> env = {{"SGPLAN_LLM_BASE_URL", "http://127.0.0.1:1/v1"},
                                            {"SGPLAN_LLM_MAX_RESPONSE_BYTES", "65536"},
                                            {"SGPLAN_LLM_MAX_GUIDANCE_PROMPTS", "9"}};
  const EnvLookup lookup = [&env](absl::string_view name) -> std::optional<std::string> {
    auto it = env.find(std::string(name));
    return it == env.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
  absl::StatusOr<LlmConfig> config = LlmConfigFromEnvironment(lookup);
  ASSERT_TRUE(config.ok()) << config.status();
  EXPECT_EQ(config->max_response_bytes, 65536);
  EXPECT_EQ(config->max_guidance_prompts, 9);
  EXPECT_EQ(LlmConfig{}.max_response_bytes, int64_t{4} << 20);
  EXPECT_EQ(LlmConfig{}.max_guidance_prompts, 1024);
  env["SGPLAN_LLM_MAX_RESPONSE_BYTES"] = "10";
  EXPECT_NE(LlmConfigFromEnvironment(lookup).status().message().find("SGPLAN_LLM_MAX_RESPONSE_BYTES"),
            absl::string_view::npos);
  env["SGPLAN_LLM_MAX_RESPONSE_BYTES"] = "65536";
  env["SGPLAN_LLM_MAX_GUIDANCE_PROMPTS"] = "zero";
  EXPECT_NE(LlmConfigFromEnvironment(lookup).status().message().find("SGPLAN_LLM_MAX_GUIDANCE_PROMPTS"),
            absl::string_view::npos);
}

TEST(TextExcerptTest, ShortTextIsKeptAndLongTextIsCutWithItsSize) {
  EXPECT_EQ(Excerpt("short"), "short");
  const std::string cut = Excerpt(std::string(1000, 'a'));
  EXPECT_EQ(cut, std::string(200, 'a') + "\xE2\x80\xA6 (1000 bytes)");
}

TEST(TextExcerptTest, CutNeverSplitsAMultiByteCharacter) {
  std::string text = std::string(199, 'a') + "\xC3\xA9" + std::string(100, 'b');  // "é" spans bytes 199..200
  const std::string cut = Excerpt(text);
  EXPECT_EQ(cut.substr(0, 200), std::string(199, 'a') + "\xE2");  // the cut is before "é", then "…"
  EXPECT_EQ(cut.find("\xC3"), std::string::npos);
}

}  // namespace
}  // namespace sgplan::llm
