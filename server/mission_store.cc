#include "server/mission_store.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace sgplan::server {

void MissionStore::Put(std::shared_ptr<const MissionEntry> mission) {
  absl::MutexLock lock(&mutex_);
  missions_[mission->mission_id] = std::move(mission);
}

absl::StatusOr<std::shared_ptr<const MissionEntry>> MissionStore::Get(const std::string& mission_id,
                                                                      const std::string& scene_id) const {
  absl::MutexLock lock(&mutex_);
  auto it = missions_.find(mission_id);
  if (it == missions_.end()) {
    return absl::NotFoundError(absl::StrCat("mission_id '", mission_id, "' is not compiled for scene '", scene_id,
                                            "'; CompileMission or TranslateMission it first"));
  }
  return it->second;
}

std::vector<std::string> MissionStore::Ids() const {
  absl::MutexLock lock(&mutex_);
  std::vector<std::string> ids;
  for (const auto& [id, mission] : missions_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace sgplan::server
