// The memory of the service's missions — each compiled mission's own tables (labeling, automaton, reply) and its
// planners (distance fields, h_LTL tables) — across every scene, under one budget. Whenever the total goes over
// it, idle planners (waiting in their mission's pool for the next plan) are freed least recently used first, and
// the next plan of that mission builds its planner again; when no idle planner is left, whole missions that no
// call is using are dropped from their store, least recently used first (the store answers NOT_FOUND saying so,
// and the client compiles the mission again), all but the one used last. Planners in use are counted but never
// freed; a mission in use is dropped once the last call holding it lets go (MissionStore), if the total is still
// over. Internally synchronised.
#ifndef SGPLAN_SERVER_PLANNER_MEMORY_H_
#define SGPLAN_SERVER_PLANNER_MEMORY_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"

namespace sgplan::server {

// Whoever keeps compiled missions (a scene's store): drops one on request.
class MissionHolder {
 public:
  virtual ~MissionHolder() = default;
  // Drops the mission `mission_id` if no call is using it; false when one is (or it is gone).
  virtual bool DropIdleMission(const std::string& mission_id) = 0;
};

// Whoever holds idle planners (a mission's pool): frees one on request.
class IdlePlannerHolder {
 public:
  virtual ~IdlePlannerHolder() = default;
  // Frees the idle planner `id` if it is still idle there; false when it is not (taken for a plan, or gone).
  virtual bool FreeIdle(uint64_t id) = 0;
};

class PlannerMemory {
 public:
  struct Stats {
    uint64_t budget_bytes = 0;
    uint32_t idle = 0, in_use = 0;
    uint64_t idle_bytes = 0, in_use_bytes = 0;
    uint64_t evicted = 0, evicted_bytes = 0;
    uint32_t missions = 0;
    uint64_t mission_bytes = 0;
    uint64_t missions_evicted = 0, mission_bytes_evicted = 0;
  };

  // A planner in use, or a mission's tables: counted while alive (move-only).
  class InUse {
   public:
    InUse() = default;
    InUse(PlannerMemory* memory, uint64_t bytes, bool mission = false, uint64_t record_id = 0)
        : memory_(memory), bytes_(bytes), mission_(mission), record_id_(record_id) {}
    InUse(InUse&& other) noexcept { *this = std::move(other); }
    InUse& operator=(InUse&& other) noexcept;
    ~InUse() { Reset(); }
    uint64_t bytes() const { return bytes_; }
    // A mission's tables: their record's id as long as they are counted (for TouchMission); 0 for a planner.
    uint64_t record_id() const { return record_id_; }
    void Reset();

   private:
    friend class PlannerMemory;
    PlannerMemory* memory_ = nullptr;
    uint64_t bytes_ = 0;
    bool mission_ = false;
    uint64_t record_id_ = 0;
  };

  // `heuristic_table_bytes`: what one planner may spend on h_LTL's per-state cost-to-go tables (a mission whose
  // tables do not all fit falls back to the label abstraction); `level_field_bytes`: on its room and floor levels'
  // distance fields (a mission whose level fields do not all fit searches without those levels).
  explicit PlannerMemory(uint64_t budget_bytes, uint64_t heuristic_table_bytes = kDefaultHeuristicTableBytes,
                         uint64_t level_field_bytes = kDefaultLevelFieldBytes)
      : budget_bytes_(budget_bytes),
        heuristic_table_bytes_(heuristic_table_bytes),
        level_field_bytes_(level_field_bytes) {}
  static constexpr uint64_t kDefaultHeuristicTableBytes = 256ull << 20;
  static constexpr uint64_t kDefaultLevelFieldBytes = 128ull << 20;
  uint64_t heuristic_table_bytes() const { return heuristic_table_bytes_; }
  uint64_t level_field_bytes() const { return level_field_bytes_; }

  // Counts a planner of `bytes` as in use (one just built, or taken while it was being freed).
  InUse CountInUse(uint64_t bytes);
  // Counts a compiled mission's own tables for as long as the mission is kept. With a `holder`, the mission may be
  // dropped from it (as `mission_id`) when the budget needs its room; `owner` ("scene/mission") names it in the log.
  InUse CountMission(uint64_t bytes, std::weak_ptr<MissionHolder> holder = {}, std::string mission_id = "",
                     std::string owner = "");
  // The mission counted by `mission` (from CountMission) now holds `bytes`.
  void RecountMission(InUse* mission, uint64_t bytes);
  // The mission counted as record `id` (InUse::record_id()) was just used: the last one to be dropped.
  void TouchMission(uint64_t id);
  // The planner counted by `in_use` is now idle in `holder` under `id` (from NextId()), the most recently used.
  // Call with the holder's lock held, so that the planner is never idle there without being counted.
  void AddIdle(InUse in_use, std::weak_ptr<IdlePlannerHolder> holder, uint64_t id, std::string owner);
  // An idle planner taken again for a plan: true (and *in_use counts it) if it was still counted as idle.
  bool Reuse(uint64_t id, InUse* in_use);
  // An idle planner its holder dropped (new guidance, mission or scene gone).
  void Forget(uint64_t id);
  // While the total is over the budget: frees idle planners, least recently used first, then drops idle missions
  // likewise. Call with no holder's lock held (it takes theirs).
  void Enforce();
  uint64_t NextId();
  Stats stats() const;

 private:
  struct IdleEntry {
    std::weak_ptr<IdlePlannerHolder> holder;
    uint64_t bytes = 0;
    uint64_t last_use = 0;
    std::string owner;  // "scene/mission", for the log
  };
  struct Victim {
    uint64_t id;
    IdleEntry entry;
  };
  struct MissionRecord {
    std::weak_ptr<MissionHolder> holder;  // empty: never dropped
    std::string mission_id;
    uint64_t bytes = 0;
    uint64_t last_use = 0;
    std::string owner;
  };
  std::vector<Victim> TakeVictimsOverBudget() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void FreeIdlePlanners(std::vector<Victim> victims);
  // The droppable missions, least recently used first, the one used last left out; empty when the total is within
  // the budget.
  std::vector<MissionRecord> MissionsByAgeIfOverBudget() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void DropIdleMissions();
  bool OverBudget() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
    return idle_bytes_ + in_use_bytes_ + mission_bytes_ > budget_bytes_;
  }

  const uint64_t budget_bytes_;
  const uint64_t heuristic_table_bytes_;
  const uint64_t level_field_bytes_;
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<uint64_t, IdleEntry> idle_ ABSL_GUARDED_BY(mutex_);
  uint64_t idle_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t in_use_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint32_t in_use_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t mission_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint32_t missions_ ABSL_GUARDED_BY(mutex_) = 0;
  absl::flat_hash_map<uint64_t, MissionRecord> mission_records_ ABSL_GUARDED_BY(mutex_);
  uint64_t missions_evicted_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t mission_bytes_evicted_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t evicted_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t evicted_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t clock_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t next_id_ ABSL_GUARDED_BY(mutex_) = 1;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLANNER_MEMORY_H_
