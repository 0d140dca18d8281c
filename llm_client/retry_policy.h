// llm_client: when and how long to wait before retrying a chat request: exponential backoff with full
// jitter on 408/409/429/5xx and transport errors, a server's `Retry-After` honoured, other 4xx never retried.
#ifndef SGPLAN_LLM_CLIENT_RETRY_POLICY_H_
#define SGPLAN_LLM_CLIENT_RETRY_POLICY_H_

#include <cstdint>
#include <optional>

#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace sgplan::llm {

struct RetryPolicy {
  int max_attempts = 4;  // total HTTP attempts per request, first included
  absl::Duration base_delay = absl::Milliseconds(500);
  absl::Duration max_delay = absl::Seconds(30);
  // A Retry-After beyond this is not waited for: the request fails instead (the server asked too much).
  absl::Duration max_retry_after = absl::Seconds(120);
};

bool IsRetryableHttpStatus(int http_status);

// The backoff before attempt `attempt + 1` (attempt counts from 1): uniformly in [d/2, d] with
// d = min(max_delay, base_delay * 2^(attempt-1)) — growing but jittered so replicas do not retry in step.
// `unit_random` is a uniform draw in [0, 1).
absl::Duration BackoffDelay(const RetryPolicy& policy, int attempt, double unit_random);

// Parses a Retry-After value: delta-seconds ("3", "0.5") or an HTTP-date, relative to `now`.
std::optional<absl::Duration> ParseRetryAfter(absl::string_view value, absl::Time now);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_RETRY_POLICY_H_
