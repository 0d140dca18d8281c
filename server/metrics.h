// Process-lifetime counters of the service, exposed over the API (GetStats) and in logs: calls and errors
// per method, plans and their expansions, LLM cache hits. Lock-free; shared by all calls.
#ifndef SGPLAN_SERVER_METRICS_H_
#define SGPLAN_SERVER_METRICS_H_

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// Seconds in fixed buckets (from 0.5 ms to 5 min), with their sum and count.
struct LatencyHistogram {
  static constexpr std::array<double, 18> kUpperBounds = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25,
                                                          0.5,    1,     2.5,    5,     10,   30,    60,   120, 300};
  std::array<uint64_t, kUpperBounds.size() + 1> counts{};  // the last: above every bound
  double sum = 0;
  uint64_t count = 0;
  void Add(double seconds);
};

struct MethodCounts {
  uint64_t calls = 0;
  uint64_t errors = 0;
  absl::flat_hash_map<std::string, uint64_t> by_code;  // gRPC code name -> calls
  LatencyHistogram latency;
};

class Metrics {
 public:
  // A call of `method` that arrived at `start` ended now with `status`.
  void CountCall(const std::string& method, const absl::Status& status, absl::Time start);
  // A plan ended: its expansions, whether proven optimal, and its seconds from the request to the first path and
  // to the optimum (absent: none streamed).
  void AddPlan(uint64_t expansions, bool optimal, std::optional<double> first_path_s, std::optional<double> optimum_s);
  void AddLlm(uint64_t requests, uint64_t cache_hits);
  std::atomic<uint64_t> plans_started{0};  // admitted (given a running slot)
  std::atomic<uint64_t> plans_refused{0};  // RESOURCE_EXHAUSTED by admission or the per-client limit
  std::atomic<double> last_plan_stopped_unix_s{0};
  std::atomic<double> last_plan_freed_unix_s{0};  // its search's memory freed, after the slot went back
  std::atomic<uint64_t> plans_finished{0};
  std::atomic<uint64_t> plans_optimal{0};
  std::atomic<uint64_t> plans_running{0};
  std::atomic<uint64_t> expansions{0};
  std::atomic<uint64_t> llm_requests{0};
  std::atomic<uint64_t> llm_cache_hits{0};
  absl::flat_hash_map<std::string, MethodCounts> CallCounts() const;
  // The plans' first-path and optimum times.
  std::pair<LatencyHistogram, LatencyHistogram> PlanTimes() const;

 private:
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<std::string, MethodCounts> calls_ ABSL_GUARDED_BY(mutex_);
  LatencyHistogram first_path_ ABSL_GUARDED_BY(mutex_), optimum_ ABSL_GUARDED_BY(mutex_);
};

// The GetStats form of one method's counts, and of a histogram.
void FillMethodStats(const std::string& method, const MethodCounts& counts, sgplan::v1::MethodStats* out);
void FillHistogram(const LatencyHistogram& histogram, sgplan::v1::Histogram* out);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_METRICS_H_
