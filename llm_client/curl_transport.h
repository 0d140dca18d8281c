// llm_client: HttpTransport over libcurl. Keeps a pool of (multi, easy) handle pairs so connections are
// kept alive and reused across requests and threads; polls in short slices so cancellation is prompt.
// TLS peer and host verification are always on; proxies come from the environment as curl reads them. The body is
// decoded here, not by libcurl, and bounded as received and as decoded (body_decoder.h).
#ifndef SGPLAN_LLM_CLIENT_CURL_TRANSPORT_H_
#define SGPLAN_LLM_CLIENT_CURL_TRANSPORT_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "llm_client/http_transport.h"

namespace sgplan::llm {

struct CurlTransportOptions {
  std::string ca_bundle_path;  // empty: curl's built-in CA store
  std::string user_agent = "sgplan-llm/0.1";
};

class CurlTransport : public HttpTransport {
 public:
  explicit CurlTransport(CurlTransportOptions options = {});
  ~CurlTransport() override;
  CurlTransport(const CurlTransport&) = delete;
  CurlTransport& operator=(const CurlTransport&) = delete;

  absl::StatusOr<HttpResponse> Post(const HttpRequest& request, const TransferOptions& options) override;

  // Connections opened so far (a reused keep-alive connection does not count).
  int64_t connections_opened() const { return connections_opened_.load(); }

 private:
  struct Handle;
  std::unique_ptr<Handle> Acquire();
  void Release(std::unique_ptr<Handle> handle);

  CurlTransportOptions options_;
  absl::Mutex mutex_;
  std::vector<std::unique_ptr<Handle>> idle_ ABSL_GUARDED_BY(mutex_);
  std::atomic<int64_t> connections_opened_{0};
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_CURL_TRANSPORT_H_
