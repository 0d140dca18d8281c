#include "llm_client/body_decoder.h"

#include <zlib.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace sgplan::llm {
namespace {

constexpr size_t kInflateSliceBytes = 64 * 1024;

absl::Status OverLimit(absl::string_view what, int64_t limit) {
  return absl::ResourceExhaustedError(
      absl::StrCat("the response body ", what, " is over the limit of ", limit, " bytes (--llm-max-response-bytes)"));
}

}  // namespace

BoundedBodyDecoder::BoundedBodyDecoder(absl::string_view content_encoding, int64_t limit, std::string* body)
    : coding_([&] {
        const std::string name = absl::AsciiStrToLower(absl::StripAsciiWhitespace(content_encoding));
        if (name.empty() || name == "identity") return Coding::kIdentity;
        if (name == "gzip" || name == "x-gzip" || name == "deflate") return Coding::kZlib;
        return Coding::kUnsupported;
      }()),
      encoding_name_(content_encoding),
      limit_(limit),
      body_(body) {
  if (coding_ != Coding::kZlib) return;
  stream_ = std::make_unique<z_stream_s>();
  // 15 + 32: zlib or gzip framing, detected from the header.
  if (inflateInit2(stream_.get(), 15 + 32) != Z_OK) stream_.reset();
}

BoundedBodyDecoder::~BoundedBodyDecoder() {
  if (stream_ != nullptr) inflateEnd(stream_.get());
}

absl::Status BoundedBodyDecoder::Append(absl::string_view received) {
  received_ += static_cast<int64_t>(received.size());
  if (received_ > limit_) return OverLimit("as received", limit_);
  switch (coding_) {
    case Coding::kIdentity:
      body_->append(received.data(), received.size());
      return absl::OkStatus();
    case Coding::kUnsupported:
      return absl::DataLossError(
          absl::StrCat("the response has Content-Encoding '", encoding_name_, "', which was not asked for"));
    case Coding::kZlib:
      return Inflate(received);
  }
  return absl::InternalError("unknown content coding");
}

absl::Status BoundedBodyDecoder::Inflate(absl::string_view input) {
  if (stream_ == nullptr) return absl::ResourceExhaustedError("zlib could not allocate an inflate stream");
  z_stream& z = *stream_;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(input.data()));
  z.avail_in = static_cast<uInt>(input.size());
  char slice[kInflateSliceBytes];
  while (true) {
    if (stream_ended_) {
      if (z.avail_in == 0) break;
      // Another gzip member follows the first.
      if (inflateReset(&z) != Z_OK) return absl::DataLossError("the compressed response body is corrupt");
      stream_ended_ = false;
    }
    z.next_out = reinterpret_cast<Bytef*>(slice);
    z.avail_out = sizeof slice;
    const int result = inflate(&z, Z_NO_FLUSH);
    if (result != Z_OK && result != Z_STREAM_END && result != Z_BUF_ERROR) {
      return absl::DataLossError(
          absl::StrCat("the compressed response body is corrupt (zlib: ", z.msg != nullptr ? z.msg : "error", ")"));
    }
    const size_t produced = sizeof slice - z.avail_out;
    if (static_cast<int64_t>(body_->size() + produced) > limit_) return OverLimit("decoded", limit_);
    body_->append(slice, produced);
    stream_ended_ = result == Z_STREAM_END;
    // Done with this input once it is all consumed and the output slice was not filled (nothing left pending).
    if (result == Z_BUF_ERROR || (z.avail_in == 0 && z.avail_out != 0)) break;
  }
  return absl::OkStatus();
}

absl::Status BoundedBodyDecoder::Finish() {
  if (coding_ == Coding::kZlib && received_ > 0 && !stream_ended_) {
    return absl::DataLossError("the compressed response body ends before its stream does");
  }
  return absl::OkStatus();
}

}  // namespace sgplan::llm
