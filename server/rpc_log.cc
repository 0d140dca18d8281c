#include "server/rpc_log.h"

#include <vector>

#include "absl/strings/str_cat.h"

namespace sgplan::server {

void LogRpc(LogLevel level, const RpcCall& call, const absl::Status& status, absl::Span<const LogField> fields) {
  std::vector<LogField> line = {
      {"method", call.method}, {"request_id", absl::StrCat(call.request_id)}, {"peer", call.peer}};
  line.insert(line.end(), fields.begin(), fields.end());
  line.insert(line.end(), {{"code", absl::StatusCodeToString(status.code())},
                           {"ms", absl::StrCat(absl::ToDoubleMilliseconds(absl::Now() - call.start))},
                           {"error", std::string(status.message())}});
  Log(level, "rpc", line);
}

}  // namespace sgplan::server
