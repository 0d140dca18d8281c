#include "llm_client/redis_response_cache.h"

#include <hiredis/hiredis.h>

#include <sys/time.h>

#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace sgplan::llm {
namespace {

constexpr absl::string_view kEntryPrefix = "sgplan:llm:";
constexpr const char* kIndexKey = "sgplan:llm:index";

struct Reply {
  redisReply* reply = nullptr;
  ~Reply() {
    if (reply) freeReplyObject(reply);
  }
};

// Runs one command given as binary-safe arguments.
redisReply* Command(redisContext* context, const std::vector<std::string>& args) {
  std::vector<const char*> argv;
  std::vector<size_t> lengths;
  for (const std::string& a : args) {
    argv.push_back(a.data());
    lengths.push_back(a.size());
  }
  return static_cast<redisReply*>(
      redisCommandArgv(context, static_cast<int>(args.size()), argv.data(), lengths.data()));
}

}  // namespace

absl::StatusOr<std::unique_ptr<ResponseCache>> RedisResponseCache::Open(absl::string_view url, CacheLimits limits) {
  absl::string_view rest = url;
  if (!absl::ConsumePrefix(&rest, "redis://")) {
    return absl::InvalidArgumentError(absl::StrCat("redis cache url must start with redis://"));
  }
  Endpoint endpoint;
  if (size_t at = rest.rfind('@'); at != absl::string_view::npos) {
    absl::string_view credentials = rest.substr(0, at);
    size_t colon = credentials.find(':');
    endpoint.password = std::string(colon == absl::string_view::npos ? credentials : credentials.substr(colon + 1));
    rest = rest.substr(at + 1);
  }
  absl::string_view host_port = rest;
  if (size_t slash = rest.find('/'); slash != absl::string_view::npos) {
    host_port = rest.substr(0, slash);
    absl::string_view db = rest.substr(slash + 1);
    if (!db.empty() && !absl::SimpleAtoi(db, &endpoint.db)) {
      return absl::InvalidArgumentError(absl::StrCat("redis cache url: database '", db, "' is not an integer"));
    }
  }
  if (size_t colon = host_port.rfind(':'); colon != absl::string_view::npos) {
    if (!absl::SimpleAtoi(host_port.substr(colon + 1), &endpoint.port) || endpoint.port <= 0 || endpoint.port > 65535) {
      return absl::InvalidArgumentError(
          absl::StrCat("redis cache url: port '", host_port.substr(colon + 1), "' is not valid"));
    }
    host_port = host_port.substr(0, colon);
  }
  endpoint.host = host_port.empty() ? "127.0.0.1" : std::string(host_port);
  std::unique_ptr<RedisResponseCache> cache(new RedisResponseCache(std::move(endpoint), std::move(limits)));
  {
    absl::MutexLock lock(&cache->mutex_);
    if (absl::Status s = cache->ConnectLocked(); !s.ok()) return s;
  }
  return std::unique_ptr<ResponseCache>(std::move(cache));
}

RedisResponseCache::~RedisResponseCache() {
  absl::MutexLock lock(&mutex_);
  if (context_) redisFree(context_);
}

std::string RedisResponseCache::Describe() const {
  return absl::StrCat("redis://", endpoint_.host, ":", endpoint_.port, "/", endpoint_.db);
}

absl::Status RedisResponseCache::ConnectLocked() {
  if (context_) {
    redisFree(context_);
    context_ = nullptr;
  }
  timeval timeout{2, 0};
  context_ = redisConnectWithTimeout(endpoint_.host.c_str(), endpoint_.port, timeout);
  if (context_ == nullptr || context_->err) {
    absl::Status status = absl::UnavailableError(
        absl::StrCat("llm cache ", Describe(), ": cannot connect: ", context_ ? context_->errstr : "out of memory"));
    if (context_) redisFree(context_);
    context_ = nullptr;
    return status;
  }
  redisSetTimeout(context_, timeout);
  if (!endpoint_.password.empty()) {
    Reply auth{Command(context_, {"AUTH", endpoint_.password})};
    if (auth.reply == nullptr || auth.reply->type == REDIS_REPLY_ERROR) {
      return absl::PermissionDeniedError(absl::StrCat("llm cache ", Describe(), ": AUTH failed"));
    }
  }
  if (endpoint_.db != 0) {
    Reply select{Command(context_, {"SELECT", absl::StrCat(endpoint_.db)})};
    if (select.reply == nullptr || select.reply->type == REDIS_REPLY_ERROR) {
      return absl::InvalidArgumentError(absl::StrCat("llm cache ", Describe(), ": SELECT failed"));
    }
  }
  return absl::OkStatus();
}

