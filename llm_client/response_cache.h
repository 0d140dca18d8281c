// llm_client: the exact-match response cache. Key = SHA-256 of the canonical request JSON (model, messages,
// temperature, max_tokens, seed, response_format, template version). Backends: SQLite (embedded, persistent,
// sqlite_response_cache.h) and Redis (shared by replicas, redis_response_cache.h); OpenResponseCache picks
// one by URL. Entries carry a checksum: a corrupted entry is detected, counted, removed and treated as a miss.
#ifndef SGPLAN_LLM_CLIENT_RESPONSE_CACHE_H_
#define SGPLAN_LLM_CLIENT_RESPONSE_CACHE_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "llm_client/chat_types.h"

namespace sgplan::llm {

struct CachedAnswer {
  std::string content;
  std::string finish_reason;
  TokenUsage usage;
  absl::Time stored_at;
};

struct CacheStats {
  int64_t hits = 0;
  int64_t misses = 0;
  int64_t stores = 0;
  int64_t corrupt = 0;  // entries that failed their checksum or did not decode
  int64_t expired = 0;  // entries older than the TTL
  int64_t evicted = 0;  // entries removed to stay within the size limit
  int64_t errors = 0;   // backend failures (the request then goes to the endpoint)
  int64_t pending = 0;  // stores queued, not yet in the backend (write_behind_cache.h)
  int64_t dropped = 0;  // stores never written: the queue was full, or still queued at shutdown
};

struct CacheLimits {
  int64_t max_entries = 100000;
  absl::Duration ttl = absl::Hours(24 * 30);
  std::function<absl::Time()> clock = [] { return absl::Now(); };  // injectable for TTL tests
};

class ResponseCache {
 public:
  virtual ~ResponseCache() = default;
  // nullopt on a miss (absent, expired or corrupt); an error only when the backend itself fails.
  virtual absl::StatusOr<std::optional<CachedAnswer>> Lookup(absl::string_view key) = 0;
  virtual absl::Status Store(absl::string_view key, const CachedAnswer& answer) = 0;
  virtual std::string Describe() const = 0;  // e.g. "sqlite:///var/lib/sgplan/llm_cache.db"

  virtual CacheStats stats() const;
  void CountError() { errors_++; }

 protected:
  std::atomic<int64_t> hits_{0}, misses_{0}, stores_{0}, corrupt_{0}, expired_{0}, evicted_{0}, errors_{0};
};

// The cache key of a request (64 hex characters).
std::string CacheKeyFor(const ChatRequest& request);

// Entry encoding shared by the backends: "<sha256 of payload>\n<payload JSON>"; the payload repeats the key so
// an entry stored under the wrong key is caught too.
std::string EncodeCacheEntry(absl::string_view key, const CachedAnswer& answer);
// kDataLoss when the checksum, the JSON or the key does not match.
absl::StatusOr<CachedAnswer> DecodeCacheEntry(absl::string_view key, absl::string_view encoded);

// "sqlite:///path/to.db" or "redis://host:port[/db]"; "" or "none" gives nullptr.
absl::StatusOr<std::unique_ptr<ResponseCache>> OpenResponseCache(absl::string_view url, CacheLimits limits);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_RESPONSE_CACHE_H_
