// The stop condition of an import running on the worker pool: a call's deadline, and its cancellation as seen by
// a watcher polling the call every few milliseconds, as a common::Interrupt the importers poll. Says what
// stopped the work for the log.
#ifndef SGPLAN_SERVER_IMPORT_INTERRUPT_H_
#define SGPLAN_SERVER_IMPORT_INTERRUPT_H_

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "core/common/interrupt.h"

namespace sgplan::server {

class ImportInterrupt {
 public:
  explicit ImportInterrupt(grpc::CallbackServerContext* context);
  ~ImportInterrupt();
  ImportInterrupt(const ImportInterrupt&) = delete;
  ImportInterrupt& operator=(const ImportInterrupt&) = delete;

  const common::Interrupt* interrupt() const { return &interrupt_; }
  // When `status` is the interrupt's own (CANCELLED or DEADLINE_EXCEEDED after it fired), logs which it was,
  // what `method` had done and how long it ran.
  void LogIfStopped(const char* method, const absl::Status& status) const;

 private:
  grpc::CallbackServerContext* const context_;
  const absl::Time start_;
  const std::chrono::steady_clock::time_point deadline_;
  std::atomic<bool> cancelled_{false};
  const common::Interrupt interrupt_;
  absl::Notification done_;
  std::thread watcher_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_IMPORT_INTERRUPT_H_
