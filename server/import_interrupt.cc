#include "server/import_interrupt.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "server/log.h"

namespace sgplan::server {
namespace {

// How soon a client's cancel reaches the import; the deadline is checked exactly by the interrupt itself.
constexpr absl::Duration kCancelPoll = absl::Milliseconds(5);
// A cancel seen this close to the deadline is the deadline's (the two clocks differ by a little).
constexpr std::chrono::milliseconds kCancelGrace{20};

// gRPC's deadline (system clock; far future = none) on the steady clock the interrupt uses.
std::chrono::steady_clock::time_point SteadyDeadline(std::chrono::system_clock::time_point deadline) {
  const auto now = std::chrono::system_clock::now();
  if (deadline >= now + std::chrono::hours(24 * 365)) return std::chrono::steady_clock::time_point::max();
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(deadline - now);
}

}  // namespace

ImportInterrupt::ImportInterrupt(grpc::CallbackServerContext* context)
    : context_(context),
      start_(absl::Now()),
      deadline_(SteadyDeadline(context->deadline())),
      interrupt_(&cancelled_, 0.0, deadline_) {
  watcher_ = std::thread([this] {
    while (!done_.WaitForNotificationWithTimeout(kCancelPoll)) {
      if (!context_->IsCancelled()) continue;
      // gRPC also cancels a call at its deadline; that one the interrupt reports as the deadline itself.
      if (std::chrono::steady_clock::now() + kCancelGrace < deadline_) cancelled_.store(true);
      return;
    }
  });
}

ImportInterrupt::~ImportInterrupt() {
  done_.Notify();
  watcher_.join();
}

void ImportInterrupt::LogIfStopped(const char* method, const absl::Status& status) const {
  if (!interrupt_.Stopped() || (!absl::IsCancelled(status) && !absl::IsDeadlineExceeded(status))) return;
  Log(LogLevel::kWarning, "import_stopped",
      {{"method", method},
       {"reason", absl::IsCancelled(status) ? "the client cancelled the call" : "the call's deadline passed"},
       {"ms", absl::StrCat(absl::ToDoubleMilliseconds(absl::Now() - start_))},
       {"status", std::string(status.message())}});
}

}  // namespace sgplan::server
