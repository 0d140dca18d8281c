// Bearer-token authentication of gRPC calls: the accepted tokens (from a file, one a line, and/or the
// SGPLAN_AUTH_TOKENS variable), the set of methods left public (health, reflection) and the check of one
// call's `authorization: Bearer <token>` header. Tokens are compared in constant time and never logged.
#ifndef SGPLAN_SERVER_AUTH_TOKENS_H_
#define SGPLAN_SERVER_AUTH_TOKENS_H_

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

namespace sgplan::server {

// Tokens of `text`: one a line (or separated by commas when `commas` is set), surrounding blanks trimmed,
// blank lines and lines starting with '#' ignored. InvalidArgument naming `source` if a token holds a
// blank or a control character (it could never be sent in a header) or if none is left.
absl::StatusOr<std::vector<std::string>> ParseTokens(absl::string_view text, absl::string_view source, bool commas);

class TokenAuthenticator {
 public:
  struct Options {
    bool public_health = true;      // grpc.health.v1.Health/* needs no token
    bool public_reflection = true;  // grpc.reflection.*/* needs no token
  };

  TokenAuthenticator(const std::vector<std::string>& tokens, Options options);

  // OK when `method` (":path", e.g. "/sgplan.v1.ScenePlanner/Plan") is public or `authorization` is
  // "Bearer <accepted token>". Otherwise UNAUTHENTICATED; the message never contains what was sent.
  absl::Status Check(absl::string_view method, absl::string_view authorization) const;

  bool IsPublic(absl::string_view method) const;
  size_t token_count() const { return digests_.size(); }

 private:
  using Digest = std::array<unsigned char, 32>;
  // Only SHA-256 digests are kept: comparing fixed-length digests with CRYPTO_memcmp takes the same
  // time whatever the token's length or how much of it matches.
  std::vector<Digest> digests_;
  Options options_;
};

// "token:<first 16 hex digits of SHA-256>" of the token in an `authorization: Bearer <token>` value: names a
// client (per-client limits, logs) without revealing the token. "" when the value holds no bearer token.
std::string ClientIdOfAuthorization(absl::string_view authorization);

// The authenticator in force, replaceable while calls are checked (tokens re-read on SIGHUP): each check
// takes the current one, so a replaced token is refused from the next call on.
class TokenAuthenticatorSource {
 public:
  explicit TokenAuthenticatorSource(std::shared_ptr<const TokenAuthenticator> initial) : current_(std::move(initial)) {}
  std::shared_ptr<const TokenAuthenticator> Get() const {
    absl::MutexLock lock(&mutex_);
    return current_;
  }
  void Set(std::shared_ptr<const TokenAuthenticator> next) {
    absl::MutexLock lock(&mutex_);
    current_ = std::move(next);
  }

 private:
  mutable absl::Mutex mutex_;
  std::shared_ptr<const TokenAuthenticator> current_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_AUTH_TOKENS_H_
