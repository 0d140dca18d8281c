// tests/llm: a scripted OpenAI-compatible chat server on 127.0.0.1 — a test double for the LLM client.
// Each test adds rules: the first rule whose substring occurs in the request's messages answers with its next
// scripted reply (the last one repeats). Replies can be answers, HTTP errors with headers (429 + Retry-After),
// slow answers, malformed JSON, a dropped connection, a gzip body that inflates to gigabytes, a chunked body that
// never ends or a compressed one that never ends and decodes to nothing. Every request is recorded with its arrival
// time.
#ifndef SGPLAN_TESTS_LLM_MOCK_LLM_SERVER_H_
#define SGPLAN_TESTS_LLM_MOCK_LLM_SERVER_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

namespace httplib {
class Server;
}

namespace sgplan::llm::testing {

struct MockReply {
  int status = 200;
  std::string content;   // the assistant's answer, wrapped in a chat completion JSON (when raw_body is empty)
  std::string raw_body;  // sent verbatim instead (malformed JSON, error objects)
  std::vector<std::pair<std::string, std::string>> headers;
  absl::Duration delay = absl::ZeroDuration();  // before answering
  bool drop_connection = false;                 // announce a body, then close the connection without it
  std::string finish_reason = "stop";
  // The mock's HTTP library compresses JSON bodies for clients that accept gzip; other types go as they are.
  std::string content_type = "application/json";
  int64_t gzip_bomb_bytes = 0;      // > 0: a Content-Encoding: gzip body that inflates to this many zero bytes
  bool endless_chunks = false;      // a chunked body that never ends (until the client goes away)
  bool endless_empty_gzip = false;  // a chunked gzip body of empty deflate blocks: endless, yet decodes to nothing

  static MockReply Answer(std::string content) {
    MockReply r;
    r.content = std::move(content);
    return r;
  }
  static MockReply GzipBomb(int64_t inflated_bytes) {
    MockReply r;
    r.gzip_bomb_bytes = inflated_bytes;
    return r;
  }
  static MockReply EndlessChunks() {
    MockReply r;
    r.endless_chunks = true;
    return r;
  }
  static MockReply EndlessEmptyGzip() {
    MockReply r;
    r.endless_empty_gzip = true;
    return r;
  }
  static MockReply Error(int status, std::string message) {
    MockReply r;
    r.status = status;
    r.raw_body = "{\"error\": {\"message\": \"" + message + "\", \"type\": \"mock\"}}";
    return r;
  }
};

struct RecordedRequest {
  absl::Time arrived;
  std::string body;
  std::string authorization;  // the Authorization header as received
  std::string messages_text;  // every message's content, joined by "\n"
  std::string last_user_message;
  double temperature = -1;
};

class MockLlmServer {
 public:
  MockLlmServer();  // listens on a free loopback port at once
  ~MockLlmServer();

  // Rules are tried in the order added; "" matches every request.
  void AddRule(std::string when_contains, std::vector<MockReply> replies);
  std::string base_url() const;  // http://127.0.0.1:<port>/v1
  int port() const { return port_; }
  std::vector<RecordedRequest> requests() const;
  int request_count() const;
  int max_in_flight() const { return max_in_flight_.load(); }          // most requests being answered at once
  int64_t body_bytes_sent() const { return body_bytes_sent_.load(); }  // of gzip bombs and endless bodies, as sent

 private:
  struct Rule {
    std::string when_contains;
    std::vector<MockReply> replies;
    size_t next = 0;
  };
  MockReply Choose(const std::string& messages_text);

  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<int> in_flight_{0};
  std::atomic<int> max_in_flight_{0};
  std::atomic<int64_t> body_bytes_sent_{0};
  mutable absl::Mutex mutex_;
  std::vector<Rule> rules_ ABSL_GUARDED_BY(mutex_);
  std::vector<RecordedRequest> requests_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace sgplan::llm::testing

#endif  // SGPLAN_TESTS_LLM_MOCK_LLM_SERVER_H_
