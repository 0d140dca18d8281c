#include "server/mission_store.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "core/common/text_excerpt.h"

namespace sgplan::server {

absl::StatusOr<PlannerPool::Lease> PlannerPool::Acquire(const scene::SceneGraph& scene, const MissionEntry& mission,
                                                        const std::atomic<bool>* cancel, double time_limit_s,
                                                        std::unique_ptr<plan::MissionPlanner>* unfinished) {
  Lease lease;
  {
    absl::MutexLock lock(&mutex_);
    if (!idle_.empty()) {
      lease = std::move(idle_.back());
      idle_.pop_back();
      lease.built = false;
      return lease;
    }
    lease.guide = guide_;
  }
  plan::MissionPlannerOptions options;
  options.cancel = cancel;
  options.time_limit_s = time_limit_s;
  options.keep_unfinished = unfinished;
  absl::StatusOr<std::unique_ptr<plan::MissionPlanner>> planner = plan::MissionPlanner::Create(
      scene, mission.labeling, mission.propositions, mission.dfa, lease.guide.get(), options);
  if (!planner.ok()) return planner.status();
  lease.planner = *std::move(planner);
  lease.built = true;
  return lease;
}

void PlannerPool::Release(Lease lease) {
  absl::MutexLock lock(&mutex_);
  if (lease.guide == guide_ && idle_.size() < kMaxIdle) idle_.push_back(std::move(lease));
}

void PlannerPool::SetGuide(std::shared_ptr<const guide::GuideTable> guide) {
  absl::MutexLock lock(&mutex_);
  guide_ = std::move(guide);
  idle_.clear();
}

std::shared_ptr<const guide::GuideTable> PlannerPool::guide() const {
  absl::MutexLock lock(&mutex_);
  return guide_;
}

void MissionStore::Put(std::shared_ptr<const MissionEntry> mission) {
  absl::MutexLock lock(&mutex_);
  missions_[mission->mission_id] = std::move(mission);
}

absl::StatusOr<std::shared_ptr<const MissionEntry>> MissionStore::Get(const std::string& mission_id,
                                                                      const std::string& scene_id) const {
  absl::MutexLock lock(&mutex_);
  auto it = missions_.find(mission_id);
  if (it == missions_.end()) {
    return absl::NotFoundError(absl::StrCat("mission_id '", Excerpt(mission_id), "' is not compiled for scene '",
                                            Excerpt(scene_id), "'; CompileMission or TranslateMission it first"));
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
