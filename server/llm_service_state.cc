#include "server/llm_service_state.h"

#include <filesystem>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "llm_client/write_behind_cache.h"
#include "server/log.h"

namespace sgplan::server {

absl::StatusOr<std::unique_ptr<LlmServiceState>> LlmServiceState::Create(const llm::LlmConfig& config) {
  std::unique_ptr<LlmServiceState> state(new LlmServiceState());
  llm::CurlTransportOptions transport;
  transport.ca_bundle_path = config.ca_bundle_path;
  state->transport_ = std::make_unique<llm::CurlTransport>(transport);

  if (absl::StartsWith(config.cache_url, "sqlite://")) {
    // The state directory may not exist yet on a fresh host.
    const std::filesystem::path db(config.cache_url.substr(std::string_view("sqlite://").size()));
    std::error_code error;
    if (db.has_parent_path()) std::filesystem::create_directories(db.parent_path(), error);
    if (error) {
      return absl::FailedPreconditionError(
          absl::StrCat("--llm-cache: cannot create ", db.parent_path().string(), ": ", error.message()));
    }
  }
  llm::CacheLimits limits;
  limits.max_entries = config.cache_max_entries;
  limits.ttl = config.cache_ttl;
  absl::StatusOr<std::unique_ptr<llm::ResponseCache>> cache = llm::OpenResponseCache(config.cache_url, limits);
  if (!cache.ok()) {
    return absl::Status(cache.status().code(), absl::StrCat("--llm-cache: ", cache.status().message()));
  }
  if (*cache != nullptr) {
    // Stores go to a background writer: a locked or slow cache backend must not hold a request.
    llm::WriteBehindOptions write_behind;
    write_behind.log = [](absl::string_view line) {
      Log(LogLevel::kWarning, "llm cache", {{"event", std::string(line)}});
    };
    state->cache_ = std::make_unique<llm::WriteBehindCache>(*std::move(cache), std::move(write_behind));
  }

  SGPLAN_ASSIGN_OR_RETURN(state->prompts_, llm::PromptLibrary::Builtin());

  state->client_ = std::make_unique<llm::ChatClient>(config, state->transport_.get(), state->cache_.get(),
                                                     [](absl::string_view line) {
                                                       // Already redacted by the client.
                                                       Log(LogLevel::kDebug, "llm", {{"event", std::string(line)}});
                                                     });
  return state;
}

void FillLlmStats(const LlmServiceState& llm, sgplan::v1::ServerStats* stats) {
  const llm::ChatClientStats client = llm.client().stats();
  stats->set_llm_requests(static_cast<uint64_t>(client.requests));
  stats->set_llm_cache_hits(static_cast<uint64_t>(client.cache_hits));
  stats->set_llm_http_attempts(static_cast<uint64_t>(client.http_attempts));
  stats->set_llm_failures(static_cast<uint64_t>(client.failures));
  stats->set_llm_tokens(static_cast<uint64_t>(client.total_tokens));
  if (llm.cache() != nullptr) {
    const llm::CacheStats cache = llm.cache()->stats();
    stats->set_llm_cache_misses(static_cast<uint64_t>(cache.misses));
    stats->set_llm_cache_stores(static_cast<uint64_t>(cache.stores));
    stats->set_llm_cache_errors(static_cast<uint64_t>(cache.errors + cache.corrupt));
    stats->set_llm_cache_stores_pending(static_cast<uint64_t>(cache.pending));
    stats->set_llm_cache_stores_dropped(static_cast<uint64_t>(cache.dropped));
    stats->set_llm_cache(llm.cache()->Describe());
  } else {
    stats->set_llm_cache("none");
  }
}

}  // namespace sgplan::server
