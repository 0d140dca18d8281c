#include "llm_client/response_cache.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/sha256.h"
#include "llm_client/chat_json.h"
#include "llm_client/redis_response_cache.h"
#include "llm_client/sqlite_response_cache.h"
#include "nlohmann/json.hpp"

namespace sgplan::llm {

CacheStats ResponseCache::stats() const {
  CacheStats stats;
  stats.hits = hits_.load();
  stats.misses = misses_.load();
  stats.stores = stores_.load();
  stats.corrupt = corrupt_.load();
  stats.expired = expired_.load();
  stats.evicted = evicted_.load();
  stats.errors = errors_.load();
  return stats;
}

std::string CacheKeyFor(const ChatRequest& request) { return common::Sha256Hex(CanonicalRequestJson(request)); }

std::string EncodeCacheEntry(absl::string_view key, const CachedAnswer& answer) {
  nlohmann::json payload = {{"key", std::string(key)},
                            {"content", answer.content},
                            {"finish_reason", answer.finish_reason},
                            {"stored_at_unix_ms", absl::ToUnixMillis(answer.stored_at)},
                            {"usage",
                             {{"prompt_tokens", answer.usage.prompt_tokens},
                              {"completion_tokens", answer.usage.completion_tokens},
                              {"total_tokens", answer.usage.total_tokens}}}};
  std::string text = payload.dump();
  return absl::StrCat(common::Sha256Hex(text), "\n", text);
}

absl::StatusOr<CachedAnswer> DecodeCacheEntry(absl::string_view key, absl::string_view encoded) {
  size_t newline = encoded.find('\n');
  if (newline == absl::string_view::npos) return absl::DataLossError("cache entry has no checksum line");
  absl::string_view checksum = encoded.substr(0, newline);
  absl::string_view text = encoded.substr(newline + 1);
  if (common::Sha256Hex(text) != checksum) return absl::DataLossError("cache entry checksum mismatch");
  nlohmann::json payload = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  try {
    if (payload.is_discarded() || payload.at("key").get<std::string>() != key) {
      return absl::DataLossError("cache entry does not belong to its key");
    }
    CachedAnswer answer;
    answer.content = payload.at("content").get<std::string>();
    answer.finish_reason = payload.at("finish_reason").get<std::string>();
    answer.stored_at = absl::FromUnixMillis(payload.at("stored_at_unix_ms").get<int64_t>());
    const auto& usage = payload.at("usage");
    answer.usage.prompt_tokens = usage.at("prompt_tokens").get<int64_t>();
    answer.usage.completion_tokens = usage.at("completion_tokens").get<int64_t>();
    answer.usage.total_tokens = usage.at("total_tokens").get<int64_t>();
    return answer;
  } catch (const nlohmann::json::exception& e) {
    return absl::DataLossError(absl::StrCat("cache entry payload: ", e.what()));
  }
}

absl::StatusOr<std::unique_ptr<ResponseCache>> OpenResponseCache(absl::string_view url, CacheLimits limits) {
  if (url.empty() || url == "none") return std::unique_ptr<ResponseCache>();
  if (absl::StartsWith(url, "sqlite://")) {
    return SqliteResponseCache::Open(std::string(url.substr(9)), std::move(limits));
  }
  if (absl::StartsWith(url, "redis://")) return RedisResponseCache::Open(url, std::move(limits));
  return absl::InvalidArgumentError(
      absl::StrCat("cache url '", url, "': expected sqlite:///path, redis://host:port/db or none"));
}

}  // namespace sgplan::llm
