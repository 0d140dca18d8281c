// The one log record every call writes when it ends (msg="rpc"): which call (method, request id, peer), the
// call's own fields (client, scene, outcome, what stopped it...), then its gRPC code, its time and its error.
// Operators grep these lines, so every method writes the same keys in the same order.
#ifndef SGPLAN_SERVER_RPC_LOG_H_
#define SGPLAN_SERVER_RPC_LOG_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "server/log.h"

namespace sgplan::server {

// Which call a record is about.
struct RpcCall {
  const char* method = "";
  uint64_t request_id = 0;
  std::string peer;
  absl::Time start;  // when the call arrived: the record's ms counts from here
};

// Writes `call`'s record at `level` with `fields` between the call's identity and its code.
void LogRpc(LogLevel level, const RpcCall& call, const absl::Status& status, absl::Span<const LogField> fields = {});

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_RPC_LOG_H_
