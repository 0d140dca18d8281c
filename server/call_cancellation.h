// Carries a gRPC call's cancellation and deadline into the work done for it: while alive, a watcher raises
// the stop as soon as the client cancels, the call's deadline passes or the server shuts down. LLM transfers poll
// the CancellationToken (a blocked POST or a backoff wait ends within a poll interval); core work (automaton
// construction, HOA import) polls the Interrupt, which also checks the deadline itself.
#ifndef SGPLAN_SERVER_CALL_CANCELLATION_H_
#define SGPLAN_SERVER_CALL_CANCELLATION_H_

#include <atomic>
#include <chrono>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "core/common/interrupt.h"
#include "llm_client/cancellation.h"

namespace sgplan::server {

class CallCancellation {
 public:
  // `shutdown` (may be null) stops the call too when it turns true.
  explicit CallCancellation(grpc::CallbackServerContext* context, const std::atomic<bool>* shutdown = nullptr);
  ~CallCancellation();
  CallCancellation(const CallCancellation&) = delete;
  CallCancellation& operator=(const CallCancellation&) = delete;

  const llm::CancellationToken* token() const { return &token_; }
  const common::Interrupt& interrupt() const { return interrupt_; }

  enum class Cause { kNone, kDeadline, kClient, kShutdown };
  // What has stopped the call so far (kNone while it runs on).
  Cause cause() const;
  // For the log: "none" / "deadline" / "cancelled" / "shutdown".
  static const char* CauseName(Cause cause);
  // A CANCELLED or DEADLINE_EXCEEDED result of stopped work says what stopped it: DEADLINE_EXCEEDED for the
  // deadline (what the client sees anyway), CANCELLED for the client, UNAVAILABLE for the server's shutdown.
  absl::Status Explain(const absl::Status& status) const;
  // When `status` is the stop's own (CANCELLED or DEADLINE_EXCEEDED after the interrupt fired), logs
  // `import_stopped`: which `method`, what stopped it and how long it ran.
  void LogIfStopped(const char* method, const absl::Status& status) const;

 private:
  grpc::CallbackServerContext* const context_;
  const std::atomic<bool>* const shutdown_;
  const absl::Time started_ = absl::Now();
  const absl::Time deadline_;
  std::atomic<bool> cancelled_{false};  // by the client or the shutdown; the deadline is the Interrupt's own
  std::atomic<bool> by_shutdown_{false};
  common::Interrupt interrupt_;
  llm::CancellationToken token_;
  absl::Notification done_;
  std::thread watcher_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_CALL_CANCELLATION_H_
