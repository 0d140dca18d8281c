// llm_client: configuration of the LLM endpoint, retries, timeouts and response cache, read from the
// environment (or set by the server) and validated once.
//   SGPLAN_LLM_BASE_URL (or OPENAI_BASE_URL)  e.g. https://api.openai.com/v1, http://127.0.0.1:8000/v1
//   OPENAI_API_KEY or SGPLAN_LLM_API_KEY_FILE (a file whose first line is the key); none for local servers
//   SGPLAN_LLM_MODEL, SGPLAN_LLM_CACHE_URL (sqlite:///path/cache.db | redis://host:port/db | none),
//   SGPLAN_LLM_TIMEOUT_S, SGPLAN_LLM_CONNECT_TIMEOUT_S, SGPLAN_LLM_MAX_ATTEMPTS, SGPLAN_LLM_CA_BUNDLE,
//   SGPLAN_LLM_MAX_RESPONSE_BYTES, SGPLAN_LLM_MAX_GUIDANCE_PROMPTS.
#ifndef SGPLAN_LLM_CLIENT_LLM_CONFIG_H_
#define SGPLAN_LLM_CLIENT_LLM_CONFIG_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "llm_client/retry_policy.h"
#include "llm_client/secret_string.h"

namespace sgplan::llm {

inline constexpr int64_t kDefaultMaxResponseBytes = int64_t{4} << 20;
inline constexpr int64_t kMinMaxResponseBytes = 1024;
inline constexpr int64_t kMaxMaxResponseBytes = int64_t{1} << 30;
inline constexpr int64_t kDefaultMaxGuidancePrompts = 1024;
inline constexpr int64_t kMaxMaxGuidancePrompts = 1 << 20;

struct LlmConfig {
  std::string base_url;  // without the trailing "/chat/completions"
  std::string model = "gpt-4";
  SecretString api_key;  // empty: no Authorization header
  absl::Duration connect_timeout = absl::Seconds(10);
  absl::Duration request_timeout = absl::Seconds(120);  // per HTTP attempt
  RetryPolicy retry;
  std::string ca_bundle_path;
  // "" or "none": no cache; "sqlite:///abs/path.db"; "redis://host:port[/db]".
  std::string cache_url;
  int64_t cache_max_entries = 100000;
  absl::Duration cache_ttl = absl::Hours(24 * 30);
  int translation_attempts = 3;  // checker-driven re-prompts, first included
  int guidance_concurrency = 4;  // requests in flight while generating guidance
  // Largest response body read from the endpoint, counted both as received (compressed) and as decoded: beyond
  // it the transfer is aborted (RESOURCE_EXHAUSTED), so a compressed or endless body cannot exhaust memory.
  int64_t max_response_bytes = kDefaultMaxResponseBytes;
  // Prompts one guidance generation may send (rooms x guided automaton states); beyond it none is sent.
  int64_t max_guidance_prompts = kDefaultMaxGuidancePrompts;
  std::optional<int32_t> max_tokens;
  std::optional<int64_t> seed;
};

// The chat completions URL for the configured base.
std::string ChatCompletionsUrl(const LlmConfig& config);

// Checks every field; messages name the field (and the environment variable it came from).
absl::Status ValidateLlmConfig(const LlmConfig& config);

// Reads the variables above through `getenv` (injectable for tests); starts from `defaults`.
// `default_cache_dir` (the server's state directory) makes the default cache sqlite://<dir>/llm_cache.db.
using EnvLookup = std::function<std::optional<std::string>(absl::string_view name)>;
absl::StatusOr<LlmConfig> LlmConfigFromEnvironment(const EnvLookup& getenv, LlmConfig defaults = {},
                                                   absl::string_view default_cache_dir = "");
// The process environment.
EnvLookup ProcessEnvironment();

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_LLM_CONFIG_H_
