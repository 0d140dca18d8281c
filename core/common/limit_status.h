// Refusals for exceeding a configured limit: RESOURCE_EXHAUSTED carrying the limit's name as a payload, so
// the layer that set the limit (a server flag, a tool option) can tell the client which setting to raise
// without core knowing how limits are configured.
#ifndef SGPLAN_CORE_COMMON_LIMIT_STATUS_H_
#define SGPLAN_CORE_COMMON_LIMIT_STATUS_H_

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/string_view.h"

namespace sgplan::common {

inline constexpr char kLimitPayloadUrl[] = "type.sgplan/limit";

// `limit` is a stable name such as "yaml_nodes" or "grid_cells".
inline absl::Status LimitExceededError(absl::string_view message, absl::string_view limit) {
  absl::Status status = absl::ResourceExhaustedError(message);
  status.SetPayload(kLimitPayloadUrl, absl::Cord(limit));
  return status;
}

// The name given to LimitExceededError, if `status` is such a refusal.
inline std::optional<std::string> ExceededLimit(const absl::Status& status) {
  const auto payload = status.GetPayload(kLimitPayloadUrl);
  if (!payload) return std::nullopt;
  return std::string(*payload);
}

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_LIMIT_STATUS_H_
