#include "server/call_cancellation.h"

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace sgplan::server {
namespace {

constexpr absl::Duration kPollInterval = absl::Milliseconds(50);

}  // namespace

CallCancellation::CallCancellation(grpc::CallbackServerContext* context)
    : context_(context), deadline_(absl::FromChrono(context->deadline())) {
  watcher_ = std::thread([this] {
    while (!done_.WaitForNotificationWithTimeout(kPollInterval)) {
      if (context_->IsCancelled() || absl::Now() >= deadline_) {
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

absl::Status CallCancellation::Explain(const absl::Status& status) const {
  if (status.ok() || !token_.IsCancelled()) return status;
  if (absl::Now() >= deadline_) {
    return absl::DeadlineExceededError(
        absl::StrCat("the call's deadline passed while waiting for the LLM (", status.message(), ")"));
  }
  return absl::CancelledError(absl::StrCat("the client cancelled the call (", status.message(), ")"));
}

}  // namespace sgplan::server
