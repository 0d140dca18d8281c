#include "tests/llm/mock_llm_server.h"

#include <httplib.h>

#include "absl/strings/match.h"
#include "nlohmann/json.hpp"

namespace sgplan::llm::testing {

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
    res.set_content(text, "application/json");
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
