#include "server/http_connection_pool.h"

#include <dirent.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>

#include <openssl/ssl.h>

#include <cstdlib>
#include <string>
#include <utility>

namespace sgplan::server {
namespace {
thread_local bool serving_overflow = false;

struct Endpoint {
  std::string host;  // getnameinfo's numeric spelling, as httplib gives Request::remote_addr
  int port = -1;
};

using AddressOf = int (*)(int, sockaddr*, socklen_t*);

// getsockname / getpeername of `fd` as host and port; nullopt when `fd` is not an IP socket.
std::optional<Endpoint> EndpointOf(int fd, AddressOf address_of) {
  sockaddr_storage address{};
  socklen_t size = sizeof(address);
  if (address_of(fd, reinterpret_cast<sockaddr*>(&address), &size) != 0) return std::nullopt;
  if (address.ss_family != AF_INET && address.ss_family != AF_INET6) return std::nullopt;
  char host[NI_MAXHOST];
  char port[NI_MAXSERV];
  if (getnameinfo(reinterpret_cast<sockaddr*>(&address), size, host, sizeof(host), port, sizeof(port),
                  NI_NUMERICHOST | NI_NUMERICSERV) != 0) {
    return std::nullopt;
  }
  return Endpoint{host, std::atoi(port)};
}

}  // namespace

HttpConnectionPool::HttpConnectionPool(size_t workers, size_t waiting)
    : pool_(std::make_unique<WorkerPool>(static_cast<int>(workers), waiting)) {}

bool HttpConnectionPool::ServingOverflow() { return serving_overflow; }

void HttpConnectionPool::enqueue(std::function<void()> connection) {
  // Shared, so that a refused submission leaves it here to be answered.
  auto job = std::make_shared<std::function<void()>>(std::move(connection));
  if (pool_ != nullptr && pool_->TrySubmit([job] { (*job)(); })) return;
  serving_overflow = true;
  (*job)();
  serving_overflow = false;
}

int FindConnectedSocket(const std::string& remote_addr, int remote_port, int local_port) {
  DIR* descriptors = opendir("/proc/self/fd");
  if (descriptors == nullptr) return -1;
  int found = -1;
  while (const dirent* entry = readdir(descriptors)) {
    char* end = nullptr;
    const long fd = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0' || fd == dirfd(descriptors)) continue;
    const std::optional<Endpoint> local = EndpointOf(static_cast<int>(fd), &getsockname);
    if (!local.has_value() || (local_port >= 0 && local->port != local_port)) continue;
    const std::optional<Endpoint> peer = EndpointOf(static_cast<int>(fd), &getpeername);
    if (peer.has_value() && peer->port == remote_port && peer->host == remote_addr) {
      found = static_cast<int>(fd);
      break;
    }
  }
  closedir(descriptors);
  return found;
}

bool PeerHungUp(int fd) {
  pollfd watched{fd, POLLRDHUP, 0};
  return poll(&watched, 1, 0) == 1 && (watched.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0;
}

bool HttpClientWatch::Gone() {
  if (!socket_.has_value()) {
    socket_ = request_.ssl != nullptr
                  ? SSL_get_fd(request_.ssl)
                  : FindConnectedSocket(request_.remote_addr, request_.remote_port, request_.local_port);
  }
  return *socket_ >= 0 && PeerHungUp(*socket_);
}

}  // namespace sgplan::server
