// llm_client: the shared response cache on Redis, so several server replicas reuse each other's answers.
// Entries are `sgplan:llm:<key>` strings with a TTL; a sorted set `sgplan:llm:index` (by store time) enforces
// the size limit. One connection (redis/redis_connection.h), reopened when it breaks.
#ifndef SGPLAN_LLM_CLIENT_REDIS_RESPONSE_CACHE_H_
#define SGPLAN_LLM_CLIENT_REDIS_RESPONSE_CACHE_H_

#include <memory>
#include <string>

#include "llm_client/response_cache.h"
#include "redis/redis_connection.h"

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
  RedisResponseCache(std::unique_ptr<redis::Connection> connection, CacheLimits limits)
      : connection_(std::move(connection)), limits_(std::move(limits)) {}
  // Drops the oldest entries beyond the size limit.
  void TrimIndex();

  const std::unique_ptr<redis::Connection> connection_;
  const CacheLimits limits_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_REDIS_RESPONSE_CACHE_H_
