#include "llm_client/llm_config.h"

#include <cstdlib>
#include <fstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/common/status_macros.h"

namespace sgplan::llm {
namespace {

absl::Status ReadSeconds(const EnvLookup& getenv, absl::string_view name, absl::Duration* out) {
  std::optional<std::string> value = getenv(name);
  if (!value || value->empty()) return absl::OkStatus();
  double seconds = 0;
  if (!absl::SimpleAtod(*value, &seconds) || !(seconds > 0)) {
    return absl::InvalidArgumentError(absl::StrCat(name, "='", *value, "': expected a positive number of seconds"));
  }
  *out = absl::Seconds(seconds);
  return absl::OkStatus();
}

absl::Status ReadCount(const EnvLookup& getenv, absl::string_view name, int64_t* out) {
  std::optional<std::string> value = getenv(name);
  if (!value || value->empty()) return absl::OkStatus();
  if (!absl::SimpleAtoi(*value, out)) {
    return absl::InvalidArgumentError(absl::StrCat(name, "='", *value, "': expected a whole number"));
  }
  return absl::OkStatus();
}

}  // namespace

std::string ChatCompletionsUrl(const LlmConfig& config) {
  absl::string_view base = config.base_url;
  while (absl::ConsumeSuffix(&base, "/")) {
  }
  return absl::StrCat(base, "/chat/completions");
}

absl::Status ValidateLlmConfig(const LlmConfig& config) {
  if (config.base_url.empty()) {
    return absl::InvalidArgumentError("llm base_url is empty (set SGPLAN_LLM_BASE_URL or OPENAI_BASE_URL)");
  }
  if (!absl::StartsWith(config.base_url, "http://") && !absl::StartsWith(config.base_url, "https://")) {
    return absl::InvalidArgumentError(
        absl::StrCat("llm base_url '", config.base_url, "' must start with http:// or https://"));
  }
  if (config.model.empty()) return absl::InvalidArgumentError("llm model is empty (set SGPLAN_LLM_MODEL)");
  if (config.connect_timeout <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError("llm connect_timeout must be positive");
  }
  if (config.request_timeout <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError("llm request_timeout must be positive");
  }
  if (config.retry.max_attempts < 1 || config.retry.max_attempts > 20) {
    return absl::InvalidArgumentError(
        absl::StrCat("llm retry.max_attempts=", config.retry.max_attempts, " must be in [1, 20]"));
  }
  if (config.retry.base_delay < absl::ZeroDuration() || config.retry.max_delay < config.retry.base_delay) {
    return absl::InvalidArgumentError("llm retry delays must satisfy 0 <= base_delay <= max_delay");
  }
  const std::string& cache = config.cache_url;
  if (!cache.empty() && cache != "none") {
    if (absl::StartsWith(cache, "sqlite://")) {
      if (cache.size() <= std::string("sqlite://").size()) {
        return absl::InvalidArgumentError(absl::StrCat("llm cache_url '", cache, "': missing the database path"));
      }
    } else if (!absl::StartsWith(cache, "redis://")) {
      return absl::InvalidArgumentError(
          absl::StrCat("llm cache_url '", cache, "': expected sqlite:///path, redis://host:port/db or none"));
    }
  }
  if (config.cache_max_entries < 1) return absl::InvalidArgumentError("llm cache_max_entries must be >= 1");
  if (config.cache_ttl <= absl::ZeroDuration()) return absl::InvalidArgumentError("llm cache_ttl must be positive");
  if (config.translation_attempts < 1 || config.translation_attempts > 10) {
    return absl::InvalidArgumentError(
        absl::StrCat("llm translation_attempts=", config.translation_attempts, " must be in [1, 10]"));
  }
  if (config.guidance_concurrency < 1 || config.guidance_concurrency > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat("llm guidance_concurrency=", config.guidance_concurrency, " must be in [1, 64]"));
  }
  if (config.max_response_bytes < kMinMaxResponseBytes || config.max_response_bytes > kMaxMaxResponseBytes) {
    return absl::InvalidArgumentError(absl::StrCat("llm max_response_bytes=", config.max_response_bytes,
                                                   " must be in [", kMinMaxResponseBytes, ", ", kMaxMaxResponseBytes,
                                                   "] (SGPLAN_LLM_MAX_RESPONSE_BYTES)"));
  }
  if (config.max_guidance_prompts < 1 || config.max_guidance_prompts > kMaxMaxGuidancePrompts) {
    return absl::InvalidArgumentError(absl::StrCat("llm max_guidance_prompts=", config.max_guidance_prompts,
                                                   " must be in [1, ", kMaxMaxGuidancePrompts,
                                                   "] (SGPLAN_LLM_MAX_GUIDANCE_PROMPTS)"));
  }
  return absl::OkStatus();
}

