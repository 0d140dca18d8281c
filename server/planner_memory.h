// The memory of the service's missions — each compiled mission's own tables (labeling, automaton, reply) and its
// planners (distance fields, h_LTL tables) — across every scene, under one budget. Mission tables and planners in
// use are counted but never freed here; idle planners (waiting in their mission's pool for the next plan) are freed
// least recently used first whenever the total goes over the budget, and the next plan of that mission builds its
// planner again. Internally synchronised.
#ifndef SGPLAN_SERVER_PLANNER_MEMORY_H_
#define SGPLAN_SERVER_PLANNER_MEMORY_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"

namespace sgplan::server {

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
  };

  // A planner in use, or a mission's tables: counted while alive (move-only).
  class InUse {
   public:
    InUse() = default;
    InUse(PlannerMemory* memory, uint64_t bytes, bool mission = false)
        : memory_(memory), bytes_(bytes), mission_(mission) {}
    InUse(InUse&& other) noexcept { *this = std::move(other); }
    InUse& operator=(InUse&& other) noexcept;
    ~InUse() { Reset(); }
    uint64_t bytes() const { return bytes_; }
    void Reset();

   private:
    friend class PlannerMemory;
    PlannerMemory* memory_ = nullptr;
    uint64_t bytes_ = 0;
    bool mission_ = false;
  };

  explicit PlannerMemory(uint64_t budget_bytes) : budget_bytes_(budget_bytes) {}

  // Counts a planner of `bytes` as in use (one just built, or taken while it was being freed).
  InUse CountInUse(uint64_t bytes);
  // Counts a compiled mission's own tables for as long as the mission is kept.
  InUse CountMission(uint64_t bytes);
  // The planner counted by `in_use` is now idle in `holder` under `id` (from NextId()), the most recently used.
  // Call with the holder's lock held, so that the planner is never idle there without being counted.
  void AddIdle(InUse in_use, std::weak_ptr<IdlePlannerHolder> holder, uint64_t id, std::string owner);
  // An idle planner taken again for a plan: true (and *in_use counts it) if it was still counted as idle.
  bool Reuse(uint64_t id, InUse* in_use);
  // An idle planner its holder dropped (new guidance, mission or scene gone).
  void Forget(uint64_t id);
  // Frees idle planners, least recently used first, while the total is over the budget. Call with no holder's
  // lock held (it takes theirs).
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
  std::vector<Victim> TakeVictimsOverBudget() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  const uint64_t budget_bytes_;
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<uint64_t, IdleEntry> idle_ ABSL_GUARDED_BY(mutex_);
  uint64_t idle_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t in_use_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint32_t in_use_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t mission_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint32_t missions_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t evicted_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t evicted_bytes_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t clock_ ABSL_GUARDED_BY(mutex_) = 0;
  uint64_t next_id_ ABSL_GUARDED_BY(mutex_) = 1;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLANNER_MEMORY_H_
