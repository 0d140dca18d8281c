#include "tests/llm/mock_llm_server.h"

#include <httplib.h>
#include <zlib.h>

#include "absl/strings/match.h"
#include "nlohmann/json.hpp"

namespace sgplan::llm::testing {
namespace {

constexpr size_t kBombBlockBytes = size_t{1} << 20;
constexpr char kGzipHeader[] = "\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\xff";  // deflate, no name, no time (10 bytes)

// `count` empty, non-final stored deflate blocks (5 bytes each, byte-aligned): they decode to nothing.
std::string EmptyStoredBlocks(size_t count) {
  std::string out;
  for (size_t i = 0; i < count; ++i) out.append("\x00\x00\x00\xff\xff", 5);
  return out;
}

// Raw deflate of one block of zeros after a full flush: the compressor starts each such block from an empty history,
// so the same bytes encode every block and a stream of N blocks is this string N times.
std::string DeflatedZeroBlock() {
  z_stream z{};
  deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 9, Z_DEFAULT_STRATEGY);
  std::string zeros(kBombBlockBytes, '\0');
  std::string out(kBombBlockBytes, '\0');
  z.next_in = reinterpret_cast<Bytef*>(zeros.data());
  z.avail_in = static_cast<uInt>(zeros.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FULL_FLUSH);
  out.resize(out.size() - z.avail_out);
  deflateEnd(&z);
  return out;
}

void AppendLittleEndian32(std::string* out, uint32_t value) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

// A valid gzip member inflating to `inflated` zero bytes (rounded up to whole blocks): ~1 KB per MiB inflated.
std::string GzipBomb(int64_t inflated) {
  static const std::string block = DeflatedZeroBlock();
  const int64_t blocks = (inflated + static_cast<int64_t>(kBombBlockBytes) - 1) / static_cast<int64_t>(kBombBlockBytes);
  std::string zeros(kBombBlockBytes, '\0');
  const uLong block_crc = crc32(0, reinterpret_cast<const Bytef*>(zeros.data()), static_cast<uInt>(zeros.size()));
  std::string body(kGzipHeader, 10);
  body.reserve(body.size() + block.size() * static_cast<size_t>(blocks) + 16);
  uLong crc = 0;
  for (int64_t i = 0; i < blocks; ++i) {
    body += block;
    crc = crc32_combine(crc, block_crc, static_cast<z_off_t>(kBombBlockBytes));
  }
  body.append("\x03\x00", 2);  // the final, empty, fixed-Huffman block
  AppendLittleEndian32(&body, static_cast<uint32_t>(crc));
  AppendLittleEndian32(&body, static_cast<uint32_t>(static_cast<uint64_t>(blocks) * kBombBlockBytes));
  return body;
}

}  // namespace

