#include "server/log.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <deque>
#include <thread>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "core/common/text_excerpt.h"

namespace sgplan::server {
namespace {

std::atomic<int> min_level{static_cast<int>(LogLevel::kInfo)};

absl::string_view LevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "debug";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kError:
      return "error";
  }
  return "info";
}

std::string QuoteIfNeeded(absl::string_view value) {
  if (!value.empty() && value.find_first_of(" \t\"=\n") == absl::string_view::npos) return std::string(value);
  return absl::StrCat("\"", absl::StrReplaceAll(value, {{"\\", "\\\\"}, {"\"", "\\\""}, {"\n", "\\n"}}), "\"");
}

std::string FormatLine(LogLevel level, absl::string_view message, absl::Span<const LogField> fields) {
  std::string line = absl::StrCat("ts=", absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", absl::Now(), absl::UTCTimeZone()),
                                  " level=", LevelName(level), " msg=", QuoteIfNeeded(message));
  for (const auto& [key, value] : fields) {
    absl::StrAppend(&line, " ", key, "=", QuoteIfNeeded(Excerpt(value, kMaxLogValueChars)));
  }
  line.push_back('\n');
  return line;
}

// Writes all of `text` to `fd`; gives up only on an error other than EINTR (e.g. stderr closed).
void WriteAll(int fd, absl::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    text.remove_prefix(static_cast<size_t>(n));
  }
}

// The bounded queue and its writer thread. Created on first use and never destroyed: the writer may be
// blocked in write() on a full pipe when the process exits, so nothing it uses may be torn down under it.
class LogQueue {
 public:
  LogQueue() {
    // The writer may start before RunServer blocks SIGINT/SIGTERM/SIGHUP for every thread (the queue is made
    // at the first Log call or setting): it must never be the thread a signal is delivered to, or the
    // signal's default action would end the process instead of the server's sigwait handling it.
    sigset_t all, previous;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &previous);
    std::thread([this] { WriterLoop(); }).detach();
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  }

  void Push(std::string line) {
    absl::MutexLock lock(&mutex_);
    if (lines_.size() >= capacity_) {
      dropped_unreported_++;
      dropped_total_.fetch_add(1);
      return;
    }
    lines_.push_back(std::move(line));
  }

  void SetCapacity(size_t lines) {
    absl::MutexLock lock(&mutex_);
    capacity_ = lines;
  }

  uint64_t dropped() const { return dropped_total_.load(); }

  bool Flush(absl::Duration timeout) {
    absl::MutexLock lock(&mutex_);
    auto idle = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
      return lines_.empty() && dropped_unreported_ == 0 && !writing_;
    };
    return mutex_.AwaitWithTimeout(absl::Condition(&idle), timeout);
  }

 private:
  void WriterLoop() {
    while (true) {
      std::deque<std::string> batch;
      uint64_t dropped = 0;
      {
        absl::MutexLock lock(&mutex_);
        auto has_work = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
          return !lines_.empty() || dropped_unreported_ > 0;
        };
        mutex_.Await(absl::Condition(&has_work));
        batch.swap(lines_);
        dropped = dropped_unreported_;
        dropped_unreported_ = 0;
        writing_ = true;
      }
      std::string text;
      for (const std::string& line : batch) text += line;
      // The drops happened while this batch filled the queue, so the report comes after it.
      if (dropped > 0) {
        text += FormatLine(LogLevel::kWarning, "log lines dropped",
                           {{"dropped", absl::StrCat(dropped)},
                            {"dropped_total", absl::StrCat(dropped_total_.load())},
                            {"reason", "the log output was not drained; the queue was full"}});
      }
      WriteAll(STDERR_FILENO, text);
      absl::MutexLock lock(&mutex_);
      writing_ = false;
    }
  }

  absl::Mutex mutex_;
  std::deque<std::string> lines_ ABSL_GUARDED_BY(mutex_);
  size_t capacity_ ABSL_GUARDED_BY(mutex_) = kDefaultLogQueueLines;
  uint64_t dropped_unreported_ ABSL_GUARDED_BY(mutex_) = 0;
  bool writing_ ABSL_GUARDED_BY(mutex_) = false;
  std::atomic<uint64_t> dropped_total_{0};
};

LogQueue& Queue() {
  static LogQueue* const queue = new LogQueue();
  return *queue;
}

}  // namespace

absl::StatusOr<LogLevel> ParseLogLevel(absl::string_view text) {
  const std::string lower = absl::AsciiStrToLower(text);
  if (lower == "debug") return LogLevel::kDebug;
  if (lower == "info") return LogLevel::kInfo;
  if (lower == "warning" || lower == "warn") return LogLevel::kWarning;
  if (lower == "error") return LogLevel::kError;
  return absl::InvalidArgumentError(absl::StrCat("log level '", text, "' is not one of debug, info, warning, error"));
}

void SetMinLogLevel(LogLevel level) { min_level.store(static_cast<int>(level)); }

void SetLogQueueLines(size_t lines) { Queue().SetCapacity(lines); }

void Log(LogLevel level, absl::string_view message, absl::Span<const LogField> fields) {
  if (static_cast<int>(level) < min_level.load()) return;
  Queue().Push(FormatLine(level, message, fields));
}

uint64_t LogLinesDropped() { return Queue().dropped(); }

bool FlushLog(absl::Duration timeout) { return Queue().Flush(timeout); }

}  // namespace sgplan::server
