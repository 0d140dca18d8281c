#include "server/mission_store.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "server/not_found.h"

namespace sgplan::server {

// The idle planners of one pool and the guidance they were built with.
class PlannerPool::Idle final : public IdlePlannerHolder {
 public:
  struct Entry {
    uint64_t id = 0;
    Lease lease;
  };

  bool FreeIdle(uint64_t id) override {
    // Freed under the lock: the pool's destructor (and so its mission's tables) waits for it.
    absl::MutexLock lock(&mutex);
    for (auto it = entries.begin(); it != entries.end(); ++it) {
      if (it->id == id) {
        entries.erase(it);
        return true;
      }
    }
    return false;
  }

  // Every idle planner, no longer counted (the caller frees them outside the lock).
  std::vector<Entry> TakeAll(PlannerMemory* memory) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex) {
    std::vector<Entry> taken = std::move(entries);
    entries.clear();
    if (memory != nullptr) {
      for (const Entry& e : taken) memory->Forget(e.id);
    }
    return taken;
  }

  absl::Mutex mutex;
  std::shared_ptr<const guide::GuideTable> guide ABSL_GUARDED_BY(mutex);
  LowerBounds inherited ABSL_GUARDED_BY(mutex);
  std::weak_ptr<plan::LtlHeuristic> newest_built ABSL_GUARDED_BY(mutex);  // of the last fully precomputed planner
  std::vector<Entry> entries ABSL_GUARDED_BY(mutex);                      // most recently released last
  int building ABSL_GUARDED_BY(mutex) = 0;                                // full precomputations running now
  // Once a full precomputation has finished: whether its h_LTL tables were exact (then planners share them). The
  // same for every planner of this pool (one mission on one scene version, one budget).
  std::optional<bool> tables_exact ABSL_GUARDED_BY(mutex);

  // The h_LTL of this version's newest fully precomputed planner, while one holds it, when its tables are exact
  // on every reachable state: a planner built over it computes nothing and plans exactly as that planner does.
  std::shared_ptr<plan::LtlHeuristic> ExactSibling() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex) {
    std::shared_ptr<plan::LtlHeuristic> built = newest_built.lock();
    return built != nullptr && built->ExactOnEveryReachableState() ? built : nullptr;
  }

  // While another call builds this pool's tables and no planner is idle, waits for it, unless the tables are known
  // not to be exact (then each call builds its own, as before): built twice at once they would share the cores and
  // the memory, and one of them would then be freed unused. Polls `stop`.
  absl::Status AwaitBuildInFlight(const common::Interrupt* stop) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex) {
    while (!NoBuildToAwait()) {
      if (stop != nullptr && stop->Stopped()) return stop->ToStatus("waiting for another call's build of its tables");
      mutex.AwaitWithTimeout(absl::Condition(this, &Idle::NoBuildToAwait), absl::Milliseconds(2));
    }
    return absl::OkStatus();
  }

 private:
  bool NoBuildToAwait() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex) {
    return building == 0 || !entries.empty() || tables_exact == false;
  }
};

PlannerPool::PlannerPool() : idle_(std::make_shared<Idle>()) {}

PlannerPool::~PlannerPool() {
  std::vector<Idle::Entry> taken;
  absl::MutexLock lock(&idle_->mutex);
  taken = idle_->TakeAll(memory_);
}

void PlannerPool::Attach(PlannerMemory* memory, std::string owner, uint64_t mission_bytes,
                         std::weak_ptr<MissionHolder> store, std::string mission_id) {
  memory_ = memory;
  owner_ = std::move(owner);
  mission_bytes_ = mission_bytes;
  if (memory_ != nullptr) {
    mission_tables_ = memory_->CountMission(MissionBytes(), std::move(store), std::move(mission_id), owner_);
    memory_->Enforce();  // idle planners (and missions) make room for the new mission
  }
}

uint64_t PlannerPool::MissionBytes() const {
  absl::MutexLock lock(&idle_->mutex);
  const plan::LtlHeuristic* inherited = idle_->inherited.heuristic.get();
  return mission_bytes_ + (inherited != nullptr ? inherited->MemoryBytes() : 0);
}

uint64_t PlannerPool::OwnBytes(const plan::MissionPlanner& planner, const plan::LtlHeuristic* counted_with_mission) {
  const plan::PreprocessStats stats = planner.preprocess_stats();
  if (planner.shared_ltl_heuristic().get() != counted_with_mission) return stats.memory_bytes;
  return stats.memory_bytes - std::min(stats.memory_bytes, counted_with_mission->MemoryBytes());
}

void PlannerPool::Touch() const {
  if (memory_ != nullptr) memory_->TouchMission(mission_tables_.record_id());
}

