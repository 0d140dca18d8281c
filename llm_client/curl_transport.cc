#include "llm_client/curl_transport.h"

#include <curl/curl.h>

#include <mutex>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "core/common/status_macros.h"
#include "llm_client/body_decoder.h"

namespace sgplan::llm {
namespace {

// How often a transfer in flight looks at the cancellation token.
constexpr int kPollSliceMs = 20;

void GlobalInitOnce() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

// The body as received (libcurl's own decoding is off), decoded and bounded by a BoundedBodyDecoder made once the
// headers are in.
struct BodySink {
  std::string* body = nullptr;
  const absl::flat_hash_map<std::string, std::string>* headers = nullptr;
  int64_t limit = 0;
  std::unique_ptr<BoundedBodyDecoder> decoder;
  absl::Status status;  // the decoder's first error
};

BoundedBodyDecoder& DecoderOf(BodySink& sink) {
  if (sink.decoder == nullptr) {
    auto encoding = sink.headers->find("content-encoding");
    sink.decoder = std::make_unique<BoundedBodyDecoder>(
        encoding == sink.headers->end() ? "" : absl::string_view(encoding->second), sink.limit, sink.body);
  }
  return *sink.decoder;
}

size_t WriteBody(char* data, size_t size, size_t count, void* user) {
  auto* sink = static_cast<BodySink*>(user);
  const size_t bytes = size * count;
  sink->status = DecoderOf(*sink).Append(absl::string_view(data, bytes));
  return sink->status.ok() ? bytes : 0;  // anything but `bytes` makes libcurl abort the transfer
}

size_t WriteHeader(char* data, size_t size, size_t count, void* user) {
  auto* headers = static_cast<absl::flat_hash_map<std::string, std::string>*>(user);
  absl::string_view line(data, size * count);
  if (absl::StartsWith(line, "HTTP/")) headers->clear();  // a new response (e.g. after 100 Continue)
  size_t colon = line.find(':');
  if (colon != absl::string_view::npos) {
    std::string name = absl::AsciiStrToLower(absl::StripAsciiWhitespace(line.substr(0, colon)));
    (*headers)[name] = std::string(absl::StripAsciiWhitespace(line.substr(colon + 1)));
  }
  return size * count;
}

absl::Status TransferError(CURLcode code, const char* detail, const std::string& url) {
  std::string what = absl::StrCat(curl_easy_strerror(code), detail[0] ? ": " : "", detail);
  switch (code) {
    case CURLE_OPERATION_TIMEDOUT:
      return absl::DeadlineExceededError(absl::StrCat("POST ", url, " timed out (", what, ")"));
    case CURLE_URL_MALFORMAT:
    case CURLE_UNSUPPORTED_PROTOCOL:
      return absl::InvalidArgumentError(absl::StrCat("POST ", url, ": ", what));
    default:
      return absl::UnavailableError(absl::StrCat("POST ", url, " failed (", what, ")"));
  }
}

absl::Status BodyError(const std::string& url, const absl::Status& status) {
  return absl::Status(status.code(), absl::StrCat("POST ", url, ": ", status.message(), "; the transfer was stopped"));
}

// Sets every option of one POST on `easy` (just reset); libcurl uses the pointers given while the transfer runs.
void SetTransferOptions(CURL* easy, const HttpRequest& request, const TransferOptions& options,
                        const CurlTransportOptions& transport, curl_slist* headers, BodySink* sink,
                        absl::flat_hash_map<std::string, std::string>* response_headers, char* error_buffer) {
  curl_easy_setopt(easy, CURLOPT_URL, request.url.c_str());
  curl_easy_setopt(easy, CURLOPT_POST, 1L);
  curl_easy_setopt(easy, CURLOPT_POSTFIELDS, request.body.data());
  curl_easy_setopt(easy, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(request.body.size()));
  curl_easy_setopt(easy, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(easy, CURLOPT_WRITEFUNCTION, WriteBody);
  curl_easy_setopt(easy, CURLOPT_WRITEDATA, sink);
  // A Content-Length over the limit is refused before any of the body is read.
  curl_easy_setopt(easy, CURLOPT_MAXFILESIZE_LARGE, static_cast<curl_off_t>(options.max_response_bytes));
  curl_easy_setopt(easy, CURLOPT_HEADERFUNCTION, WriteHeader);
  curl_easy_setopt(easy, CURLOPT_HEADERDATA, response_headers);
  curl_easy_setopt(easy, CURLOPT_ERRORBUFFER, error_buffer);
  curl_easy_setopt(easy, CURLOPT_CONNECTTIMEOUT_MS,
                   static_cast<long>(absl::ToInt64Milliseconds(options.connect_timeout)));
  curl_easy_setopt(easy, CURLOPT_TIMEOUT_MS, static_cast<long>(absl::ToInt64Milliseconds(options.total_timeout)));
  curl_easy_setopt(easy, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(easy, CURLOPT_TCP_KEEPALIVE, 1L);
  // Compressed replies are asked for but decoded here (BoundedBodyDecoder), so both sizes are bounded.
  curl_easy_setopt(easy, CURLOPT_ACCEPT_ENCODING, "gzip, deflate");
  curl_easy_setopt(easy, CURLOPT_HTTP_CONTENT_DECODING, 0L);
  curl_easy_setopt(easy, CURLOPT_USERAGENT, transport.user_agent.c_str());
  curl_easy_setopt(easy, CURLOPT_FOLLOWLOCATION, 0L);
  // TLS verification is not configurable off; only the trust store is.
  curl_easy_setopt(easy, CURLOPT_SSL_VERIFYPEER, 1L);
  curl_easy_setopt(easy, CURLOPT_SSL_VERIFYHOST, 2L);
  if (!transport.ca_bundle_path.empty()) curl_easy_setopt(easy, CURLOPT_CAINFO, transport.ca_bundle_path.c_str());
}

// How a transfer ended: stopped by the caller, by a multi-interface error, or done with `result`.
struct TransferOutcome {
  bool cancelled = false;
  CURLMcode multi_code = CURLM_OK;
  CURLcode result = CURLE_OK;
};

// Runs the transfer of `easy` (added to `multi`) to its end, looking at `cancel` between slices of kPollSliceMs.
TransferOutcome RunTransfer(CURLM* multi, CURL* easy, const CancellationToken* cancel) {
  TransferOutcome outcome;
  int running = 1;
  while (true) {
    outcome.multi_code = curl_multi_perform(multi, &running);
    if (outcome.multi_code != CURLM_OK || running == 0) break;
    if (cancel != nullptr && cancel->IsCancelled()) {
      outcome.cancelled = true;
      break;
    }
    outcome.multi_code = curl_multi_poll(multi, nullptr, 0, kPollSliceMs, nullptr);
    if (outcome.multi_code != CURLM_OK) break;
  }
  if (!outcome.cancelled && outcome.multi_code == CURLM_OK) {
    int queued = 0;
    while (CURLMsg* message = curl_multi_info_read(multi, &queued)) {
      if (message->msg == CURLMSG_DONE && message->easy_handle == easy) outcome.result = message->data.result;
    }
  }
  return outcome;
}

// The status of a transfer that has ended: the caller's cancel, libcurl's errors, then the body's, whose decoding
// is finished last.
absl::Status TransferStatus(const TransferOutcome& outcome, BodySink& sink, const char* error_buffer,
                            const std::string& url, int64_t max_response_bytes) {
  if (outcome.cancelled) return absl::CancelledError(absl::StrCat("POST ", url, " cancelled by the caller"));
  if (outcome.multi_code != CURLM_OK) {
    return absl::InternalError(
        absl::StrCat("POST ", url, ": libcurl multi error ", curl_multi_strerror(outcome.multi_code)));
  }
  if (!sink.status.ok()) return BodyError(url, sink.status);
  if (outcome.result == CURLE_FILESIZE_EXCEEDED) {
    return BodyError(
        url, absl::ResourceExhaustedError(absl::StrCat("the response's Content-Length is over the limit of ",
                                                       max_response_bytes, " bytes (--llm-max-response-bytes)")));
  }
  if (outcome.result != CURLE_OK) return TransferError(outcome.result, error_buffer, url);
  if (sink.decoder != nullptr) {
    if (absl::Status s = sink.decoder->Finish(); !s.ok()) return BodyError(url, s);
  }
  return absl::OkStatus();
}

}  // namespace

struct CurlTransport::Handle {
  CURLM* multi = nullptr;
  CURL* easy = nullptr;
  Handle() : multi(curl_multi_init()), easy(curl_easy_init()) {}
  ~Handle() {
    if (easy) curl_easy_cleanup(easy);
    if (multi) curl_multi_cleanup(multi);
  }
};

CurlTransport::CurlTransport(CurlTransportOptions options) : options_(std::move(options)) { GlobalInitOnce(); }

CurlTransport::~CurlTransport() = default;

std::unique_ptr<CurlTransport::Handle> CurlTransport::Acquire() {
  {
    absl::MutexLock lock(&mutex_);
    if (!idle_.empty()) {
      std::unique_ptr<Handle> handle = std::move(idle_.back());
      idle_.pop_back();
      return handle;
    }
  }
  return std::make_unique<Handle>();
}

void CurlTransport::Release(std::unique_ptr<Handle> handle) {
  absl::MutexLock lock(&mutex_);
  idle_.push_back(std::move(handle));
}

absl::StatusOr<HttpResponse> CurlTransport::Post(const HttpRequest& request, const TransferOptions& options) {
  if (options.cancel != nullptr && options.cancel->IsCancelled()) {
    return absl::CancelledError(absl::StrCat("POST ", request.url, " cancelled before it started"));
  }
  std::unique_ptr<Handle> handle = Acquire();
  if (handle->multi == nullptr || handle->easy == nullptr) {
    return absl::ResourceExhaustedError("libcurl could not allocate a handle");
  }
  CURL* easy = handle->easy;
  curl_easy_reset(easy);  // keeps the multi handle's connection cache: keep-alive survives

  // `response`, `sink`, `error_buffer` and `headers` are libcurl's to write to or read until the handle is removed.
  HttpResponse response;
  BodySink sink{&response.body, &response.headers, options.max_response_bytes, nullptr, absl::OkStatus()};
  char error_buffer[CURL_ERROR_SIZE] = {0};
  curl_slist* headers = nullptr;
  for (const std::string& h : request.headers) headers = curl_slist_append(headers, h.c_str());
  SetTransferOptions(easy, request, options, options_, headers, &sink, &response.headers, error_buffer);

  curl_multi_add_handle(handle->multi, easy);
  const TransferOutcome outcome = RunTransfer(handle->multi, easy, options.cancel);
  long status = 0;
  long new_connections = 0;
  curl_easy_getinfo(easy, CURLINFO_RESPONSE_CODE, &status);
  curl_easy_getinfo(easy, CURLINFO_NUM_CONNECTS, &new_connections);
  connections_opened_ += new_connections;
  curl_multi_remove_handle(handle->multi, easy);
  curl_easy_setopt(easy, CURLOPT_HTTPHEADER, nullptr);
  curl_slist_free_all(headers);
  Release(std::move(handle));

  SGPLAN_RETURN_IF_ERROR(TransferStatus(outcome, sink, error_buffer, request.url, options.max_response_bytes));
  response.status = static_cast<int>(status);
  return response;
}

}  // namespace sgplan::llm
