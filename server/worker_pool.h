// A fixed set of threads for the service's blocking work (scene imports, compiles, renders, LLM calls),
// so gRPC's callback threads never block. A bounded queue: beyond it, work is refused, not piled up.
#ifndef SGPLAN_SERVER_WORKER_POOL_H_
#define SGPLAN_SERVER_WORKER_POOL_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"

namespace sgplan::server {

class WorkerPool {
 public:
  WorkerPool(int threads, size_t max_queued);
  ~WorkerPool();  // finishes queued work, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // False when the queue is full (the caller answers RESOURCE_EXHAUSTED).
  bool TrySubmit(std::function<void()> work);

 private:
  void Loop();

  const size_t max_queued_;
  absl::Mutex mutex_;
  std::deque<std::function<void()>> queue_ ABSL_GUARDED_BY(mutex_);
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_WORKER_POOL_H_
