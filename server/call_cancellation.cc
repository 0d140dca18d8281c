#include "server/call_cancellation.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "server/log.h"

namespace sgplan::server {
namespace {

// How soon a client's cancellation or the shutdown reaches the work (the deadline needs no watcher).
constexpr absl::Duration kPollInterval = absl::Milliseconds(5);
// gRPC also cancels a call at its deadline; a cancel seen this close to it is the deadline's (clocks differ a little).
constexpr absl::Duration kCancelGrace = absl::Milliseconds(20);

// The call's deadline on the steady clock the Interrupt reads (max = none).
std::chrono::steady_clock::time_point SteadyDeadline(absl::Time deadline) {
  if (deadline == absl::InfiniteFuture()) return std::chrono::steady_clock::time_point::max();
  const absl::Duration left = std::max(deadline - absl::Now(), absl::ZeroDuration());
  if (left > absl::Hours(24 * 365)) return std::chrono::steady_clock::time_point::max();
  return std::chrono::steady_clock::now() + absl::ToChronoNanoseconds(left);
}

}  // namespace

CallCancellation::CallCancellation(grpc::CallbackServerContext* context, const std::atomic<bool>* shutdown)
    : context_(context),
      shutdown_(shutdown),
      deadline_(absl::FromChrono(context->deadline())),
      interrupt_(&cancelled_, 0, SteadyDeadline(deadline_)) {
  watcher_ = std::thread([this] {
    while (!done_.WaitForNotificationWithTimeout(kPollInterval)) {
      const bool by_shutdown = shutdown_ != nullptr && shutdown_->load();
      if (by_shutdown || context_->IsCancelled() || absl::Now() >= deadline_) {
        by_shutdown_.store(by_shutdown);
        cancelled_.store(absl::Now() + kCancelGrace < deadline_);
        token_.Cancel();
        return;
      }
    }
  });
}

CallCancellation::~CallCancellation() {
  done_.Notify();
  watcher_.join();
}

CallCancellation::Cause CallCancellation::cause() const {
  if (by_shutdown_.load() || (shutdown_ != nullptr && shutdown_->load())) return Cause::kShutdown;
  if (cancelled_.load()) return Cause::kClient;  // raised by the watcher only before the deadline
  if (absl::Now() >= deadline_) return Cause::kDeadline;
  if (context_->IsCancelled()) return Cause::kClient;
  return Cause::kNone;
}

const char* CallCancellation::CauseName(Cause cause) {
  switch (cause) {
    case Cause::kDeadline:
      return "deadline";
    case Cause::kClient:
      return "cancelled";
    case Cause::kShutdown:
      return "shutdown";
    case Cause::kNone:
      break;
  }
  return "none";
}

absl::Status CallCancellation::Explain(const absl::Status& status) const {
  if (!absl::IsCancelled(status) && !absl::IsDeadlineExceeded(status)) return status;
  switch (cause()) {
    case Cause::kDeadline:
      return absl::DeadlineExceededError(absl::StrCat("the call's deadline passed (", status.message(), ")"));
    case Cause::kClient:
      return absl::CancelledError(absl::StrCat("the client cancelled the call (", status.message(), ")"));
    case Cause::kShutdown:
      return absl::UnavailableError(absl::StrCat("the server is shutting down (", status.message(), ")"));
    case Cause::kNone:
      break;
  }
  return status;
}

void CallCancellation::LogIfStopped(const char* method, const absl::Status& status) const {
  if (!interrupt_.Stopped() || (!absl::IsCancelled(status) && !absl::IsDeadlineExceeded(status))) return;
  const Cause why = cause();
  const char* reason = why == Cause::kShutdown ? "the server is shutting down"
                       : why == Cause::kClient ? "the client cancelled the call"
                                               : "the call's deadline passed";
  Log(LogLevel::kWarning, "import_stopped",
      {{"method", method},
       {"reason", reason},
       {"ms", absl::StrCat(absl::ToDoubleMilliseconds(absl::Now() - started_))},
       {"status", std::string(status.message())}});
}

}  // namespace sgplan::server
