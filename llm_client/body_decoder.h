// llm_client: an HTTP response body as it arrives, decoded (Content-Encoding gzip or deflate, through zlib) and
// bounded both ways: the bytes received and the bytes decoded may each reach the limit, no more. libcurl's own
// decoding cannot bound the received side (its counters count decoded bytes), so a compressed body that decodes
// to nothing could otherwise run for ever; and a small one may inflate to gigabytes.
#ifndef SGPLAN_LLM_CLIENT_BODY_DECODER_H_
#define SGPLAN_LLM_CLIENT_BODY_DECODER_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

struct z_stream_s;  // zlib's inflate state

namespace sgplan::llm {

class BoundedBodyDecoder {
 public:
  // `content_encoding`: the response's header value ("" or "identity": none). DataLoss from Append for any other
  // than gzip, x-gzip and deflate (the only ones asked for).
  BoundedBodyDecoder(absl::string_view content_encoding, int64_t limit, std::string* body);
  ~BoundedBodyDecoder();
  BoundedBodyDecoder(const BoundedBodyDecoder&) = delete;
  BoundedBodyDecoder& operator=(const BoundedBodyDecoder&) = delete;

  // Adds received bytes. ResourceExhausted once received or decoded bytes pass the limit; DataLoss for a corrupt
  // compressed stream.
  absl::Status Append(absl::string_view received);
  // At the end of the transfer: DataLoss when a compressed stream stopped before its end.
  absl::Status Finish();

 private:
  absl::Status Inflate(absl::string_view input);

  enum class Coding { kIdentity, kZlib, kUnsupported };
  const Coding coding_;
  const std::string encoding_name_;
  const int64_t limit_;
  std::string* const body_;
  int64_t received_ = 0;
  std::unique_ptr<z_stream_s> stream_;  // kZlib only
  bool stream_ended_ = false;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_BODY_DECODER_H_
