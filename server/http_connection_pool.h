// HttpConnectionPool: the HTTP door's connection workers, an httplib::TaskQueue over a WorkerPool. At most
// `workers` connections are served at once and `waiting` more wait for a worker; a connection beyond those is
// served at once on the accepting thread with ServingOverflow() true, and the door answers it 503 instead of
// routing it — rather than queueing without bound. With each connection's read and write timeouts, one slow
// client holds one worker for at most those, never the others.
#ifndef SGPLAN_SERVER_HTTP_CONNECTION_POOL_H_
#define SGPLAN_SERVER_HTTP_CONNECTION_POOL_H_

#include <httplib.h>

#include <cstddef>
#include <functional>
#include <memory>

#include "server/worker_pool.h"

namespace sgplan::server {

class HttpConnectionPool final : public httplib::TaskQueue {
 public:
  HttpConnectionPool(size_t workers, size_t waiting);

  void enqueue(std::function<void()> connection) override;
  // Serves what waits, then joins the workers.
  void shutdown() override { pool_.reset(); }

  // True on the thread serving a connection the pool had no room for.
  static bool ServingOverflow();

 private:
  std::unique_ptr<WorkerPool> pool_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_HTTP_CONNECTION_POOL_H_
