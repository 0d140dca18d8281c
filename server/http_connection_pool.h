// HttpConnectionPool: the HTTP door's connection workers, an httplib::TaskQueue over a WorkerPool. At most
// `workers` connections are served at once and `waiting` more wait for a worker; a connection beyond those is
// served at once on the accepting thread with ServingOverflow() true, and the door answers it 503 instead of
// routing it — rather than queueing without bound. With each connection's read and write timeouts, one slow
// client holds one worker for at most those, never the others.
//
// HttpClientWatch: whether the client of a request being served has hung up, so that its call can be cancelled.
#ifndef SGPLAN_SERVER_HTTP_CONNECTION_POOL_H_
#define SGPLAN_SERVER_HTTP_CONNECTION_POOL_H_

#include <httplib.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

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

// cpp-httplib 0.11 tells a handler nothing of its connection (no socket in the Request, no is_connection_closed,
// and a write to a closed peer only fails after the answer is ready). The socket is the TLS connection's, else the
// one of the process's descriptors whose two addresses are the request's: a TCP connection has one pair.
class HttpClientWatch {
 public:
  // `request` is being served on this thread and outlives the watch.
  explicit HttpClientWatch(const httplib::Request& request) : request_(request) {}

  // True once the client has closed its side of the connection or the connection broke. The socket is looked up
  // at the first ask, so that a call that ends before it costs nothing.
  bool Gone();

 private:
  const httplib::Request& request_;
  std::optional<int> socket_;  // -1: not found, never reported gone
};

// The descriptor of the connected TCP socket from `remote_addr`:`remote_port` to `local_port` (httplib's
// numeric spellings; -1: any), or -1.
int FindConnectedSocket(const std::string& remote_addr, int remote_port, int local_port);

// True when the peer of connected socket `fd` has shut down its sending side or the connection failed; a peer
// that only sent more data (a pipelined request) has not gone.
bool PeerHungUp(int fd);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_HTTP_CONNECTION_POOL_H_
