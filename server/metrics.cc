#include "server/metrics.h"

#include "absl/time/clock.h"

namespace sgplan::server {

void LatencyHistogram::Add(double seconds) {
  size_t bucket = 0;
  while (bucket < kUpperBounds.size() && seconds > kUpperBounds[bucket]) ++bucket;
  ++counts[bucket];
  sum += seconds;
  ++count;
}

void Metrics::CountCall(const std::string& method, const absl::Status& status, absl::Time start) {
  const double seconds = absl::ToDoubleSeconds(absl::Now() - start);
  absl::MutexLock lock(&mutex_);
  MethodCounts& counts = calls_[method];
  ++counts.calls;
  if (!status.ok()) ++counts.errors;
  ++counts.by_code[absl::StatusCodeToString(status.code())];
  counts.latency.Add(seconds);
}

void Metrics::AddPlan(uint64_t plan_expansions, bool optimal, std::optional<double> first_path_s,
                      std::optional<double> optimum_s) {
  plans_finished.fetch_add(1);
  if (optimal) plans_optimal.fetch_add(1);
  expansions.fetch_add(plan_expansions);
  absl::MutexLock lock(&mutex_);
  if (first_path_s) first_path_.Add(*first_path_s);
  if (optimum_s) optimum_.Add(*optimum_s);
}

std::pair<LatencyHistogram, LatencyHistogram> Metrics::PlanTimes() const {
  absl::MutexLock lock(&mutex_);
  return {first_path_, optimum_};
}

void Metrics::AddLlm(uint64_t requests, uint64_t cache_hits) {
  llm_requests.fetch_add(requests);
  llm_cache_hits.fetch_add(cache_hits);
}

absl::flat_hash_map<std::string, MethodCounts> Metrics::CallCounts() const {
  absl::MutexLock lock(&mutex_);
  return calls_;
}

void FillMethodStats(const std::string& method, const MethodCounts& counts, sgplan::v1::MethodStats* out) {
  out->set_method(method);
  out->set_calls(counts.calls);
  out->set_errors(counts.errors);
  for (const auto& [code, calls] : counts.by_code) (*out->mutable_calls_by_code())[code] = calls;
  FillHistogram(counts.latency, out->mutable_latency_s());
}

void FillHistogram(const LatencyHistogram& histogram, sgplan::v1::Histogram* out) {
  for (double bound : LatencyHistogram::kUpperBounds) out->add_upper_bounds(bound);
  for (uint64_t count : histogram.counts) out->add_counts(count);
  out->set_sum(histogram.sum);
  out->set_count(histogram.count);
}

}  // namespace sgplan::server
