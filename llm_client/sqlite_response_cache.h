// llm_client: the embedded, persistent response cache — one SQLite database file (WAL mode, so several
// processes on one host may share it). Default location: the server's state directory. A file that is not a
// database (or is corrupt) when opened is moved aside to `<path>.corrupt-<unix ms>` and a fresh cache started:
// cached answers can always be fetched again, a server that cannot start cannot serve.
// Two connections: lookups (and the removal of a corrupt or expired entry they find) wait at most
// kLookupBusyTimeout for another process's lock, stores up to kStoreBusyTimeout; a store never holds a lookup.
// In the server the stores run on a background writer (write_behind_cache.h), off the request path.
#ifndef SGPLAN_LLM_CLIENT_SQLITE_RESPONSE_CACHE_H_
#define SGPLAN_LLM_CLIENT_SQLITE_RESPONSE_CACHE_H_

#include <memory>
#include <string>

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "llm_client/response_cache.h"

struct sqlite3;

namespace sgplan::llm {

class SqliteResponseCache : public ResponseCache {
 public:
  static constexpr absl::Duration kLookupBusyTimeout = absl::Milliseconds(100);
  static constexpr absl::Duration kStoreBusyTimeout = absl::Milliseconds(1000);

  static absl::StatusOr<std::unique_ptr<ResponseCache>> Open(const std::string& path, CacheLimits limits);
  ~SqliteResponseCache() override;

  absl::StatusOr<std::optional<CachedAnswer>> Lookup(absl::string_view key) override;
  absl::Status Store(absl::string_view key, const CachedAnswer& answer) override;
  std::string Describe() const override;
  // The name the corrupt file found at Open() was moved to, empty when there was none.
  const std::string& quarantined_file() const { return quarantined_file_; }

 private:
  SqliteResponseCache(sqlite3* store_db, std::string path, CacheLimits limits)
      : store_db_(store_db), path_(std::move(path)), limits_(std::move(limits)) {}
  // One attempt: open and create the schema; `sqlite_code` gets SQLite's error code on failure.
  static absl::StatusOr<std::unique_ptr<SqliteResponseCache>> OpenOnce(const std::string& path, CacheLimits limits,
                                                                       int* sqlite_code);
  absl::Status Exec(const char* sql) ABSL_EXCLUSIVE_LOCKS_REQUIRED(store_mutex_);
  absl::Status Delete(absl::string_view key) ABSL_EXCLUSIVE_LOCKS_REQUIRED(lookup_mutex_);

  absl::Mutex lookup_mutex_;
  sqlite3* lookup_db_ ABSL_GUARDED_BY(lookup_mutex_) = nullptr;
  absl::Mutex store_mutex_;
  sqlite3* store_db_ ABSL_GUARDED_BY(store_mutex_);
  const std::string path_;
  const CacheLimits limits_;
  std::string quarantined_file_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_SQLITE_RESPONSE_CACHE_H_
