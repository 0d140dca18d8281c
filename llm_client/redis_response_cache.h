// llm_client: the shared response cache on Redis, so several server replicas reuse each other's answers.
// Entries are `sgplan:llm:<key>` strings with a TTL; a sorted set `sgplan:llm:index` (by store time) enforces
// the size limit. One connection, serialised by a mutex, reconnected once when it breaks.
#pragma once

#include <memory>
#include <string>

#include "absl/synchronization/mutex.h"
#include "llm_client/response_cache.h"

struct redisContext;

namespace sgplan::llm {

class RedisResponseCache : public ResponseCache {
 public:
  // url: redis://[:password@]host:port[/db]
  static absl::StatusOr<std::unique_ptr<ResponseCache>> Open(absl::string_view url, CacheLimits limits);
  ~RedisResponseCache() override;

  absl::StatusOr<std::optional<CachedAnswer>> Lookup(absl::string_view key) override;
  absl::Status Store(absl::string_view key, const CachedAnswer& answer) override;
  std::string Describe() const override;

 private:
  struct Endpoint {
    std::string host;
    int port = 6379;
    int db = 0;
    std::string password;
  };
  RedisResponseCache(Endpoint endpoint, CacheLimits limits)
      : endpoint_(std::move(endpoint)), limits_(std::move(limits)) {}
  absl::Status ConnectLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  absl::Status EnsureConnectedLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  absl::Mutex mutex_;
  redisContext* context_ ABSL_GUARDED_BY(mutex_) = nullptr;
  const Endpoint endpoint_;
  const CacheLimits limits_;
};

}  // namespace sgplan::llm
