#include "server/prometheus_text.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/string_view.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// Whole numbers (every counter) exactly, others with 15 significant digits (StrCat would keep six).
std::string FormatValue(double value) {
  if (value == static_cast<double>(static_cast<int64_t>(value)) && value < 9.0e15 && value > -9.0e15) {
    return absl::StrCat(static_cast<int64_t>(value));
  }
  return absl::StrFormat("%.15g", value);  // round-trips what the service computed, without noise digits
}

// The format's escapes in label values: backslash, double quote and line feed.
std::string EscapeLabelValue(absl::string_view value) {
  return absl::StrReplaceAll(value, {{"\\", "\\\\"}, {"\"", "\\\""}, {"\n", "\\n"}});
}

void Header(std::string* out, absl::string_view name, absl::string_view type, absl::string_view help) {
  absl::StrAppend(out, "# HELP ", name, " ", help, "\n# TYPE ", name, " ", type, "\n");
}

// One metric family: its HELP and TYPE lines, then its samples.
class Family {
 public:
  Family(std::string* out, absl::string_view name, absl::string_view type, absl::string_view help)
      : out_(out), name_(name) {
    Header(out_, name, type, help);
  }
  void Sample(double value) { absl::StrAppend(out_, name_, " ", FormatValue(value), "\n"); }
  void Sample(absl::string_view label, absl::string_view label_value, double value) {
    absl::StrAppend(out_, name_, "{", label, "=\"", EscapeLabelValue(label_value), "\"} ", FormatValue(value), "\n");
  }

 private:
  std::string* out_;
  absl::string_view name_;
};

void One(std::string* out, absl::string_view name, absl::string_view type, absl::string_view help, double value) {
  Family(out, name, type, help).Sample(value);
}

// A label set in the format: {a="x",b="y"}.
std::string Labels(std::initializer_list<std::pair<absl::string_view, absl::string_view>> labels) {
  std::string out = "{";
  for (const auto& [name, value] : labels) {
    absl::StrAppend(&out, out.size() > 1 ? "," : "", name, "=\"", EscapeLabelValue(value), "\"");
  }
  return out + "}";
}

void AppendCalls(const v1::ServerStats& s, std::string* out) {
  Header(out, "sgplan_rpc_calls_total", "counter", "Calls per RPC method and gRPC code.");
  for (const v1::MethodStats& m : s.methods()) {
    for (const auto& [code, calls] : m.calls_by_code()) {
      absl::StrAppend(out, "sgplan_rpc_calls_total", Labels({{"method", m.method()}, {"code", code}}), " ",
                      FormatValue(static_cast<double>(calls)), "\n");
    }
  }
  Family errors(out, "sgplan_rpc_errors_total", "counter", "Calls per RPC method that ended in an error status.");
  for (const v1::MethodStats& m : s.methods()) errors.Sample("method", m.method(), static_cast<double>(m.errors()));
}

// A histogram family's samples for one label set ({} or {method="..."}): cumulative buckets, +Inf, sum, count.
void AppendHistogram(std::string* out, absl::string_view name, absl::string_view method, const v1::Histogram& h) {
  auto labels = [method](absl::string_view le) {
    if (method.empty()) return le.empty() ? std::string() : Labels({{"le", le}});
    return le.empty() ? Labels({{"method", method}}) : Labels({{"method", method}, {"le", le}});
  };
  uint64_t cumulative = 0;
  for (int i = 0; i < h.counts_size(); ++i) {
    cumulative += h.counts(i);
    const std::string le = i < h.upper_bounds_size() ? FormatValue(h.upper_bounds(i)) : "+Inf";
    absl::StrAppend(out, name, "_bucket", labels(le), " ", FormatValue(static_cast<double>(cumulative)), "\n");
  }
  absl::StrAppend(out, name, "_sum", labels(""), " ", FormatValue(h.sum()), "\n");
  absl::StrAppend(out, name, "_count", labels(""), " ", FormatValue(static_cast<double>(h.count())), "\n");
}

void AppendLatencies(const v1::ServerStats& s, std::string* out) {
  Header(out, "sgplan_rpc_duration_seconds", "histogram",
         "Time from a call's arrival to its answer (a Plan: to its stream's end), per RPC method.");
  for (const v1::MethodStats& m : s.methods()) {
    if (m.has_latency_s()) AppendHistogram(out, "sgplan_rpc_duration_seconds", m.method(), m.latency_s());
  }
}