uint64_t MissionEntry::TablesBytes() const {
  uint64_t bytes = labeling.node_label.capacity() * 4 + labeling.label_mask.capacity() * 8 +
                   labeling.label_node_offsets.capacity() * 4 + labeling.label_nodes.capacity() * 4;
  for (const auto& nodes : labeling.proposition_nodes) bytes += nodes.capacity() * 4;
  bytes += uint64_t{dfa.num_states()} * dfa.num_letters() * 4 + dfa.num_states() * 4;
  return bytes + reply.SpaceUsedLong();
}

absl::StatusOr<PlannerPool::Lease> PlannerPool::Acquire(const scene::SceneGraph& scene, const MissionEntry& mission,
                                                        const common::Interrupt* stop,
                                                        std::unique_ptr<plan::MissionPlanner>* unfinished) {
  Lease lease;
  std::optional<uint64_t> reused;
  plan::MissionPlannerOptions options;
  std::shared_ptr<plan::LtlHeuristic> mission_counted;  // the inherited h_LTL, counted with the mission
  {
    absl::MutexLock lock(&idle_->mutex);
    SGPLAN_RETURN_IF_ERROR(idle_->AwaitBuildInFlight(stop));
    mission_counted = idle_->inherited.heuristic;
    if (!idle_->entries.empty()) {
      reused = idle_->entries.back().id;
      lease = std::move(idle_->entries.back().lease);
      idle_->entries.pop_back();
    } else {
      lease.guide = idle_->guide;
      options.lower_bounds = mission_counted != nullptr ? mission_counted : idle_->ExactSibling();
      if (options.lower_bounds == nullptr) ++idle_->building;
    }
  }
  if (reused) {
    lease.built = false;
    if (memory_ != nullptr && !memory_->Reuse(*reused, &lease.memory)) {
      // The planner memory was freeing it as this plan took it: count it again.
      lease.memory = memory_->CountInUse(OwnBytes(*lease.planner, mission_counted.get()));
    }
    return lease;
  }
  SGPLAN_ASSIGN_OR_RETURN(lease.planner, Build(scene, mission, lease.guide.get(), options, stop, unfinished));
  lease.built = true;
  if (memory_ != nullptr) {
    // A planner over a sibling's tables counts them too (it may outlive the sibling): the budget never undercounts.
    lease.memory = memory_->CountInUse(OwnBytes(*lease.planner, mission_counted.get()));
    memory_->Enforce();  // the new planner may push the idle ones over the budget
  }
  return lease;
}

// A new planner (precomputing unless `options` carry bounds); a full precomputation, once done, is what the next
// calls share.
absl::StatusOr<std::unique_ptr<plan::MissionPlanner>> PlannerPool::Build(
    const scene::SceneGraph& scene, const MissionEntry& mission, const guide::GuideTable* guide,
    plan::MissionPlannerOptions options, const common::Interrupt* stop,
    std::unique_ptr<plan::MissionPlanner>* unfinished) {
  // Acquire counted a full precomputation in `building`: uncounted however Create() ends, so no call waits on it.
  struct BuildEnd {
    Idle* idle;  // null: not a full precomputation
    std::shared_ptr<plan::LtlHeuristic> built;
    ~BuildEnd() {
      if (idle == nullptr) return;
      absl::MutexLock lock(&idle->mutex);
      --idle->building;
      if (built == nullptr) return;
      idle->newest_built = built;
      idle->tables_exact = built->ExactOnEveryReachableState();
    }
  } end{options.lower_bounds == nullptr ? idle_.get() : nullptr, nullptr};
  options.keep_unfinished = unfinished;
  if (memory_ != nullptr) {
    options.ltl.product_fields_max_bytes = memory_->heuristic_table_bytes();
    options.level_fields_max_bytes = memory_->level_field_bytes();
  }
  absl::StatusOr<std::unique_ptr<plan::MissionPlanner>> planner =
      plan::MissionPlanner::Create(scene, mission.labeling, mission.propositions, mission.dfa, guide, options, stop);
  if (planner.ok()) end.built = (*planner)->shared_ltl_heuristic();
  return planner;
}

void PlannerPool::Release(Lease lease) {
  {
    absl::MutexLock lock(&idle_->mutex);
    if (lease.guide != idle_->guide || idle_->entries.size() >= kMaxIdle) return;  // freed on return
    const uint64_t id = memory_ != nullptr ? memory_->NextId() : 0;
    if (memory_ != nullptr) memory_->AddIdle(std::move(lease.memory), idle_, id, owner_);
    idle_->entries.push_back({id, std::move(lease)});
  }
  if (memory_ != nullptr) memory_->Enforce();
}

