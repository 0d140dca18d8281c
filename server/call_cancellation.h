// Carries a gRPC call's cancellation and deadline into LLM work: while alive, a watcher raises the
// CancellationToken the HTTP transfers poll as soon as the client cancels or the call's deadline passes,
// so a blocked POST or a backoff wait ends within a poll interval instead of running on for nobody.
#ifndef SGPLAN_SERVER_CALL_CANCELLATION_H_
#define SGPLAN_SERVER_CALL_CANCELLATION_H_

#include <thread>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "llm_client/cancellation.h"

namespace sgplan::server {

class CallCancellation {
 public:
  explicit CallCancellation(grpc::CallbackServerContext* context);
  ~CallCancellation();
  CallCancellation(const CallCancellation&) = delete;
  CallCancellation& operator=(const CallCancellation&) = delete;

  const llm::CancellationToken* token() const { return &token_; }
  // A CANCELLED result caused by the deadline becomes DEADLINE_EXCEEDED (what the client sees anyway).
  absl::Status Explain(const absl::Status& status) const;

 private:
  grpc::CallbackServerContext* const context_;
  const absl::Time deadline_;
  llm::CancellationToken token_;
  absl::Notification done_;
  std::thread watcher_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_CALL_CANCELLATION_H_