absl::Status RedisResponseCache::EnsureConnectedLocked() {
  if (context_ != nullptr && context_->err == 0) return absl::OkStatus();
  return ConnectLocked();
}

absl::StatusOr<std::optional<CachedAnswer>> RedisResponseCache::Lookup(absl::string_view key) {
  absl::MutexLock lock(&mutex_);
  if (absl::Status s = EnsureConnectedLocked(); !s.ok()) {
    errors_++;
    return s;
  }
  const std::string entry_key = absl::StrCat(kEntryPrefix, key);
  Reply get{Command(context_, {"GET", entry_key})};
  if (get.reply == nullptr || get.reply->type == REDIS_REPLY_ERROR) {
    errors_++;
    return absl::UnavailableError(
        absl::StrCat("llm cache ", Describe(), ": GET failed: ", get.reply ? get.reply->str : context_->errstr));
  }
  if (get.reply->type == REDIS_REPLY_NIL) {
    misses_++;
    return std::optional<CachedAnswer>();
  }
  absl::StatusOr<CachedAnswer> answer = get.reply->type == REDIS_REPLY_STRING
                                            ? DecodeCacheEntry(key, absl::string_view(get.reply->str, get.reply->len))
                                            : absl::DataLossError("not a string");
  bool expired = answer.ok() && limits_.clock() - answer->stored_at > limits_.ttl;
  if (!answer.ok() || expired) {
    (answer.ok() ? expired_ : corrupt_)++;
    misses_++;
    Reply del{Command(context_, {"DEL", entry_key})};
    Reply zrem{Command(context_, {"ZREM", kIndexKey, entry_key})};
    return std::optional<CachedAnswer>();
  }
  hits_++;
  return std::optional<CachedAnswer>(*std::move(answer));
}

absl::Status RedisResponseCache::Store(absl::string_view key, const CachedAnswer& answer) {
  const std::string entry_key = absl::StrCat(kEntryPrefix, key);
  const std::string encoded = EncodeCacheEntry(key, answer);
  absl::MutexLock lock(&mutex_);
  if (absl::Status s = EnsureConnectedLocked(); !s.ok()) {
    errors_++;
    return s;
  }
  const int64_t ttl_ms = std::max<int64_t>(1, absl::ToInt64Milliseconds(limits_.ttl));
  Reply set{Command(context_, {"SET", entry_key, encoded, "PX", absl::StrCat(ttl_ms)})};
  if (set.reply == nullptr || set.reply->type == REDIS_REPLY_ERROR) {
    errors_++;
    return absl::UnavailableError(absl::StrCat("llm cache ", Describe(), ": SET failed"));
  }
  stores_++;
  Reply zadd{Command(context_, {"ZADD", kIndexKey, absl::StrCat(absl::ToUnixMillis(answer.stored_at)), entry_key})};
  Reply count{Command(context_, {"ZCARD", kIndexKey})};
  if (count.reply == nullptr || count.reply->type != REDIS_REPLY_INTEGER) return absl::OkStatus();
  const int64_t excess = count.reply->integer - limits_.max_entries;
  if (excess <= 0) return absl::OkStatus();
  // Oldest first; entries that already expired by TTL are dropped from the index the same way.
  Reply oldest{Command(context_, {"ZRANGE", kIndexKey, "0", absl::StrCat(excess - 1)})};
  if (oldest.reply == nullptr || oldest.reply->type != REDIS_REPLY_ARRAY) return absl::OkStatus();
  for (size_t i = 0; i < oldest.reply->elements; ++i) {
    std::string victim(oldest.reply->element[i]->str, oldest.reply->element[i]->len);
    Reply del{Command(context_, {"DEL", victim})};
    Reply zrem{Command(context_, {"ZREM", kIndexKey, victim})};
    evicted_++;
  }
  return absl::OkStatus();
}

}  // namespace sgplan::llm
