#include "redis/redis_connection.h"

#include <hiredis/hiredis.h>
#include <sys/time.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/common/status_macros.h"

namespace sgplan::redis {
namespace {

constexpr timeval kTimeout{2, 0};

struct ReplyDeleter {
  void operator()(redisReply* reply) const { freeReplyObject(reply); }
};
using OwnedReply = std::unique_ptr<redisReply, ReplyDeleter>;

Value ToValue(const redisReply& reply) {
  Value value;
  switch (reply.type) {
    case REDIS_REPLY_STRING:
    case REDIS_REPLY_STATUS:
      value.kind = Value::Kind::kString;
      value.str.assign(reply.str, reply.len);
      break;
    case REDIS_REPLY_INTEGER:
      value.kind = Value::Kind::kInteger;
      value.integer = reply.integer;
      break;
    case REDIS_REPLY_ARRAY:
      value.kind = Value::Kind::kArray;
      for (size_t i = 0; i < reply.elements; ++i) value.elements.push_back(ToValue(*reply.element[i]));
      break;
    default:
      break;
  }
  return value;
}

void Append(redisContext* context, const std::vector<std::string>& args) {
  std::vector<const char*> argv;
  std::vector<size_t> lengths;
  for (const std::string& a : args) {
    argv.push_back(a.data());
    lengths.push_back(a.size());
  }
  redisAppendCommandArgv(context, static_cast<int>(args.size()), argv.data(), lengths.data());
}

// The connection itself failed (dropped, reset, timed out), as opposed to an error reply.
bool ConnectionLost(const redisContext* context) {
  return context == nullptr || context->err == REDIS_ERR_IO || context->err == REDIS_ERR_EOF;
}

}  // namespace

absl::StatusOr<Endpoint> ParseRedisUrl(absl::string_view url, absl::string_view what) {
  absl::string_view rest = url;
  if (!absl::ConsumePrefix(&rest, "redis://")) {
    return absl::InvalidArgumentError(absl::StrCat(what, " must start with redis://"));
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
      return absl::InvalidArgumentError(absl::StrCat(what, ": database '", db, "' is not an integer"));
    }
  }
  if (size_t colon = host_port.rfind(':'); colon != absl::string_view::npos) {
    if (!absl::SimpleAtoi(host_port.substr(colon + 1), &endpoint.port) || endpoint.port <= 0 || endpoint.port > 65535) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": port '", host_port.substr(colon + 1), "' is not valid"));
    }
    host_port = host_port.substr(0, colon);
  }
  if (!host_port.empty()) endpoint.host = std::string(host_port);
  return endpoint;
}

absl::StatusOr<std::unique_ptr<Connection>> Connection::Open(Endpoint endpoint, std::string what) {
  std::unique_ptr<Connection> connection(new Connection(std::move(endpoint), std::move(what)));
  absl::MutexLock lock(&connection->mutex_);
  SGPLAN_RETURN_IF_ERROR(connection->ConnectLocked());
  return connection;
}

Connection::~Connection() {
  absl::MutexLock lock(&mutex_);
  if (context_ != nullptr) redisFree(context_);
}

std::string Connection::Describe() const {
  return absl::StrCat("redis://", endpoint_.host, ":", endpoint_.port, "/", endpoint_.db);
}

absl::Status Connection::ConnectLocked() {
  if (context_ != nullptr) redisFree(context_);
  context_ = redisConnectWithTimeout(endpoint_.host.c_str(), endpoint_.port, kTimeout);
  if (context_ == nullptr || context_->err) {
    absl::Status status = absl::UnavailableError(
        absl::StrCat(what_, " ", Describe(), ": cannot connect: ", context_ ? context_->errstr : "out of memory"));
    if (context_ != nullptr) redisFree(context_);
    context_ = nullptr;
    return status;
  }
  redisSetTimeout(context_, kTimeout);
  std::vector<std::vector<std::string>> setup;
  if (!endpoint_.password.empty()) setup.push_back({"AUTH", endpoint_.password});
  if (endpoint_.db != 0) setup.push_back({"SELECT", absl::StrCat(endpoint_.db)});
  if (setup.empty()) return absl::OkStatus();
  absl::StatusOr<std::vector<Value>> done = SendLocked(setup);
  if (done.ok()) return absl::OkStatus();
  redisFree(context_);
  context_ = nullptr;
  if (!endpoint_.password.empty()) {
    return absl::PermissionDeniedError(
        absl::StrCat(what_, " ", Describe(), ": AUTH or SELECT failed: ", done.status().message()));
  }
  return done.status();
}

absl::StatusOr<std::vector<Value>> Connection::SendLocked(const std::vector<std::vector<std::string>>& commands) {
  for (const std::vector<std::string>& args : commands) Append(context_, args);
  std::vector<Value> values;
  std::string error;
  for (size_t i = 0; i < commands.size(); ++i) {
    void* raw = nullptr;
    if (redisGetReply(context_, &raw) != REDIS_OK || raw == nullptr) {
      return absl::UnavailableError(
          absl::StrCat(what_, " ", Describe(), ": ", commands[i][0], " failed: ", context_->errstr));
    }
    OwnedReply reply(static_cast<redisReply*>(raw));
    if (reply->type == REDIS_REPLY_ERROR && error.empty()) {
      error = absl::StrCat(commands[i][0], ": ", absl::string_view(reply->str, reply->len));
    }
    values.push_back(ToValue(*reply));
  }
  if (!error.empty()) return absl::UnavailableError(absl::StrCat(what_, " ", Describe(), ": ", error));
  return values;
}

absl::StatusOr<Value> Connection::Run(const std::vector<std::string>& args) {
  SGPLAN_ASSIGN_OR_RETURN(std::vector<Value> values, RunAll({args}));
  return std::move(values.front());
}

absl::StatusOr<std::vector<Value>> Connection::RunAll(const std::vector<std::vector<std::string>>& commands) {
  absl::MutexLock lock(&mutex_);
  for (int attempt = 0;; ++attempt) {
    if (context_ == nullptr || context_->err != 0) {
      SGPLAN_RETURN_IF_ERROR(ConnectLocked());
    }
    absl::StatusOr<std::vector<Value>> values = SendLocked(commands);
    // Sent again once on a new connection when the old one dropped under it (a restarted server).
    if (values.ok() || attempt > 0 || !ConnectionLost(context_)) return values;
  }
}

}  // namespace sgplan::redis
