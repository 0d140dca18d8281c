// llm_client: caller-side cancellation of LLM work. The caller keeps the token and calls Cancel(); transfers
// in flight abort within one poll interval and backoff waits wake at once.
#ifndef SGPLAN_LLM_CLIENT_CANCELLATION_H_
#define SGPLAN_LLM_CLIENT_CANCELLATION_H_

#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

namespace sgplan::llm {

class CancellationToken {
 public:
  void Cancel() {
    absl::MutexLock lock(&mutex_);
    cancelled_ = true;
  }
  bool IsCancelled() const {
    absl::MutexLock lock(&mutex_);
    return cancelled_;
  }
  // Sleeps for `duration` unless cancelled first; returns true when cancelled.
  bool WaitForCancellation(absl::Duration duration) const {
    absl::MutexLock lock(&mutex_);
    auto cancelled = [this]() ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return cancelled_; };
    mutex_.AwaitWithTimeout(absl::Condition(&cancelled), duration);
    return cancelled_;
  }

 private:
  mutable absl::Mutex mutex_;
  bool cancelled_ ABSL_GUARDED_BY(mutex_) = false;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_CANCELLATION_H_
