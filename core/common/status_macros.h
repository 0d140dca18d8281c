// Status propagation in the style of abseil's internal macros (which Debian's Abseil does not ship):
//   SGPLAN_RETURN_IF_ERROR(DoThing());                 // returns the status when it is not OK
//   SGPLAN_ASSIGN_OR_RETURN(auto graph, Load(path));   // returns the status, else moves the value into `graph`
// The enclosing function returns absl::Status or any absl::StatusOr<T>.
#ifndef SGPLAN_CORE_COMMON_STATUS_MACROS_H_
#define SGPLAN_CORE_COMMON_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define SGPLAN_RETURN_IF_ERROR(expr)                                                         \
  do {                                                                                       \
    if (::absl::Status sgplan_status_ = (expr); !sgplan_status_.ok()) return sgplan_status_; \
  } while (false)

#define SGPLAN_STATUS_CONCAT_INNER(a, b) a##b
#define SGPLAN_STATUS_CONCAT(a, b) SGPLAN_STATUS_CONCAT_INNER(a, b)
#define SGPLAN_ASSIGN_OR_RETURN(lhs, rexpr) \
  SGPLAN_ASSIGN_OR_RETURN_IMPL(SGPLAN_STATUS_CONCAT(sgplan_status_or_, __LINE__), lhs, rexpr)
#define SGPLAN_ASSIGN_OR_RETURN_IMPL(tmp, lhs, rexpr) \
  auto tmp = (rexpr);                                 \
  if (!tmp.ok()) return std::move(tmp).status();      \
  lhs = *std::move(tmp)

#endif  // SGPLAN_CORE_COMMON_STATUS_MACROS_H_
