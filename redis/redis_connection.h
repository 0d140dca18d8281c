// One connection to a Redis server, from a redis://[:password@]host:port[/db] URL: commands as binary-safe
// argument lists, replies as plain values (hiredis stays inside). Internally synchronised: one command at a time.
// A connection that broke is opened again before the next command, and a command that fails because the
// connection dropped under it (a Redis restart) is sent once more on a new connection — callers send only
// commands that may safely run twice.
#ifndef SGPLAN_REDIS_REDIS_CONNECTION_H_
#define SGPLAN_REDIS_REDIS_CONNECTION_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

struct redisContext;

namespace sgplan::redis {

struct Endpoint {
  std::string host = "127.0.0.1";
  int port = 6379;
  int db = 0;
  std::string password;
};

// INVALID_ARGUMENT naming `what` (e.g. "llm cache url") and the part that is wrong.
absl::StatusOr<Endpoint> ParseRedisUrl(absl::string_view url, absl::string_view what);

// A reply: nil, a string (bulk or status), an integer or an array of replies.
struct Value {
  enum class Kind { kNil, kString, kInteger, kArray };
  Kind kind = Kind::kNil;
  std::string str;
  int64_t integer = 0;
  std::vector<Value> elements;

  bool is_nil() const { return kind == Kind::kNil; }
};

class Connection {
 public:
  // Connects (UNAVAILABLE when it cannot; PERMISSION_DENIED when AUTH fails). `what` names the connection in
  // every error ("llm cache", "registry").
  static absl::StatusOr<std::unique_ptr<Connection>> Open(Endpoint endpoint, std::string what);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // One command; an error reply is UNAVAILABLE with Redis's message.
  absl::StatusOr<Value> Run(const std::vector<std::string>& args);
  // Several commands in one round trip (pipelined), their replies in order; any error reply fails all.
  absl::StatusOr<std::vector<Value>> RunAll(const std::vector<std::vector<std::string>>& commands);
  // redis://host:port/db (no password).
  std::string Describe() const;

 private:
  Connection(Endpoint endpoint, std::string what) : endpoint_(std::move(endpoint)), what_(std::move(what)) {}
  absl::Status ConnectLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  absl::StatusOr<std::vector<Value>> SendLocked(const std::vector<std::vector<std::string>>& commands)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  const Endpoint endpoint_;
  const std::string what_;
  absl::Mutex mutex_;
  redisContext* context_ ABSL_GUARDED_BY(mutex_) = nullptr;
};

}  // namespace sgplan::redis

#endif  // SGPLAN_REDIS_REDIS_CONNECTION_H_
