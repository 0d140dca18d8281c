// llm_client: a ResponseCache in front of another that takes stores off the request path. Store() only queues
// the entry (bounded; a store that finds the queue full is dropped and counted) and returns at once; one
// background thread writes the queue to the backend in order, retrying a failing backend with backoff, so a
// write-locked SQLite file or a slow Redis never holds a request. Lookup() answers entries still queued itself
// before asking the backend. At destruction the queue gets a bounded flush; whatever is still queued then (or
// when the process is SIGKILLed) is lost — never an entry the backend already holds.
#ifndef SGPLAN_LLM_CLIENT_WRITE_BEHIND_CACHE_H_
#define SGPLAN_LLM_CLIENT_WRITE_BEHIND_CACHE_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "llm_client/response_cache.h"

namespace sgplan::llm {

struct WriteBehindOptions {
  size_t max_pending = 1024;                            // queued stores; beyond it new stores are dropped
  absl::Duration first_retry = absl::Milliseconds(50);  // backoff after a failed store, doubled up to max_retry
  absl::Duration max_retry = absl::Seconds(2);
  absl::Duration shutdown_flush = absl::Seconds(1);  // how long the destructor waits for the queue to drain
  std::function<void(absl::string_view)> log;        // failures and drops, one line each (may be empty)
};

class WriteBehindCache : public ResponseCache {
 public:
  WriteBehindCache(std::unique_ptr<ResponseCache> backend, WriteBehindOptions options);
  ~WriteBehindCache() override;

  absl::StatusOr<std::optional<CachedAnswer>> Lookup(absl::string_view key) override;
  // OK when queued (or replacing a queued entry of the same key); kResourceExhausted when the queue is full.
  absl::Status Store(absl::string_view key, const CachedAnswer& answer) override;
  std::string Describe() const override { return backend_->Describe(); }
  // The backend's counters plus hits answered from the queue, the queue's length and the stores dropped.
  CacheStats stats() const override;

  // Waits until every queued store reached the backend or `timeout` passed; true when the queue is empty.
  bool Flush(absl::Duration timeout);

 private:
  struct Pending {
    CachedAnswer answer;
    uint64_t version = 0;  // bumped when a newer answer replaces a queued one
  };
  void WriterLoop();
  void LogLine(absl::string_view line) const;

  const std::unique_ptr<ResponseCache> backend_;
  const WriteBehindOptions options_;
  mutable absl::Mutex mutex_;
  std::deque<std::string> order_ ABSL_GUARDED_BY(mutex_);  // keys, oldest first
  absl::flat_hash_map<std::string, Pending> pending_ ABSL_GUARDED_BY(mutex_);
  uint64_t next_version_ ABSL_GUARDED_BY(mutex_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;  // no more stores; the writer drains and ends
  bool abandon_ ABSL_GUARDED_BY(mutex_) = false;   // the flush ran out of time: the writer ends now
  int64_t dropped_ ABSL_GUARDED_BY(mutex_) = 0;
  int64_t queue_hits_ ABSL_GUARDED_BY(mutex_) = 0;
  std::thread writer_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_WRITE_BEHIND_CACHE_H_
