// The JSON texts of waypoints, by the waypoint's protobuf bytes, shared by the HTTP door's event streams. Plans of
// one mission share much of their paths (a robot that plans again as it moves gets the rest of its last path; plans
// from many starts meet on the way to the same goals), and a path's JSON is almost all of an update's printing
// time: a waypoint seen before is not printed again. Keyed by content, an entry is never stale; at its capacity the
// cache starts over empty.
#ifndef SGPLAN_SERVER_WAYPOINT_JSON_CACHE_H_
#define SGPLAN_SERVER_WAYPOINT_JSON_CACHE_H_

#include <cstddef>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"

namespace sgplan::server {

class WaypointJsonCache {
 public:
  // About 380 bytes an entry (a 230-byte text, its 55-byte key, the strings and the map): 25 MiB at the default.
  static constexpr size_t kDefaultEntries = 1 << 16;
  explicit WaypointJsonCache(size_t max_entries = kDefaultEntries) : max_entries_(max_entries) {}

  // The text kept for the waypoint serialised as `key`, into *json; false if none is.
  bool Find(const std::string& key, std::string* json) const ABSL_LOCKS_EXCLUDED(mutex_);
  void Insert(std::string key, std::string json) ABSL_LOCKS_EXCLUDED(mutex_);
  size_t size() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  const size_t max_entries_;
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<std::string, std::string> texts_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_WAYPOINT_JSON_CACHE_H_
