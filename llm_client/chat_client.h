// llm_client: the chat completions client. Fills defaults from LlmConfig, answers from the response cache
// when it can, otherwise POSTs {base_url}/chat/completions with retries (retry_policy.h) and stores the answer.
// Thread-safe: one client serves many concurrent requests. The API key goes only into the Authorization
// header; every message that leaves this class has it redacted.
#ifndef SGPLAN_LLM_CLIENT_CHAT_CLIENT_H_
#define SGPLAN_LLM_CLIENT_CHAT_CLIENT_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "llm_client/cancellation.h"
#include "llm_client/chat_types.h"
#include "llm_client/http_transport.h"
#include "llm_client/llm_config.h"
#include "llm_client/response_cache.h"

namespace sgplan::llm {

struct ChatClientStats {
  int64_t requests = 0;       // Complete() calls
  int64_t http_attempts = 0;  // POSTs made
  int64_t retries = 0;        // POSTs after the first, per request
  int64_t cache_hits = 0;
  int64_t failures = 0;      // Complete() calls that returned an error
  int64_t total_tokens = 0;  // spent by the endpoint (cached answers cost none)
};

class ChatClient {
 public:
  using LogFn = std::function<void(absl::string_view line)>;
  // `transport` must outlive the client; `cache` may be null (no caching).
  ChatClient(LlmConfig config, HttpTransport* transport, ResponseCache* cache, LogFn log = nullptr);

  absl::StatusOr<ChatResponse> Complete(ChatRequest request, const CancellationToken* cancel = nullptr);

  ChatClientStats stats() const;
  const LlmConfig& config() const { return config_; }
  ResponseCache* cache() const { return cache_; }

 private:
  absl::StatusOr<ChatResponse> CompleteOverHttp(const ChatRequest& request, const CancellationToken* cancel);
  std::string Redact(absl::string_view text) const;
  absl::Status RedactStatus(const absl::Status& status) const;
  void Log(absl::string_view line) const;
  double UnitRandom();

  const LlmConfig config_;
  const std::string url_;
  HttpTransport* const transport_;
  ResponseCache* const cache_;
  const LogFn log_;
  absl::Mutex random_mutex_;
  std::mt19937_64 random_ ABSL_GUARDED_BY(random_mutex_);
  std::atomic<int64_t> requests_{0}, http_attempts_{0}, retries_{0}, cache_hits_{0}, failures_{0}, total_tokens_{0};
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_CHAT_CLIENT_H_
