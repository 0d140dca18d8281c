#include "llm_client/redis_response_cache.h"

#include <algorithm>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::llm {
namespace {

constexpr absl::string_view kEntryPrefix = "sgplan:llm:";
constexpr const char* kIndexKey = "sgplan:llm:index";

}  // namespace

absl::StatusOr<std::unique_ptr<ResponseCache>> RedisResponseCache::Open(absl::string_view url, CacheLimits limits) {
  SGPLAN_ASSIGN_OR_RETURN(redis::Endpoint endpoint, redis::ParseRedisUrl(url, "redis cache url"));
  SGPLAN_ASSIGN_OR_RETURN(std::unique_ptr<redis::Connection> connection,
                          redis::Connection::Open(std::move(endpoint), "llm cache"));
  return std::unique_ptr<ResponseCache>(new RedisResponseCache(std::move(connection), std::move(limits)));
}

RedisResponseCache::~RedisResponseCache() = default;

std::string RedisResponseCache::Describe() const { return connection_->Describe(); }

absl::StatusOr<std::optional<CachedAnswer>> RedisResponseCache::Lookup(absl::string_view key) {
  const std::string entry_key = absl::StrCat(kEntryPrefix, key);
  absl::StatusOr<redis::Value> get = connection_->Run({"GET", entry_key});
  if (!get.ok()) {
    errors_++;
    return get.status();
  }
  if (get->is_nil()) {
    misses_++;
    return std::optional<CachedAnswer>();
  }
  absl::StatusOr<CachedAnswer> answer =
      get->kind == redis::Value::Kind::kString ? DecodeCacheEntry(key, get->str) : absl::DataLossError("not a string");
  const bool expired = answer.ok() && limits_.clock() - answer->stored_at > limits_.ttl;
  if (!answer.ok() || expired) {
    (answer.ok() ? expired_ : corrupt_)++;
    misses_++;
    (void)connection_->RunAll({{"DEL", entry_key}, {"ZREM", kIndexKey, entry_key}});
    return std::optional<CachedAnswer>();
  }
  hits_++;
  return std::optional<CachedAnswer>(*std::move(answer));
}

absl::Status RedisResponseCache::Store(absl::string_view key, const CachedAnswer& answer) {
  const std::string entry_key = absl::StrCat(kEntryPrefix, key);
  const int64_t ttl_ms = std::max<int64_t>(1, absl::ToInt64Milliseconds(limits_.ttl));
  absl::StatusOr<std::vector<redis::Value>> stored =
      connection_->RunAll({{"SET", entry_key, EncodeCacheEntry(key, answer), "PX", absl::StrCat(ttl_ms)},
                           {"ZADD", kIndexKey, absl::StrCat(absl::ToUnixMillis(answer.stored_at)), entry_key}});
  if (!stored.ok()) {
    errors_++;
    return stored.status();
  }
  stores_++;
  TrimIndex();
  return absl::OkStatus();
}

void RedisResponseCache::TrimIndex() {
  absl::StatusOr<redis::Value> count = connection_->Run({"ZCARD", kIndexKey});
  if (!count.ok() || count->kind != redis::Value::Kind::kInteger) return;
  const int64_t excess = count->integer - limits_.max_entries;
  if (excess <= 0) return;
  // Oldest first; entries that already expired by TTL are dropped from the index the same way.
  absl::StatusOr<redis::Value> oldest = connection_->Run({"ZRANGE", kIndexKey, "0", absl::StrCat(excess - 1)});
  if (!oldest.ok() || oldest->kind != redis::Value::Kind::kArray) return;
  for (const redis::Value& victim : oldest->elements) {
    (void)connection_->RunAll({{"DEL", victim.str}, {"ZREM", kIndexKey, victim.str}});
    evicted_++;
  }
}

}  // namespace sgplan::llm