int PlannerPool::builds_in_flight() const {
  absl::MutexLock lock(&idle_->mutex);
  return idle_->building;
}

void PlannerPool::SetGuide(std::shared_ptr<const guide::GuideTable> guide) {
  std::vector<Idle::Entry> dropped;  // freed after the lock
  absl::MutexLock lock(&idle_->mutex);
  idle_->guide = std::move(guide);
  dropped = idle_->TakeAll(memory_);
}

std::shared_ptr<const guide::GuideTable> PlannerPool::guide() const {
  absl::MutexLock lock(&idle_->mutex);
  return idle_->guide;
}

void PlannerPool::InheritLowerBounds(LowerBounds bounds) {
  {
    absl::MutexLock lock(&idle_->mutex);
    idle_->inherited = std::move(bounds);
  }
  if (memory_ != nullptr) memory_->RecountMission(&mission_tables_, MissionBytes());
}

PlannerPool::LowerBounds PlannerPool::LowerBoundsFor(std::shared_ptr<const scene::SceneEdits> own_edits) const {
  absl::MutexLock lock(&idle_->mutex);
  if (std::shared_ptr<plan::LtlHeuristic> built = idle_->newest_built.lock()) return {built, std::move(own_edits)};
  return idle_->inherited;
}

std::shared_ptr<const MissionEntry> MissionStore::Put(std::shared_ptr<const MissionEntry> mission) {
  mission->planners.Attach(memory_, absl::StrCat(scene_id_, "/", mission->mission_id), mission->TablesBytes(),
                           weak_from_this(), mission->mission_id);
  std::shared_ptr<const MissionEntry> held = Hold(mission);
  std::shared_ptr<const MissionEntry> replaced;  // freed after the lock
  absl::MutexLock lock(&mutex_);
  dropped_.erase(std::remove(dropped_.begin(), dropped_.end(), mission->mission_id), dropped_.end());
  std::shared_ptr<const MissionEntry>& slot = missions_[mission->mission_id];
  replaced = std::exchange(slot, std::move(mission));
  return held;
}

std::shared_ptr<const MissionEntry> MissionStore::Hold(std::shared_ptr<const MissionEntry> mission) const {
  if (memory_ == nullptr) return mission;
  struct Held {
    std::shared_ptr<const MissionEntry> mission;
    PlannerMemory* memory;
    ~Held() {
      mission.reset();    // first, so that the mission is no longer in use
      memory->Enforce();  // the budget could not drop it while it was held: it may now
    }
  };
  std::shared_ptr<Held> held(new Held{std::move(mission), memory_});
  const MissionEntry* entry = held->mission.get();
  return std::shared_ptr<const MissionEntry>(std::move(held), entry);
}

std::vector<std::shared_ptr<const MissionEntry>> MissionStore::All() const {
  absl::MutexLock lock(&mutex_);
  std::vector<std::shared_ptr<const MissionEntry>> all;
  for (const auto& [id, mission] : missions_) all.push_back(mission);
  return all;
}

absl::StatusOr<std::shared_ptr<const MissionEntry>> MissionStore::Get(const std::string& mission_id,
                                                                      const std::string& scene_id) const {
  absl::MutexLock lock(&mutex_);
  auto it = missions_.find(mission_id);
  if (it != missions_.end()) {
    it->second->planners.Touch();
    return Hold(it->second);
  }
  if (std::find(dropped_.begin(), dropped_.end(), mission_id) != dropped_.end()) {
    return absl::NotFoundError(
        absl::StrCat("mission_id '", Excerpt(mission_id), "' of scene '", Excerpt(scene_id),
                     "' was dropped, least recently used, to keep compiled missions and their planners within "
                     "--planner-memory-budget-bytes; CompileMission or TranslateMission it again"));
  }
  return MissionNotCompiled(mission_id, scene_id);
}

bool MissionStore::DropIdleMission(const std::string& mission_id) {
  std::shared_ptr<const MissionEntry> dropped;  // freed after the lock: its planners and tables stop counting
  absl::MutexLock lock(&mutex_);
  auto it = missions_.find(mission_id);
  // Only the store holds it: no call is using it, and none can take it while the lock is held.
  if (it == missions_.end() || it->second.use_count() > 1) return false;
  dropped = std::move(it->second);
  missions_.erase(it);
  if (dropped_.size() >= kMaxDroppedIds) dropped_.erase(dropped_.begin());
  dropped_.push_back(mission_id);
  return true;
}

std::vector<std::string> MissionStore::Ids() const {
  absl::MutexLock lock(&mutex_);
  std::vector<std::string> ids;
  for (const auto& [id, mission] : missions_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace sgplan::server
