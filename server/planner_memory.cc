#include "server/planner_memory.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/log.h"

namespace sgplan::server {

PlannerMemory::InUse& PlannerMemory::InUse::operator=(InUse&& other) noexcept {
  if (this != &other) {
    Reset();
    memory_ = std::exchange(other.memory_, nullptr);
    bytes_ = std::exchange(other.bytes_, 0);
    mission_ = other.mission_;
    record_id_ = std::exchange(other.record_id_, 0);
  }
  return *this;
}

void PlannerMemory::InUse::Reset() {
  if (memory_ == nullptr) return;
  absl::MutexLock lock(&memory_->mutex_);
  if (mission_) {
    memory_->missions_--;
    memory_->mission_bytes_ -= bytes_;
    memory_->mission_records_.erase(record_id_);
  } else {
    memory_->in_use_--;
    memory_->in_use_bytes_ -= bytes_;
  }
  memory_ = nullptr;
  bytes_ = 0;
  record_id_ = 0;
}

PlannerMemory::InUse PlannerMemory::CountInUse(uint64_t bytes) {
  absl::MutexLock lock(&mutex_);
  in_use_++;
  in_use_bytes_ += bytes;
  return InUse(this, bytes);
}

PlannerMemory::InUse PlannerMemory::CountMission(uint64_t bytes, std::weak_ptr<MissionHolder> holder,
                                                 std::string mission_id, std::string owner) {
  absl::MutexLock lock(&mutex_);
  missions_++;
  mission_bytes_ += bytes;
  const uint64_t record = next_id_++;
  mission_records_[record] = MissionRecord{std::move(holder), std::move(mission_id), bytes, ++clock_, std::move(owner)};
  return InUse(this, bytes, /*mission=*/true, record);
}

void PlannerMemory::RecountMission(InUse* mission, uint64_t bytes) {
  if (mission->memory_ != this || !mission->mission_) return;
  absl::MutexLock lock(&mutex_);
  mission_bytes_ = mission_bytes_ - mission->bytes_ + bytes;
  mission->bytes_ = bytes;
  auto it = mission_records_.find(mission->record_id_);
  if (it != mission_records_.end()) it->second.bytes = bytes;
}

void PlannerMemory::TouchMission(uint64_t id) {
  absl::MutexLock lock(&mutex_);
  auto it = mission_records_.find(id);
  if (it != mission_records_.end()) it->second.last_use = ++clock_;
}

void PlannerMemory::AddIdle(InUse in_use, std::weak_ptr<IdlePlannerHolder> holder, uint64_t id, std::string owner) {
  absl::MutexLock lock(&mutex_);
  const uint64_t bytes = in_use.bytes_;
  if (in_use.memory_ == this && !in_use.mission_) {  // its count moves from in use to idle
    in_use_--;
    in_use_bytes_ -= bytes;
    in_use.memory_ = nullptr;
  }
  idle_[id] = IdleEntry{std::move(holder), bytes, ++clock_, std::move(owner)};
  idle_bytes_ += bytes;
}

bool PlannerMemory::Reuse(uint64_t id, InUse* in_use) {
  uint64_t bytes = 0;
  {
    absl::MutexLock lock(&mutex_);
    auto it = idle_.find(id);
    if (it == idle_.end()) return false;
    bytes = it->second.bytes;
    idle_bytes_ -= bytes;
    idle_.erase(it);
    in_use_++;
    in_use_bytes_ += bytes;
  }
  *in_use = InUse(this, bytes);  // outside the lock: resetting what *in_use held takes it
  return true;
}

void PlannerMemory::Forget(uint64_t id) {
  absl::MutexLock lock(&mutex_);
  auto it = idle_.find(id);
  if (it == idle_.end()) return;
  idle_bytes_ -= it->second.bytes;
  idle_.erase(it);
}

uint64_t PlannerMemory::NextId() {
  absl::MutexLock lock(&mutex_);
  return next_id_++;
}

std::vector<PlannerMemory::Victim> PlannerMemory::TakeVictimsOverBudget() {
  std::vector<Victim> victims;
  while (OverBudget() && !idle_.empty()) {
    auto oldest = idle_.begin();
    for (auto it = idle_.begin(); it != idle_.end(); ++it) {
      if (it->second.last_use < oldest->second.last_use) oldest = it;
    }
    idle_bytes_ -= oldest->second.bytes;
    evicted_++;
    evicted_bytes_ += oldest->second.bytes;
    victims.push_back({oldest->first, std::move(oldest->second)});
    idle_.erase(oldest);
  }
  return victims;
}

void PlannerMemory::Enforce() {
  std::vector<Victim> victims;
  {
    absl::MutexLock lock(&mutex_);
    victims = TakeVictimsOverBudget();
  }
  FreeIdlePlanners(std::move(victims));
  DropIdleMissions();
}

void PlannerMemory::FreeIdlePlanners(std::vector<Victim> victims) {
  for (Victim& victim : victims) {
    std::shared_ptr<IdlePlannerHolder> holder = victim.entry.holder.lock();
    const bool freed = holder != nullptr && holder->FreeIdle(victim.id);
    const Stats now = stats();
    if (!freed) {  // taken for a plan (now counted in use) or dropped meanwhile: not an eviction after all
      absl::MutexLock lock(&mutex_);
      evicted_--;
      evicted_bytes_ -= victim.entry.bytes;
      continue;
    }
    Log(LogLevel::kInfo, "planner evicted",
        {{"mission", victim.entry.owner},
         {"bytes", absl::StrCat(victim.entry.bytes)},
         {"idle_bytes", absl::StrCat(now.idle_bytes)},
         {"in_use_bytes", absl::StrCat(now.in_use_bytes)},
         {"budget_bytes", absl::StrCat(budget_bytes_)},
         {"evicted", absl::StrCat(now.evicted)}});
  }
}

std::vector<PlannerMemory::MissionRecord> PlannerMemory::MissionsByAgeIfOverBudget() const {
  std::vector<MissionRecord> records;
  if (!OverBudget()) return records;
  uint64_t newest = 0;
  for (const auto& [id, record] : mission_records_) {
    newest = std::max(newest, record.last_use);
    if (!record.holder.expired()) records.push_back(record);
  }
  std::sort(records.begin(), records.end(),
            [](const MissionRecord& a, const MissionRecord& b) { return a.last_use < b.last_use; });
  // The mission used last is never dropped: it is the one a client is working with, and a budget below one
  // mission would otherwise drop each mission right after its plan.
  if (!records.empty() && records.back().last_use == newest) records.pop_back();
  return records;
}

void PlannerMemory::DropIdleMissions() {
  std::vector<MissionRecord> candidates;
  {
    absl::MutexLock lock(&mutex_);
    candidates = MissionsByAgeIfOverBudget();
  }
  for (const MissionRecord& candidate : candidates) {
    {
      absl::MutexLock lock(&mutex_);
      if (!OverBudget()) return;
    }
    std::shared_ptr<MissionHolder> holder = candidate.holder.lock();
    // Dropping it frees its tables and idle planners (their counts go down as they are freed).
    if (holder == nullptr || !holder->DropIdleMission(candidate.mission_id)) continue;
    {
      absl::MutexLock lock(&mutex_);
      missions_evicted_++;
      mission_bytes_evicted_ += candidate.bytes;
    }
    const Stats now = stats();
    Log(LogLevel::kInfo, "mission evicted",
        {{"mission", candidate.owner},
         {"bytes", absl::StrCat(candidate.bytes)},
         {"mission_bytes", absl::StrCat(now.mission_bytes)},
         {"planner_bytes", absl::StrCat(now.idle_bytes + now.in_use_bytes)},
         {"budget_bytes", absl::StrCat(budget_bytes_)},
         {"missions_evicted", absl::StrCat(now.missions_evicted)}});
  }
}

PlannerMemory::Stats PlannerMemory::stats() const {
  absl::MutexLock lock(&mutex_);
  Stats s;
  s.budget_bytes = budget_bytes_;
  s.idle = static_cast<uint32_t>(idle_.size());
  s.in_use = in_use_;
  s.idle_bytes = idle_bytes_;
  s.in_use_bytes = in_use_bytes_;
  s.evicted = evicted_;
  s.evicted_bytes = evicted_bytes_;
  s.missions = missions_;
  s.mission_bytes = mission_bytes_;
  s.missions_evicted = missions_evicted_;
  s.mission_bytes_evicted = mission_bytes_evicted_;
  return s;
}

}  // namespace sgplan::server
