#include "server/grpc_status.h"

#include <string>

#include "core/common/text_excerpt.h"

namespace sgplan::server {

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  // absl::StatusCode and grpc::StatusCode are both the canonical google.rpc.Code numbering (0..16).
  return grpc::Status(static_cast<grpc::StatusCode>(static_cast<int>(status.code())),
                      Excerpt(status.message(), kMaxStatusMessageChars));
}

}  // namespace sgplan::server
