// llm_client: the plain request/response types of the OpenAI-compatible chat completions API.
#ifndef SGPLAN_LLM_CLIENT_CHAT_TYPES_H_
#define SGPLAN_LLM_CLIENT_CHAT_TYPES_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sgplan::llm {

struct ChatMessage {
  std::string role;  // "system", "user", "assistant"
  std::string content;
};

struct ChatRequest {
  std::string model;
  std::vector<ChatMessage> messages;
  double temperature = 0.0;
  std::optional<int32_t> max_tokens;
  std::optional<int64_t> seed;
  // Verbatim JSON for the `response_format` field, e.g. {"type":"json_object"}; empty = omitted.
  std::string response_format_json;
  // The prompt template version(s) that produced `messages`; part of the cache key, never sent.
  std::string template_version;
  // Requests at temperature > 0 bypass the cache unless this is set.
  bool cache_nonzero_temperature = false;
};

struct TokenUsage {
  int64_t prompt_tokens = 0;
  int64_t completion_tokens = 0;
  int64_t total_tokens = 0;
  TokenUsage& operator+=(const TokenUsage& other) {
    prompt_tokens += other.prompt_tokens;
    completion_tokens += other.completion_tokens;
    total_tokens += other.total_tokens;
    return *this;
  }
};

struct ChatResponse {
  std::string content;
  std::string finish_reason;
  TokenUsage usage;
  bool from_cache = false;
  int http_attempts = 0;  // HTTP requests made for this answer (0 when served from the cache)
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_CHAT_TYPES_H_
