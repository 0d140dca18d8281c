// The response body decoder on its own: identity bodies pass through, gzip and zlib bodies are inflated (also when
// split anywhere, and several gzip members in a row), each side of the limit is enforced, and corrupt, truncated or
// unasked-for encodings are DataLoss.
#include "llm_client/body_decoder.h"

#include <zlib.h>

#include <string>

#include <gtest/gtest.h>

namespace sgplan::llm {
namespace {

// `text` compressed with gzip framing (window bits 15 + 16) or zlib framing (15).
std::string Compress(const std::string& text, int window_bits) {
  z_stream z{};
  deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, window_bits, 9, Z_DEFAULT_STRATEGY);
  std::string out(text.size() + 1024, '\0');  // deflate grows incompressible input by a few bytes only
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(static_cast<size_t>(z.total_out));
  deflateEnd(&z);
  return out;
}

TEST(BodyDecoderTest, IdentityBodyPassesThrough) {
  std::string body;
  BoundedBodyDecoder decoder("", 100, &body);
  EXPECT_TRUE(decoder.Append("{\"a\":").ok());
  EXPECT_TRUE(decoder.Append("1}").ok());
  EXPECT_TRUE(decoder.Finish().ok());
  EXPECT_EQ(body, "{\"a\":1}");
}

TEST(BodyDecoderTest, GzipAndZlibBodiesAreInflatedWhateverTheSplit) {
  const std::string text(300000, 'q');
  for (const auto& [encoding, bits] : {std::pair{"gzip", 31}, std::pair{"deflate", 15}}) {
    const std::string compressed = Compress(text, bits);
    for (size_t split : {size_t{1}, size_t{7}, compressed.size() / 2}) {
      std::string body;
      BoundedBodyDecoder decoder(encoding, 1 << 20, &body);
      for (size_t at = 0; at < compressed.size(); at += split) {
        ASSERT_TRUE(decoder.Append(absl::string_view(compressed).substr(at, split)).ok()) << encoding << " " << split;
      }
      EXPECT_TRUE(decoder.Finish().ok()) << encoding;
      EXPECT_EQ(body, text) << encoding << " split " << split;
    }
  }
}

TEST(BodyDecoderTest, ConsecutiveGzipMembersAreAllInflated) {
  std::string body;
  BoundedBodyDecoder decoder("gzip", 1000, &body);
  EXPECT_TRUE(decoder.Append(Compress("first ", 31) + Compress("second", 31)).ok());
  EXPECT_TRUE(decoder.Finish().ok());
  EXPECT_EQ(body, "first second");
}

TEST(BodyDecoderTest, DecodedBytesOverTheLimitAreResourceExhausted) {
  std::string body;
  BoundedBodyDecoder decoder("gzip", 4096, &body);
  const absl::Status status = decoder.Append(Compress(std::string(1 << 20, '\0'), 31));
  EXPECT_TRUE(absl::IsResourceExhausted(status)) << status;
  EXPECT_NE(status.message().find("decoded"), absl::string_view::npos) << status;
  EXPECT_LE(body.size(), 4096u);
}

TEST(BodyDecoderTest, ReceivedBytesOverTheLimitAreResourceExhausted) {
  std::string body;
  BoundedBodyDecoder decoder("", 10, &body);
  EXPECT_TRUE(decoder.Append("0123456789").ok());
  const absl::Status status = decoder.Append("x");
  EXPECT_TRUE(absl::IsResourceExhausted(status)) << status;
  EXPECT_NE(status.message().find("as received"), absl::string_view::npos) << status;
}

TEST(BodyDecoderTest, CorruptTruncatedAndUnaskedEncodingsAreDataLoss) {
  std::string body;
  BoundedBodyDecoder corrupt("gzip", 1000, &body);
  EXPECT_TRUE(absl::IsDataLoss(corrupt.Append("plain text, not a gzip stream")));

  const std::string whole = Compress(std::string(5000, 'z'), 31);
  BoundedBodyDecoder truncated("gzip", 100000, &body);
  EXPECT_TRUE(truncated.Append(absl::string_view(whole).substr(0, whole.size() / 2)).ok());
  EXPECT_TRUE(absl::IsDataLoss(truncated.Finish()));

  BoundedBodyDecoder brotli("br", 1000, &body);
  EXPECT_TRUE(absl::IsDataLoss(brotli.Append("anything")));
}

}  // namespace
}  // namespace sgplan::llm
