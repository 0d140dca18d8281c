// Maps absl::Status to grpc::Status one to one: the canonical codes share numbering, and the
// message (which names the offending field) is passed through unchanged.
#ifndef SGPLAN_SERVER_GRPC_STATUS_H_
#define SGPLAN_SERVER_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace sgplan::server {

grpc::Status ToGrpcStatus(const absl::Status& status);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_GRPC_STATUS_H_
