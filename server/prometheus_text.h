// The service's counters (the GetStats answer) and the process's CPU time and resident memory in the Prometheus
// text exposition format 0.0.4, for the HTTP door's GET /metrics: names `sgplan_…` in base units, `_total` for
// counters, `_bytes` and `_seconds` for sizes and times, one `# HELP` and `# TYPE` line per family.
#ifndef SGPLAN_SERVER_PROMETHEUS_TEXT_H_
#define SGPLAN_SERVER_PROMETHEUS_TEXT_H_

#include <string>

#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// The Content-Type of the format.
inline constexpr char kPrometheusTextType[] = "text/plain; version=0.0.4; charset=utf-8";

std::string PrometheusText(const sgplan::v1::ServerStats& stats);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PROMETHEUS_TEXT_H_
