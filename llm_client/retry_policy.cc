#include "llm_client/retry_policy.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"

namespace sgplan::llm {

bool IsRetryableHttpStatus(int http_status) {
  return http_status == 408 || http_status == 409 || http_status == 429 || (http_status >= 500 && http_status <= 599);
}

absl::Duration BackoffDelay(const RetryPolicy& policy, int attempt, double unit_random) {
  const int exponent = std::clamp(attempt - 1, 0, 30);
  absl::Duration full = std::min(policy.max_delay, policy.base_delay * std::ldexp(1.0, exponent));
  unit_random = std::clamp(unit_random, 0.0, 1.0);
  return full / 2 + (full / 2) * unit_random;
}

std::optional<absl::Duration> ParseRetryAfter(absl::string_view value, absl::Time now) {
  value = absl::StripAsciiWhitespace(value);
  if (value.empty()) return std::nullopt;
  double seconds = 0;
  if (absl::SimpleAtod(value, &seconds)) {
    if (!(seconds >= 0) || !std::isfinite(seconds)) return std::nullopt;
    return absl::Seconds(seconds);
  }
  // HTTP-date (RFC 9110 IMF-fixdate): "Wed, 21 Oct 2015 07:28:00 GMT".
  absl::Time when;
  std::string error;
  if (absl::ParseTime("%a, %d %b %Y %H:%M:%S GMT", std::string(value), absl::UTCTimeZone(), &when, &error)) {
    return std::max(absl::ZeroDuration(), when - now);
  }
  return std::nullopt;
}

}  // namespace sgplan::llm
