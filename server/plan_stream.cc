#include "server/plan_stream.h"

#include <thread>

#include "server/grpc_status.h"

namespace sgplan::server {

class PlanStreamReactor::Sink final : public PlanSink {
 public:
  explicit Sink(PlanStreamReactor* reactor) : reactor_(reactor) {}
  void Send(sgplan::v1::PlanUpdate update) override {
    absl::MutexLock lock(&reactor_->mutex_);
    if (reactor_->finished_) return;
    auto& pending = reactor_->pending_;
    // The front is being written when writing_; anything behind it may be replaced.
    const size_t first_replaceable = reactor_->writing_ ? 1 : 0;
    if (update.status() == sgplan::v1::IMPROVED && pending.size() > first_replaceable &&
        pending.back().status() == sgplan::v1::IMPROVED) {
      pending.back() = std::move(update);
    } else {
      pending.push_back(std::move(update));
    }
    reactor_->StartNextWriteLocked();
  }
  const std::atomic<bool>& cancelled() const override { return cancelled_view_; }
  absl::Time cancelled_at() const override {
    return cancelled_view_.load() ? absl::FromUnixNanos(cancelled_at_ns_.load()) : absl::InfinitePast();
  }
  // Folds the call's and the server's flags into the one the planner polls; any thread may call it.
  void Poll() {
    if (cancelled_view_.load()) return;
    if (reactor_->cancelled_.load() || (reactor_->extra_cancel_ != nullptr && reactor_->extra_cancel_->load())) {
      Raise();
    }
  }

 private:
  void Raise() {
    if (claimed_.exchange(true)) return;  // the first caller stamps the moment, before the planner can see it
    cancelled_at_ns_.store(absl::ToUnixNanos(absl::Now()));
    cancelled_view_.store(true);
  }

  std::atomic<bool> cancelled_view_{false};
  std::atomic<bool> claimed_{false};
  std::atomic<int64_t> cancelled_at_ns_{0};
  PlanStreamReactor* reactor_;
};

PlanStreamReactor::PlanStreamReactor(PlanBody body, const std::atomic<bool>* extra_cancel)
    : extra_cancel_(extra_cancel), sink_(std::make_unique<Sink>(this)) {
  // Constructed under mutex_, which OnCancel and OnWriteDone take first: gRPC hands the new reactor to the thread
  // that calls them inside the uninstrumented libgrpc, so without this edge ThreadSanitizer sees their stores race
  // with the construction (it did, under load, on a reactor allocated where a finished one had been).
  absl::MutexLock lock(&mutex_);
  // The planner polls sink_->cancelled(). The call's cancellation raises it at once (OnCancel, a failed write);
  // a watcher also folds in the server's shutdown flag.
  std::thread([this, body = std::move(body)] {
    std::atomic<bool> body_running{true};
    std::thread watcher([this, &body_running] {
      while (body_running.load()) {
        sink_->Poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    });
    absl::Status status = body(*sink_);
    body_running.store(false);
    watcher.join();
    absl::MutexLock lock(&mutex_);
    body_done_ = true;
    final_status_ = std::move(status);
    StartNextWriteLocked();
  }).detach();
}

void PlanStreamReactor::StartNextWriteLocked() {
  if (writing_ || finished_) return;
  if (!pending_.empty() && !cancelled_.load()) {
    writing_ = true;
    StartWrite(&pending_.front());
    return;
  }
  if (body_done_) {
    finished_ = true;
    Finish(ToGrpcStatus(final_status_));
  }
}

void PlanStreamReactor::OnWriteDone(bool ok) {
  absl::MutexLock lock(&mutex_);
  writing_ = false;
  pending_.pop_front();
  if (!ok) {  // the stream is broken: stop planning
    cancelled_.store(true);
    sink_->Poll();
  }
  StartNextWriteLocked();
}

void PlanStreamReactor::OnCancel() {
  // A client cancel or the call's deadline: the planner sees it now, not at the watcher's next poll.
  // Under mutex_ so that OnDone's lock orders this store before the delete for ThreadSanitizer too: gRPC runs
  // OnDone only after OnCancel returned, but that ordering lives inside the uninstrumented libgrpc++.
  absl::MutexLock lock(&mutex_);
  cancelled_.store(true);
  sink_->Poll();
}

void PlanStreamReactor::OnDone() {
  // Finish() may have been called under mutex_ by another thread, and OnCancel stores under it; wait for both
  // to let go before deleting.
  { absl::MutexLock lock(&mutex_); }
  delete this;
}

}  // namespace sgplan::server
