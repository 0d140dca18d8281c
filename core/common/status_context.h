// A status with what was being done put in front of its message ("LoadSceneRequest.path: ..."), keeping its
// code and its payloads (such as the limit a refusal names, limit_status.h).
#ifndef SGPLAN_CORE_COMMON_STATUS_CONTEXT_H_
#define SGPLAN_CORE_COMMON_STATUS_CONTEXT_H_

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace sgplan::common {

inline absl::Status WithContext(absl::string_view context, const absl::Status& status) {
  if (status.ok()) return status;
  absl::Status out(status.code(), absl::StrCat(context, ": ", status.message()));
  status.ForEachPayload([&out](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_STATUS_CONTEXT_H_
