#include "llm_client/chat_client.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "core/common/text_excerpt.h"
#include "llm_client/chat_json.h"

namespace sgplan::llm {
namespace {

// An HTTP error status as an absl::Status with the server's own message.
absl::Status HttpStatusError(int http_status, absl::string_view server_message) {
  std::string message =
      absl::StrCat("chat endpoint returned HTTP ", http_status, server_message.empty() ? "" : ": ", server_message);
  switch (http_status) {
    case 400:
    case 422:
      return absl::InvalidArgumentError(message);
    case 401:
      return absl::UnauthenticatedError(message);
    case 403:
      return absl::PermissionDeniedError(message);
    case 404:
      return absl::NotFoundError(message);
    case 408:
    case 504:
      return absl::DeadlineExceededError(message);
    case 409:
      return absl::AbortedError(message);
    case 429:
      return absl::ResourceExhaustedError(message);
    default:
      return http_status >= 500 ? absl::UnavailableError(message) : absl::FailedPreconditionError(message);
  }
}

}  // namespace

ChatClient::ChatClient(LlmConfig config, HttpTransport* transport, ResponseCache* cache, LogFn log)
    : config_(std::move(config)),
      url_(ChatCompletionsUrl(config_)),
      transport_(transport),
      cache_(cache),
      log_(std::move(log)),
      random_(std::random_device{}()) {}

ChatClientStats ChatClient::stats() const {
  return {requests_.load(),   http_attempts_.load(), retries_.load(),
          cache_hits_.load(), failures_.load(),      total_tokens_.load()};
}

std::string ChatClient::Redact(absl::string_view text) const {
  if (config_.api_key.empty()) return std::string(text);
  return absl::StrReplaceAll(text, {{config_.api_key.Reveal(), SecretString::kRedacted}});
}

absl::Status ChatClient::RedactStatus(const absl::Status& status) const {
  if (status.ok()) return status;
  return absl::Status(status.code(), Redact(status.message()));
}

void ChatClient::Log(absl::string_view line) const {
  if (log_) log_(Redact(line));
}

double ChatClient::UnitRandom() {
  absl::MutexLock lock(&random_mutex_);
  return std::uniform_real_distribution<double>(0.0, 1.0)(random_);
}

absl::StatusOr<ChatResponse> ChatClient::Complete(ChatRequest request, const CancellationToken* cancel) {
  requests_++;
  if (request.model.empty()) request.model = config_.model;
  if (!request.max_tokens) request.max_tokens = config_.max_tokens;
  if (!request.seed) request.seed = config_.seed;

  const bool cacheable = cache_ != nullptr && (request.temperature <= 0.0 || request.cache_nonzero_temperature);
  std::string key;
  if (cacheable) {
    key = CacheKeyFor(request);
    absl::StatusOr<std::optional<CachedAnswer>> hit = cache_->Lookup(key);
    if (!hit.ok()) {
      Log(absl::StrCat("llm cache lookup failed, asking the endpoint: ", hit.status().message()));
    } else if (hit->has_value()) {
      cache_hits_++;
      ChatResponse response;
      response.content = (*hit)->content;
      response.finish_reason = (*hit)->finish_reason;
      response.usage = (*hit)->usage;
      response.from_cache = true;
      return response;
    }
  }

  absl::StatusOr<ChatResponse> response = CompleteOverHttp(request, cancel);
  if (!response.ok()) {
    failures_++;
    return RedactStatus(response.status());
  }
  total_tokens_ += response->usage.total_tokens;
  if (cacheable) {
    CachedAnswer answer{response->content, response->finish_reason, response->usage, absl::Now()};
    if (absl::Status s = cache_->Store(key, answer); !s.ok()) {
      Log(absl::StrCat("llm cache store failed: ", s.message()));
    }
  }
  return response;
}

absl::StatusOr<ChatResponse> ChatClient::CompleteOverHttp(const ChatRequest& request, const CancellationToken* cancel) {
  HttpRequest http;
  http.url = url_;
  http.body = ChatRequestToJson(request);
  http.headers = {"Content-Type: application/json", "Accept: application/json"};
  if (!config_.api_key.empty())
    http.headers.push_back(absl::StrCat("Authorization: Bearer ", config_.api_key.Reveal()));
  TransferOptions transfer{config_.connect_timeout, config_.request_timeout, cancel, config_.max_response_bytes};

  const RetryPolicy& policy = config_.retry;
  absl::Status last_error;
  for (int attempt = 1; attempt <= policy.max_attempts; ++attempt) {
    if (attempt > 1) retries_++;
    http_attempts_++;
    std::optional<absl::Duration> retry_after;
    absl::StatusOr<HttpResponse> reply = transport_->Post(http, transfer);
    if (!reply.ok()) {
      // An oversized body would come back as large on the next attempt: not retried.
      if (absl::IsCancelled(reply.status()) || absl::IsInvalidArgument(reply.status()) ||
          absl::IsResourceExhausted(reply.status())) {
        return reply.status();
      }
      last_error = reply.status();  // timeouts, refused or dropped connections: retried
    } else if (reply->status >= 200 && reply->status < 300) {
      absl::StatusOr<ChatResponse> parsed = ParseChatResponseJson(reply->body);
      if (parsed.ok()) {
        parsed->http_attempts = attempt;
        return parsed;
      }
      // Nonsense from a 2xx (truncated or malformed JSON) is treated like a transport glitch and retried;
      // an explicit error object is the server's final word.
      if (!absl::IsDataLoss(parsed.status())) return parsed.status();
      last_error = absl::DataLossError(absl::StrCat(parsed.status().message(), ": ", Excerpt(reply->body)));
    } else {
      std::string server_message = ExtractErrorMessage(reply->body);
      server_message = Excerpt(server_message.empty() ? reply->body : server_message);
      last_error = HttpStatusError(reply->status, server_message);
      if (!IsRetryableHttpStatus(reply->status)) return last_error;
      if (auto it = reply->headers.find("retry-after"); it != reply->headers.end()) {
        retry_after = ParseRetryAfter(it->second, absl::Now());
      }
    }
    if (attempt == policy.max_attempts) break;
    absl::Duration delay = BackoffDelay(policy, attempt, UnitRandom());
    if (retry_after) {
      if (*retry_after > policy.max_retry_after) {
        return absl::Status(last_error.code(), absl::StrCat(last_error.message(), " (server asked to retry after ",
                                                            absl::FormatDuration(*retry_after), ", over the limit ",
                                                            absl::FormatDuration(policy.max_retry_after), ")"));
      }
      delay = *retry_after;
    }
    Log(absl::StrCat("llm request attempt ", attempt, "/", policy.max_attempts, " failed (", last_error.message(),
                     "); retrying in ", absl::FormatDuration(delay)));
    if (cancel != nullptr ? cancel->WaitForCancellation(delay) : (absl::SleepFor(delay), false)) {
      return absl::CancelledError(
          absl::StrCat("llm request cancelled while waiting to retry (", last_error.message(), ")"));
    }
  }
  return absl::Status(last_error.code(),
                      absl::StrCat(last_error.message(), " (gave up after ", policy.max_attempts, " attempts)"));
}

}  // namespace sgplan::llm
