// llm_client: the HTTP POST seam between the chat client and the network. `CurlTransport` (curl_transport.h)
// is the real one; tests may substitute their own.
#ifndef SGPLAN_LLM_CLIENT_HTTP_TRANSPORT_H_
#define SGPLAN_LLM_CLIENT_HTTP_TRANSPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "llm_client/cancellation.h"

namespace sgplan::llm {

struct HttpRequest {
  std::string url;
  std::vector<std::string> headers;  // "Name: value"
  std::string body;
};

struct HttpResponse {
  int status = 0;
  std::string body;
  absl::flat_hash_map<std::string, std::string> headers;  // names lower-cased
};

struct TransferOptions {
  absl::Duration connect_timeout = absl::Seconds(10);
  absl::Duration total_timeout = absl::Seconds(120);
  const CancellationToken* cancel = nullptr;  // optional
  // Largest body read, as received and as decoded (Content-Encoding); beyond it the transfer is aborted.
  int64_t max_response_bytes = int64_t{4} << 20;
};

class HttpTransport {
 public:
  virtual ~HttpTransport() = default;
  // Any HTTP status is a response; only transport failures are errors: kDeadlineExceeded (timeout),
  // kCancelled (the token), kUnavailable (connection refused/dropped, DNS, TLS), kResourceExhausted (a body over
  // `max_response_bytes`).
  virtual absl::StatusOr<HttpResponse> Post(const HttpRequest& request, const TransferOptions& options) = 0;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_HTTP_TRANSPORT_H_
