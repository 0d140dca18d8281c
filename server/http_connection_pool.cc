#include "server/http_connection_pool.h"

#include <utility>

namespace sgplan::server {
namespace {
thread_local bool serving_overflow = false;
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

}  // namespace sgplan::server
