// Per-client cap on concurrent Plan calls (running + queued), so one client cannot take every plan slot and
// the whole queue: a call over its client's quota is refused at once with RESOURCE_EXHAUSTED naming
// --max-plans-per-client. A client is its bearer token's digest when authentication is on, else the peer's
// IP address without port (ClientKeyOf). Thread-safe; shared by all Plan calls.
#ifndef SGPLAN_SERVER_CLIENT_QUOTA_H_
#define SGPLAN_SERVER_CLIENT_QUOTA_H_

#include <cstdint>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"

namespace sgplan::server {

// "token:<hex>" when `authenticated_id` is set, else "ip:<address>" from a gRPC peer string such as
// "ipv4:10.0.0.1:5000" or "ipv6:[::1]:5000" (the port is dropped: one client may open many connections).
std::string ClientKeyOf(absl::string_view authenticated_id, absl::string_view peer);

class ClientQuota {
 public:
  // Holds one of a client's plans; gives it back on destruction.
  class Ticket {
   public:
    Ticket() = default;
    Ticket(ClientQuota* owner, std::string key) : owner_(owner), key_(std::move(key)) {}
    Ticket(Ticket&& other) noexcept : owner_(other.owner_), key_(std::move(other.key_)) { other.owner_ = nullptr; }
    Ticket& operator=(Ticket&&) = delete;
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    ~Ticket();

   private:
    ClientQuota* owner_ = nullptr;
    std::string key_;
  };

  // `max_per_client` 0 = unlimited.
  explicit ClientQuota(uint32_t max_per_client) : max_per_client_(max_per_client) {}

  // RESOURCE_EXHAUSTED naming the flag when `key` already holds max_per_client plans.
  absl::StatusOr<Ticket> Acquire(const std::string& key);
  uint32_t held(const std::string& key) const;

 private:
  void Release(const std::string& key);

  const uint32_t max_per_client_;
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<std::string, uint32_t> held_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_CLIENT_QUOTA_H_
