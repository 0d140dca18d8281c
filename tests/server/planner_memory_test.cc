// PlannerMemory: idle planners over the budget are freed least recently used first, never one in use nor a
// mission's tables (which count); a planner taken again before it is freed is counted in use, not evicted;
// dropped ones stop counting.
#include "server/planner_memory.h"

#include <memory>
#include <set>

#include <gtest/gtest.h>

namespace sgplan::server {
namespace {

// Idle planners by id; records which were freed.
class FakeHolder final : public IdlePlannerHolder {
 public:
  bool FreeIdle(uint64_t id) override {
    if (idle.erase(id) == 0) return false;
    freed.push_back(id);
    return true;
  }
  std::set<uint64_t> idle;
  std::vector<uint64_t> freed;
};

struct Fixture {
  explicit Fixture(uint64_t budget) : memory(budget), holder(std::make_shared<FakeHolder>()) {}
  // A planner of `bytes` built, used and released idle; returns its id.
  uint64_t BuildAndRelease(uint64_t bytes) {
    PlannerMemory::InUse in_use = memory.CountInUse(bytes);
    const uint64_t id = memory.NextId();
    holder->idle.insert(id);
    memory.AddIdle(std::move(in_use), holder, id, "scene/mission");
    memory.Enforce();
    return id;
  }
  PlannerMemory memory;
  std::shared_ptr<FakeHolder> holder;
};

TEST(PlannerMemory, IdlePlannersOverTheBudgetAreFreedLeastRecentlyUsedFirst) {
  Fixture f(250);
  const uint64_t a = f.BuildAndRelease(100);
  const uint64_t b = f.BuildAndRelease(100);
  EXPECT_TRUE(f.holder->freed.empty());
  PlannerMemory::InUse reused;
  ASSERT_TRUE(f.memory.Reuse(a, &reused));  // a plan used a, and gave it back: the most recently used...
  f.memory.AddIdle(std::move(reused), f.holder, a, "scene/mission");
  const uint64_t c = f.BuildAndRelease(100);  // ...so b goes
  EXPECT_EQ(f.holder->freed, std::vector<uint64_t>{b});
  const PlannerMemory::Stats stats = f.memory.stats();
  EXPECT_EQ(stats.idle, 2u);
  EXPECT_EQ(stats.idle_bytes, 200u);
  EXPECT_EQ(stats.evicted, 1u);
  EXPECT_EQ(stats.evicted_bytes, 100u);
  EXPECT_TRUE(f.holder->idle.count(a) && f.holder->idle.count(c));
}

TEST(PlannerMemory, PlannersInUseCountButAreNeverFreed) {
  Fixture f(150);
  const uint64_t idle = f.BuildAndRelease(100);
  PlannerMemory::InUse first = f.memory.CountInUse(100);
  PlannerMemory::InUse second = f.memory.CountInUse(100);
  f.memory.Enforce();
  EXPECT_EQ(f.holder->freed, std::vector<uint64_t>{idle});  // only the idle one could go
  PlannerMemory::Stats stats = f.memory.stats();
  EXPECT_EQ(stats.in_use, 2u);
  EXPECT_EQ(stats.in_use_bytes, 200u);  // over the budget while both plans run
  first.Reset();
  second = PlannerMemory::InUse();
  stats = f.memory.stats();
  EXPECT_EQ(stats.in_use, 0u);
  EXPECT_EQ(stats.in_use_bytes, 0u);
}

TEST(PlannerMemory, PlannerTakenWhileBeingFreedIsNotCountedAsEvicted) {
  Fixture f(0);
  PlannerMemory::InUse in_use = f.memory.CountInUse(100);
  const uint64_t id = f.memory.NextId();
  // Not in the holder any more (a plan took it) by the time the memory asks for it.
  f.memory.AddIdle(std::move(in_use), f.holder, id, "scene/mission");
  f.memory.Enforce();
  EXPECT_TRUE(f.holder->freed.empty());
  EXPECT_EQ(f.memory.stats().evicted, 0u);
  EXPECT_EQ(f.memory.stats().idle_bytes, 0u);
  EXPECT_FALSE(f.memory.Reuse(id, &in_use));  // the plan that took it counts it anew
}

TEST(PlannerMemory, MissionTablesCountInTheBudgetAndAreNeverFreed) {
  Fixture f(250);
  f.BuildAndRelease(100);
  const uint64_t second = f.BuildAndRelease(100);
  PlannerMemory::InUse tables = f.memory.CountMission(100);
  f.memory.Enforce();
  EXPECT_EQ(f.holder->freed.size(), 1u);  // the older planner made room for the mission's tables
  PlannerMemory::Stats stats = f.memory.stats();
  EXPECT_EQ(stats.missions, 1u);
  EXPECT_EQ(stats.mission_bytes, 100u);
  EXPECT_EQ(stats.idle_bytes, 100u);
  EXPECT_TRUE(f.holder->idle.count(second));
  tables.Reset();
  stats = f.memory.stats();
  EXPECT_EQ(stats.missions, 0u);
  EXPECT_EQ(stats.mission_bytes, 0u);
}

TEST(PlannerMemory, DroppedPlannersStopCounting) {
  Fixture f(1000);
  const uint64_t id = f.BuildAndRelease(100);
  f.memory.Forget(id);
  EXPECT_EQ(f.memory.stats().idle, 0u);
  EXPECT_EQ(f.memory.stats().idle_bytes, 0u);
  // A holder gone without forgetting its planners: they are no eviction either.
  Fixture orphan(0);
  PlannerMemory::InUse in_use = orphan.memory.CountInUse(100);
  const uint64_t orphaned = orphan.memory.NextId();
  orphan.memory.AddIdle(std::move(in_use), orphan.holder, orphaned, "scene/mission");
  orphan.holder.reset();
  orphan.memory.Enforce();
  EXPECT_EQ(orphan.memory.stats().idle_bytes, 0u);
  EXPECT_EQ(orphan.memory.stats().evicted, 0u);
}

}  // namespace
}  // namespace sgplan::server
