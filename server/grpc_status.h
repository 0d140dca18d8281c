// Maps absl::Status to grpc::Status one to one: the canonical codes share numbering, and the
// message (which names the offending field) is passed through, cut to kMaxStatusMessageChars: a message that
// quotes untrusted text at length would otherwise be as large as that text (and over clients' message limits).
#ifndef SGPLAN_SERVER_GRPC_STATUS_H_
#define SGPLAN_SERVER_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include <cstddef>

#include "absl/status/status.h"

namespace sgplan::server {

inline constexpr size_t kMaxStatusMessageChars = 4096;

grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_GRPC_STATUS_H_
