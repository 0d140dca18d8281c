// Server-streaming plumbing for Plan: a write reactor fed from a planner thread. Updates are queued and
// written one at a time; while a write is in flight, a newer IMPROVED update replaces an older unsent one
// (a client wants the best path now, not every intermediate), so a fast planner is never slowed by the
// network. Client cancellation and deadlines raise the cancel flag the planner polls.
#ifndef SGPLAN_SERVER_PLAN_STREAM_H_
#define SGPLAN_SERVER_PLAN_STREAM_H_

#include <atomic>
#include <deque>
#include <functional>
#include <memory>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// What the planner thread sees of its call.
class PlanSink {
 public:
  virtual ~PlanSink() = default;
  virtual void Send(sgplan::v1::PlanUpdate update) = 0;
  virtual const std::atomic<bool>& cancelled() const = 0;
  // When cancelled() first turned true (client cancel, deadline, broken stream or shutdown); InfinitePast
  // while it has not.
  virtual absl::Time cancelled_at() const = 0;
};

// Runs on its own thread; returns the call's final status (OK after a final update, or an error).
using PlanBody = std::function<absl::Status(PlanSink& sink)>;

class PlanStreamReactor final : public grpc::ServerWriteReactor<sgplan::v1::PlanUpdate> {
 public:
  // Starts `body` on a new thread at once. `extra_cancel` (may be null) is also polled, e.g. server shutdown.
  PlanStreamReactor(PlanBody body, const std::atomic<bool>* extra_cancel);

  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;

 private:
  class Sink;
  void StartNextWriteLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  absl::Mutex mutex_;
  std::deque<sgplan::v1::PlanUpdate> pending_ ABSL_GUARDED_BY(mutex_);
  bool writing_ ABSL_GUARDED_BY(mutex_) = false;
  bool body_done_ ABSL_GUARDED_BY(mutex_) = false;
  bool finished_ ABSL_GUARDED_BY(mutex_) = false;
  absl::Status final_status_ ABSL_GUARDED_BY(mutex_);
  std::atomic<bool> cancelled_{false};
  const std::atomic<bool>* extra_cancel_;
  std::unique_ptr<Sink> sink_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLAN_STREAM_H_
