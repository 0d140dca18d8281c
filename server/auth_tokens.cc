#include "server/auth_tokens.h"

#include <openssl/crypto.h>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/sha256.h"

namespace sgplan::server {
namespace {}  // namespace

absl::StatusOr<std::vector<std::string>> ParseTokens(absl::string_view text, absl::string_view source, bool commas) {
  std::vector<std::string> tokens;
  int line = 0;
  for (absl::string_view raw : absl::StrSplit(text, commas ? absl::ByAnyChar(",\n") : absl::ByAnyChar("\n"))) {
    ++line;
    const absl::string_view token = absl::StripAsciiWhitespace(raw);
    if (token.empty() || absl::StartsWith(token, "#")) continue;
    for (const char c : token) {
      if (static_cast<unsigned char>(c) <= ' ' || c == 0x7f) {
        return absl::InvalidArgumentError(
            absl::StrCat(source, ": token ", line, " contains a blank or control character"));
      }
    }
    tokens.emplace_back(token);
  }
  if (tokens.empty())
    return absl::InvalidArgumentError(absl::StrCat(source, ": no token (blank and # lines are ignored)"));
  return tokens;
}

TokenAuthenticator::TokenAuthenticator(const std::vector<std::string>& tokens, Options options) : options_(options) {
  digests_.reserve(tokens.size());
  for (const std::string& token : tokens) digests_.push_back(common::Sha256Of(token));
}

bool TokenAuthenticator::IsPublic(absl::string_view method) const {
  if (options_.public_health && absl::StartsWith(method, "/grpc.health.v1.Health/")) return true;
  if (options_.public_reflection && absl::StartsWith(method, "/grpc.reflection.")) return true;
  return false;
}

std::string ClientIdOfAuthorization(absl::string_view authorization) {
  constexpr absl::string_view kScheme = "Bearer ";
  if (!absl::StartsWithIgnoreCase(authorization, kScheme)) return "";
  const absl::string_view token = absl::StripAsciiWhitespace(authorization.substr(kScheme.size()));
  if (token.empty()) return "";
  const std::array<unsigned char, 32> digest = common::Sha256Of(token);
  constexpr char kHex[] = "0123456789abcdef";
  std::string id = "token:";
  for (size_t i = 0; i < 8; ++i) {
    id.push_back(kHex[digest[i] >> 4]);
    id.push_back(kHex[digest[i] & 15]);
  }
  return id;
}

absl::Status TokenAuthenticator::Check(absl::string_view method, absl::string_view authorization) const {
  if (IsPublic(method)) return absl::OkStatus();
  if (authorization.empty()) {
    return absl::UnauthenticatedError(absl::StrCat(method, ": missing 'authorization: Bearer <token>' metadata"));
  }
  constexpr absl::string_view kScheme = "Bearer ";
  if (!absl::StartsWithIgnoreCase(authorization, kScheme)) {
    return absl::UnauthenticatedError(absl::StrCat(method, ": 'authorization' metadata is not 'Bearer <token>'"));
  }
  const Digest presented = common::Sha256Of(absl::StripAsciiWhitespace(authorization.substr(kScheme.size())));
  // Every accepted token is compared, so the time does not tell which (or whether one) matched early.
  int matches = 0;
  for (const Digest& digest : digests_) matches |= CRYPTO_memcmp(digest.data(), presented.data(), digest.size()) == 0;
  if (matches == 0) return absl::UnauthenticatedError(absl::StrCat(method, ": bearer token not accepted"));
  return absl::OkStatus();
}

}  // namespace sgplan::server
