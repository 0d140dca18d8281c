// Structured, levelled logging to stderr for the server process: one line per event,
// `ts=... level=... msg="..." key=value ...`, so logs can be grepped and parsed.
// Lines are queued and written by one background thread, so a caller never waits for stderr: a pipe that
// nobody drains would otherwise block every call that logs. When the queue is full a line is dropped and
// counted; the next line written after the drops reports how many (`msg="log lines dropped"`).
#ifndef SGPLAN_SERVER_LOG_H_
#define SGPLAN_SERVER_LOG_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "absl/types/span.h"

namespace sgplan::server {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

absl::StatusOr<LogLevel> ParseLogLevel(absl::string_view text);

// Sets the minimum level that is printed; process-wide (the server has exactly one stderr).
void SetMinLogLevel(LogLevel level);

// Lines the queue holds before new ones are dropped (default kDefaultLogQueueLines); process-wide.
inline constexpr size_t kDefaultLogQueueLines = 10000;
void SetLogQueueLines(size_t lines);

using LogField = std::pair<absl::string_view, std::string>;

// Queues one line if `level` passes the minimum. Values with spaces or quotes are quoted; a value longer than
// kMaxLogValueChars is cut (Excerpt), so no field makes a line unbounded. Never blocks on the output.
inline constexpr size_t kMaxLogValueChars = 4096;
void Log(LogLevel level, absl::string_view message, absl::Span<const LogField> fields = {});

// Lines dropped so far because the queue was full.
uint64_t LogLinesDropped();

// Waits up to `timeout` for every queued line to be written (at shutdown); false if some are still queued.
bool FlushLog(absl::Duration timeout);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_LOG_H_