absl::StatusOr<LlmConfig> LlmConfigFromEnvironment(const EnvLookup& getenv, LlmConfig config,
                                                   absl::string_view default_cache_dir) {
  if (auto v = getenv("SGPLAN_LLM_BASE_URL"); v && !v->empty()) {
    config.base_url = *v;
  } else if (auto o = getenv("OPENAI_BASE_URL"); o && !o->empty()) {
    config.base_url = *o;
  }
  if (auto v = getenv("SGPLAN_LLM_MODEL"); v && !v->empty()) config.model = *v;
  if (auto v = getenv("OPENAI_API_KEY"); v && !v->empty()) {
    config.api_key = SecretString(std::string(absl::StripAsciiWhitespace(*v)));
  } else if (auto f = getenv("SGPLAN_LLM_API_KEY_FILE"); f && !f->empty()) {
    std::ifstream in(*f);
    std::string line;
    if (!in || !std::getline(in, line)) {
      // The file's path is named; its content never is.
      return absl::NotFoundError(absl::StrCat("SGPLAN_LLM_API_KEY_FILE='", *f, "' cannot be read"));
    }
    config.api_key = SecretString(std::string(absl::StripAsciiWhitespace(line)));
  }
  if (auto v = getenv("SGPLAN_LLM_CA_BUNDLE"); v && !v->empty()) config.ca_bundle_path = *v;
  if (auto v = getenv("SGPLAN_LLM_CACHE_URL"); v && !v->empty()) {
    config.cache_url = *v;
  } else if (config.cache_url.empty() && !default_cache_dir.empty()) {
    config.cache_url = absl::StrCat("sqlite://", default_cache_dir, "/llm_cache.db");
  }
  SGPLAN_RETURN_IF_ERROR(ReadSeconds(getenv, "SGPLAN_LLM_TIMEOUT_S", &config.request_timeout));
  SGPLAN_RETURN_IF_ERROR(ReadSeconds(getenv, "SGPLAN_LLM_CONNECT_TIMEOUT_S", &config.connect_timeout));
  if (auto v = getenv("SGPLAN_LLM_MAX_ATTEMPTS"); v && !v->empty()) {
    if (!absl::SimpleAtoi(*v, &config.retry.max_attempts)) {
      return absl::InvalidArgumentError(absl::StrCat("SGPLAN_LLM_MAX_ATTEMPTS='", *v, "': expected an integer"));
    }
  }
  SGPLAN_RETURN_IF_ERROR(ReadCount(getenv, "SGPLAN_LLM_MAX_RESPONSE_BYTES", &config.max_response_bytes));
  SGPLAN_RETURN_IF_ERROR(ReadCount(getenv, "SGPLAN_LLM_MAX_GUIDANCE_PROMPTS", &config.max_guidance_prompts));
  SGPLAN_RETURN_IF_ERROR(ValidateLlmConfig(config));
  return config;
}

EnvLookup ProcessEnvironment() {
  return [](absl::string_view name) -> std::optional<std::string> {
    const char* value = std::getenv(std::string(name).c_str());
    if (value == nullptr) return std::nullopt;
    return std::string(value);
  };
}

}  // namespace sgplan::llm
