#include "server/waypoint_json_cache.h"

#include <utility>

namespace sgplan::server {

bool WaypointJsonCache::Find(const std::string& key, std::string* json) const {
  absl::MutexLock lock(&mutex_);
  auto it = texts_.find(key);
  if (it == texts_.end()) return false;
  *json = it->second;
  return true;
}

void WaypointJsonCache::Insert(std::string key, std::string json) {
  absl::MutexLock lock(&mutex_);
  if (texts_.size() >= max_entries_) texts_.clear();
  texts_.insert_or_assign(std::move(key), std::move(json));
}

size_t WaypointJsonCache::size() const {
  absl::MutexLock lock(&mutex_);
  return texts_.size();
}

}  // namespace sgplan::server
