// Stopping long work early: a cancellation flag owned by the caller and an optional deadline, polled by every
// loop of core that can run long on client input (the distance fields and h_LTL on every thread, DFA
// construction, scene and guide imports) every kPollEvery steps. Once it has fired it stays fired, so every
// thread stops for the same reason and the caller can tell which one it was.
#ifndef SGPLAN_CORE_COMMON_INTERRUPT_H_
#define SGPLAN_CORE_COMMON_INTERRUPT_H_

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "absl/status/status.h"

namespace sgplan::common {

class Interrupt {
 public:
  // Polling period in queue pops: a few hundred microseconds of Dijkstra work.
  static constexpr uint32_t kPollEvery = 4096;

  Interrupt() = default;
  // `cancel` may be null; `time_limit_s` <= 0 means no limit (it counts from now); `deadline` (max = none)
  // stops it too, whichever comes first.
  Interrupt(const std::atomic<bool>* cancel, double time_limit_s,
            std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max())
      : cancel_(cancel), deadline_(deadline) {
    if (time_limit_s > 0.0 && time_limit_s < 1e9) {  // centuries are no limit (and would overflow)
      deadline_ = std::min(
          deadline_, std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                            std::chrono::duration<double>(time_limit_s)));
    }
    has_deadline_ = deadline_ != std::chrono::steady_clock::time_point::max();
  }
  Interrupt(const Interrupt&) = delete;
  Interrupt& operator=(const Interrupt&) = delete;

  bool enabled() const { return cancel_ != nullptr || has_deadline_; }

  // True once cancelled or past the deadline. The deadline is read first: a poll that finds both (a client's
  // deadline usually cancels its call too) stops for the deadline, so a search reports TIME_LIMIT.
  bool Stopped() const {
    if (reason_.load(std::memory_order_relaxed) != kRunning) return true;
    if (has_deadline_ && std::chrono::steady_clock::now() >= deadline_) {
      Fire(kDeadline);
      return true;
    }
    if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) {
      Fire(kCancelled);
      return true;
    }
    return false;
  }

  // After Stopped() returned true: whether the deadline (else the cancellation) stopped it.
  bool StoppedByDeadline() const { return reason_.load(std::memory_order_relaxed) == kDeadline; }

  // For loops: polls every kPollEvery calls (`counter` is the caller's, one per thread).
  bool Poll(uint32_t& counter) const {
    if (++counter < kPollEvery) return false;
    counter = 0;
    return Stopped();
  }

  // CancelledError or DeadlineExceededError with "<what> cancelled|ran out of its time limit after <done>";
  // OK when it has not fired.
  absl::Status ToStatus(const std::string& done, const std::string& what = "mission precomputation") const {
    switch (reason_.load(std::memory_order_relaxed)) {
      case kCancelled:
        return absl::CancelledError(what + " cancelled after " + done);
      case kDeadline:
        return absl::DeadlineExceededError(what + " ran out of its time limit after " + done);
      default:
        return absl::OkStatus();
    }
  }

 private:
  enum Reason : uint8_t { kRunning = 0, kCancelled = 1, kDeadline = 2 };
  void Fire(Reason r) const {
    uint8_t expected = kRunning;
    reason_.compare_exchange_strong(expected, r, std::memory_order_relaxed);
  }

  const std::atomic<bool>* cancel_ = nullptr;
  bool has_deadline_ = false;
  std::chrono::steady_clock::time_point deadline_;
  mutable std::atomic<uint8_t> reason_{kRunning};
};

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_INTERRUPT_H_
