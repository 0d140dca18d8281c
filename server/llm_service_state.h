// The service's LLM side, built once at start when an endpoint is configured: the HTTP transport, the
// response cache (SQLite under --state-dir, or Redis), the thread-safe chat client and the prompt library.
// Shared by every TranslateMission / GenerateGuidance call.
#ifndef SGPLAN_SERVER_LLM_SERVICE_STATE_H_
#define SGPLAN_SERVER_LLM_SERVICE_STATE_H_

#include <memory>

#include "absl/status/statusor.h"
#include "llm_client/chat_client.h"
#include "llm_client/curl_transport.h"
#include "llm_client/llm_config.h"
#include "llm_client/prompt_template.h"
#include "llm_client/response_cache.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

class LlmServiceState {
 public:
  // Opens the cache (creating the SQLite file's directory) and loads the prompts; errors name the setting.
  static absl::StatusOr<std::unique_ptr<LlmServiceState>> Create(const llm::LlmConfig& config);

  llm::ChatClient& client() { return *client_; }
  const llm::ChatClient& client() const { return *client_; }
  const llm::PromptLibrary& prompts() const { return prompts_; }
  const llm::LlmConfig& config() const { return client_->config(); }
  llm::ResponseCache* cache() const { return cache_.get(); }  // null: no cache

 private:
  LlmServiceState() = default;

  std::unique_ptr<llm::CurlTransport> transport_;
  std::unique_ptr<llm::ResponseCache> cache_;
  std::unique_ptr<llm::ChatClient> client_;
  llm::PromptLibrary prompts_;
};

// GetStats' LLM counters: the chat client's requests, HTTP attempts, failures and tokens, and the cache's.
void FillLlmStats(const LlmServiceState& llm, sgplan::v1::ServerStats* stats);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_LLM_SERVICE_STATE_H_