MockLlmServer::MockLlmServer() : server_(std::make_unique<httplib::Server>()) {
  server_->set_tcp_nodelay(true);  // no Nagle stalls between the header and body writes
  server_->Post("/v1/chat/completions", [this](const httplib::Request& req, httplib::Response& res) {
    const int now_in_flight = ++in_flight_;
    for (int seen = max_in_flight_.load();
         now_in_flight > seen && !max_in_flight_.compare_exchange_weak(seen, now_in_flight);) {
    }
    struct Leave {
      std::atomic<int>* counter;
      ~Leave() { --*counter; }
    } leave{&in_flight_};
    RecordedRequest record;
    record.arrived = absl::Now();
    record.body = req.body;
    record.authorization = req.get_header_value("Authorization");
    nlohmann::json body = nlohmann::json::parse(req.body, nullptr, false);
    if (!body.is_discarded() && body.contains("messages")) {
      for (const auto& m : body["messages"]) {
        std::string content = m.value("content", "");
        record.messages_text += content + "\n";
        if (m.value("role", "") == "user") record.last_user_message = content;
      }
      record.temperature = body.value("temperature", -1.0);
    }
    const std::string messages_text = record.messages_text;
    {
      absl::MutexLock lock(&mutex_);
      requests_.push_back(std::move(record));
    }
    MockReply reply = Choose(messages_text);
    // Sleep in slices so the server can stop while a slow answer is pending.
    absl::Time until = absl::Now() + reply.delay;
    while (absl::Now() < until && !stopping_.load()) absl::SleepFor(absl::Milliseconds(5));

    res.status = reply.status;
    for (const auto& [name, value] : reply.headers) res.set_header(name, value);
    if (reply.drop_connection) {
      res.set_content_provider(1000, "application/json", [](size_t, size_t, httplib::DataSink&) { return false; });
      return;
    }
    if (reply.gzip_bomb_bytes > 0) {
      std::string bomb = GzipBomb(reply.gzip_bomb_bytes);
      body_bytes_sent_ += static_cast<int64_t>(bomb.size());
      res.set_header("Content-Encoding", "gzip");
      res.set_content(std::move(bomb), "application/octet-stream");  // sent as is: already compressed
      return;
    }
    if (reply.endless_chunks) {
      res.set_chunked_content_provider("application/json", [this](size_t, httplib::DataSink& sink) {
        static const std::string chunk(64 * 1024, ' ');  // JSON whitespace: never a complete document
        if (stopping_.load()) return false;
        if (!sink.write(chunk.data(), chunk.size())) return false;
        body_bytes_sent_ += static_cast<int64_t>(chunk.size());
        return true;
      });
      return;
    }
    if (reply.endless_empty_gzip) {
      res.set_header("Content-Encoding", "gzip");
      res.set_chunked_content_provider("application/octet-stream", [this](size_t offset, httplib::DataSink& sink) {
        static const std::string blocks = EmptyStoredBlocks(64 * 1024 / 5);
        if (stopping_.load()) return false;
        const std::string chunk = offset == 0 ? std::string(kGzipHeader, 10) + blocks : blocks;
        if (!sink.write(chunk.data(), chunk.size())) return false;
        body_bytes_sent_ += static_cast<int64_t>(chunk.size());
        return true;
      });
      return;
    }
    std::string text = reply.raw_body;
    if (text.empty()) {
      nlohmann::json answer = {
          {"id", "chatcmpl-mock"},
          {"object", "chat.completion"},
          {"model", body.is_discarded() ? "" : body.value("model", "")},
          {"choices",
           {{{"index", 0},
             {"message", {{"role", "assistant"}, {"content", reply.content}}},
             {"finish_reason", reply.finish_reason}}}},
          {"usage",
           {{"prompt_tokens", static_cast<int64_t>(messages_text.size() / 4)},
            {"completion_tokens", static_cast<int64_t>(reply.content.size() / 4)},
            {"total_tokens", static_cast<int64_t>((messages_text.size() + reply.content.size()) / 4)}}}};
      text = answer.dump();
    }
    res.set_content(text, reply.content_type);
  });
  port_ = server_->bind_to_any_port("127.0.0.1");
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  while (!server_->is_running()) absl::SleepFor(absl::Milliseconds(1));
}

MockLlmServer::~MockLlmServer() {
  stopping_ = true;
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

void MockLlmServer::AddRule(std::string when_contains, std::vector<MockReply> replies) {
  absl::MutexLock lock(&mutex_);
  rules_.push_back(Rule{std::move(when_contains), std::move(replies), 0});
}

MockReply MockLlmServer::Choose(const std::string& messages_text) {
  absl::MutexLock lock(&mutex_);
  for (Rule& rule : rules_) {
    if (rule.replies.empty() || !absl::StrContains(messages_text, rule.when_contains)) continue;
    MockReply reply = rule.replies[std::min(rule.next, rule.replies.size() - 1)];
    rule.next++;
    return reply;
  }
  return MockReply::Error(400, "mock: no scripted answer matches this request");
}

std::string MockLlmServer::base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

std::vector<RecordedRequest> MockLlmServer::requests() const {
  absl::MutexLock lock(&mutex_);
  return requests_;
}

int MockLlmServer::request_count() const {
  absl::MutexLock lock(&mutex_);
  return static_cast<int>(requests_.size());
}

}  // namespace sgplan::llm::testing