void AppendPlans(const v1::ServerStats& s, std::string* out) {
  One(out, "sgplan_plans_started_total", "counter", "Plans admitted to a running slot.", s.plans_started());
  One(out, "sgplan_plans_finished_total", "counter", "Plans that ended, whatever their status.", s.plans_finished());
  One(out, "sgplan_plans_optimal_total", "counter", "Plans that ended with a proven optimum.", s.plans_optimal());
  One(out, "sgplan_plans_refused_total", "counter", "Plans refused RESOURCE_EXHAUSTED (queue or per-client limit).",
      s.plans_refused());
  One(out, "sgplan_plans_running", "gauge", "Plans running now.", s.plans_running());
  One(out, "sgplan_plans_queued", "gauge", "Plans waiting for a slot now.", s.plans_queued());
  One(out, "sgplan_search_expansions_total", "counter", "States expanded by all searches.", s.expansions());
}

void AppendPlanTimes(const v1::ServerStats& s, std::string* out) {
  Header(out, "sgplan_plan_first_path_seconds", "histogram", "Time from a plan's request to its first path.");
  AppendHistogram(out, "sgplan_plan_first_path_seconds", "", s.plan_first_path_s());
  Header(out, "sgplan_plan_optimum_seconds", "histogram", "Time from a plan's request to its proven optimum.");
  AppendHistogram(out, "sgplan_plan_optimum_seconds", "", s.plan_optimum_s());
}

void AppendMemory(const v1::ServerStats& s, std::string* out) {
  One(out, "sgplan_scenes_loaded", "gauge", "Scenes loaded.", s.scenes_loaded());
  One(out, "sgplan_scene_memory_bytes", "gauge", "Memory held by the loaded scenes.", s.scene_memory_bytes());
  One(out, "sgplan_planner_memory_bytes", "gauge", "Memory held by mission planners, idle and in use.",
      s.planner_memory_bytes());
  One(out, "sgplan_planner_memory_budget_bytes", "gauge", "The planner memory budget.",
      s.planner_memory_budget_bytes());
  One(out, "sgplan_planners_idle", "gauge", "Mission planners kept idle for reuse.", s.planners_idle());
  One(out, "sgplan_planners_in_use", "gauge", "Mission planners in use by plans.", s.planners_in_use());
  One(out, "sgplan_planners_evicted_total", "counter", "Idle planners freed to stay within the budget.",
      s.planners_evicted());
  One(out, "sgplan_missions_compiled", "gauge", "Compiled missions kept.", s.missions_compiled());
}

void AppendLlm(const v1::ServerStats& s, std::string* out) {
  One(out, "sgplan_llm_requests_total", "counter", "LLM requests made by calls.", s.llm_requests());
  One(out, "sgplan_llm_http_attempts_total", "counter", "POSTs to the LLM endpoint, retries included.",
      s.llm_http_attempts());
  One(out, "sgplan_llm_failures_total", "counter", "LLM requests that ended in an error.", s.llm_failures());
  One(out, "sgplan_llm_tokens_total", "counter", "Tokens the LLM endpoint spent.", s.llm_tokens());
  One(out, "sgplan_llm_cache_hits_total", "counter", "LLM answers served from the cache.", s.llm_cache_hits());
  One(out, "sgplan_llm_cache_misses_total", "counter", "LLM cache lookups that found nothing.", s.llm_cache_misses());
  One(out, "sgplan_llm_cache_errors_total", "counter", "LLM cache backend failures.", s.llm_cache_errors());
}

// CPU seconds (user + system) and resident bytes of this process.
void AppendProcess(const v1::ServerStats& s, std::string* out) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  uint64_t size_pages = 0, resident_pages = 0;
  std::ifstream("/proc/self/statm") >> size_pages >> resident_pages;
  One(out, "process_cpu_seconds_total", "counter", "User and system CPU time of the process.", cpu);
  One(out, "process_resident_memory_bytes", "gauge", "Resident memory of the process.",
      static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)));
  One(out, "sgplan_uptime_seconds", "gauge", "Time since the service started.", s.uptime_s());
  One(out, "sgplan_log_lines_dropped_total", "counter", "Log lines dropped because stderr was not drained.",
      s.log_lines_dropped());
}

}  // namespace

std::string PrometheusText(const v1::ServerStats& stats) {
  std::string out;
  AppendCalls(stats, &out);
  AppendLatencies(stats, &out);
  AppendPlans(stats, &out);
  AppendPlanTimes(stats, &out);
  AppendMemory(stats, &out);
  AppendLlm(stats, &out);
  AppendProcess(stats, &out);
  return out;
}

}  // namespace sgplan::server
