#include "server/client_quota.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace sgplan::server {

std::string ClientKeyOf(absl::string_view authenticated_id, absl::string_view peer) {
  if (!authenticated_id.empty()) return std::string(authenticated_id);
  absl::string_view address = peer;
  for (absl::string_view scheme : {"ipv4:", "ipv6:"}) {
    if (absl::ConsumePrefix(&address, scheme)) {
      if (const size_t colon = address.rfind(':'); colon != absl::string_view::npos) address = address.substr(0, colon);
      if (address.size() >= 2 && address.front() == '[' && address.back() == ']') {
        address = address.substr(1, address.size() - 2);
      }
      return absl::StrCat("ip:", address);
    }
  }
  return absl::StrCat("peer:", peer);  // unix sockets and the like: the whole peer string
}

ClientQuota::Ticket::~Ticket() {
  if (owner_ != nullptr) owner_->Release(key_);
}

absl::StatusOr<ClientQuota::Ticket> ClientQuota::Acquire(const std::string& key) {
  absl::MutexLock lock(&mutex_);
  uint32_t& held = held_[key];
  if (max_per_client_ != 0 && held >= max_per_client_) {
    if (held == 0) held_.erase(key);
    return absl::ResourceExhaustedError(absl::StrCat("this client already has ", max_per_client_,
                                                     " plans running or queued, its limit (--max-plans-per-client ",
                                                     max_per_client_, "); wait for one to end"));
  }
  ++held;
  return Ticket(this, key);
}

uint32_t ClientQuota::held(const std::string& key) const {
  absl::MutexLock lock(&mutex_);
  auto it = held_.find(key);
  return it == held_.end() ? 0 : it->second;
}

void ClientQuota::Release(const std::string& key) {
  absl::MutexLock lock(&mutex_);
  auto it = held_.find(key);
  if (it == held_.end()) return;
  if (--it->second == 0) held_.erase(it);
}

}  // namespace sgplan::server
