// Admission control for expensive calls (plans): at most `max_running` run at once and at most
// `max_queued` wait for a slot; beyond that a call is refused at once with RESOURCE_EXHAUSTED.
// Shared by all calls of the service; thread-safe.
#ifndef SGPLAN_SERVER_ADMISSION_H_
#define SGPLAN_SERVER_ADMISSION_H_

#include <atomic>
#include <cstddef>
#include <functional>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

namespace sgplan::server {

class Admission {
 public:
  // A held running slot; releases it on destruction.
  class Slot {
   public:
    Slot() = default;
    explicit Slot(Admission* owner) : owner_(owner) {}
    Slot(Slot&& other) noexcept : owner_(other.owner_) { other.owner_ = nullptr; }
    Slot& operator=(Slot&& other) noexcept;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot();

   private:
    Admission* owner_ = nullptr;
  };

  Admission(size_t max_running, size_t max_queued) : max_running_(max_running), max_queued_(max_queued) {}

  // Takes a slot, waiting in the queue if all are busy. Returns RESOURCE_EXHAUSTED when the queue
  // is full, CANCELLED when `cancelled()` turns true while waiting (polled every few ms).
  absl::StatusOr<Slot> Acquire(const std::function<bool()>& cancelled);

  size_t running() const;
  size_t queued() const;
  size_t max_running() const { return max_running_; }
  size_t max_queued() const { return max_queued_; }

 private:
  void Release();

  const size_t max_running_;
  const size_t max_queued_;
  mutable absl::Mutex mutex_;
  size_t running_ ABSL_GUARDED_BY(mutex_) = 0;
  size_t queued_ ABSL_GUARDED_BY(mutex_) = 0;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_ADMISSION_H_
