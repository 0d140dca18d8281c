#include "server/metrics.h"

namespace sgplan::server {

void Metrics::CountCall(const std::string& method, bool ok) {
  absl::MutexLock lock(&mutex_);
  auto& [calls, errors] = calls_[method];
  ++calls;
  if (!ok) ++errors;
}

void Metrics::AddPlan(uint64_t plan_expansions, bool optimal) {
  plans_finished.fetch_add(1);
  if (optimal) plans_optimal.fetch_add(1);
  expansions.fetch_add(plan_expansions);
}

void Metrics::AddLlm(uint64_t requests, uint64_t cache_hits) {
  llm_requests.fetch_add(requests);
  llm_cache_hits.fetch_add(cache_hits);
}

absl::flat_hash_map<std::string, std::pair<uint64_t, uint64_t>> Metrics::CallCounts() const {
  absl::MutexLock lock(&mutex_);
  return calls_;
}

}  // namespace sgplan::server
