#include "server/admission.h"

#include "absl/strings/str_cat.h"

namespace sgplan::server {

Admission::Slot& Admission::Slot::operator=(Slot&& other) noexcept {
  if (this != &other) {
    if (owner_ != nullptr) owner_->Release();
    owner_ = other.owner_;
    other.owner_ = nullptr;
  }
  return *this;
}

Admission::Slot::~Slot() {
  if (owner_ != nullptr) owner_->Release();
}

absl::StatusOr<Admission::Slot> Admission::Acquire(const std::function<bool()>& cancelled) {
  absl::MutexLock lock(&mutex_);
  if (running_ < max_running_) {
    ++running_;
    return Slot(this);
  }
  if (queued_ >= max_queued_) {
    return absl::ResourceExhaustedError(absl::StrCat("server busy: ", running_, " plans running and ", queued_,
                                                     " queued (limits --max-plans ", max_running_,
                                                     ", --max-queued-plans ", max_queued_, "); retry later"));
  }
  ++queued_;
  const auto slot_free = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return running_ < max_running_; };
  while (!slot_free()) {
    mutex_.AwaitWithTimeout(absl::Condition(&slot_free), absl::Milliseconds(5));
    if (!slot_free() && cancelled && cancelled()) {
      --queued_;
      return absl::CancelledError("the call was cancelled while waiting for a plan slot");
    }
  }
  --queued_;
  ++running_;
  return Slot(this);
}

size_t Admission::running() const {
  absl::MutexLock lock(&mutex_);
  return running_;
}

size_t Admission::queued() const {
  absl::MutexLock lock(&mutex_);
  return queued_;
}

void Admission::Release() {
  absl::MutexLock lock(&mutex_);
  --running_;
}

}  // namespace sgplan::server
