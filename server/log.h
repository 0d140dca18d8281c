// Structured, levelled logging to stderr for the server process: one line per event,
// `ts=... level=... msg="..." key=value ...`, so logs can be grepped and parsed.
#ifndef SGPLAN_SERVER_LOG_H_
#define SGPLAN_SERVER_LOG_H_

#include <initializer_list>
#include <string>
#include <utility>
#include "absl/strings/string_view.h"

#include "absl/status/statusor.h"

namespace sgplan::server {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

absl::StatusOr<LogLevel> ParseLogLevel(absl::string_view text);

// Sets the minimum level that is printed; process-wide (the server has exactly one stderr).
void SetMinLogLevel(LogLevel level);

using LogField = std::pair<absl::string_view, std::string>;

// Writes one line if `level` passes the minimum. Values with spaces or quotes are quoted.
void Log(LogLevel level, absl::string_view message, std::initializer_list<LogField> fields = {});

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_LOG_H_
