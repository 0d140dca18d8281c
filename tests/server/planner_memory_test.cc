// PlannerMemory: idle planners over the budget are freed least recently used first, never one in use; a planner
// taken again before it is freed is counted in use, not evicted; dropped ones stop counting. Missions' tables
// count; once no idle planner is left, missions no call uses are dropped from their store, least recently used
// first but never the one used last, and MissionStore then answers NOT_FOUND saying so; one a call held when room
// was needed goes when the call's last hold on it does.
#include "server/planner_memory.h"

#include <map>
#include <memory>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/mission_store.h"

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

// Missions by id, each with its counted tables; `busy` ones are in use by a call. Records which were dropped.
class FakeMissionHolder final : public MissionHolder {
 public:
  bool DropIdleMission(const std::string& mission_id) override {
    auto it = tables.find(mission_id);
    if (it == tables.end() || busy.count(mission_id)) return false;
    tables.erase(it);  // its tables stop counting
    dropped.push_back(mission_id);
    return true;
  }
  std::map<std::string, PlannerMemory::InUse> tables;
  std::set<std::string> busy;
  std::vector<std::string> dropped;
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
  // A mission of `bytes` compiled into `missions`; returns its record id.
  uint64_t Compile(const std::string& id, uint64_t bytes) {
    PlannerMemory::InUse counted = memory.CountMission(bytes, missions, id, "scene/" + id);
    const uint64_t record = counted.record_id();
    memory.Enforce();  // before it is stored, as MissionStore::Put does: the new mission is never the one dropped
    missions->tables.emplace(id, std::move(counted));
    return record;
  }
  PlannerMemory memory;
  std::shared_ptr<FakeHolder> holder;
  std::shared_ptr<FakeMissionHolder> missions = std::make_shared<FakeMissionHolder>();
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

TEST(PlannerMemory, MissionTablesWithoutAHolderCountButAreNeverDropped) {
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

TEST(PlannerMemory, IdleMissionsAreDroppedLeastRecentlyUsedOnceNoIdlePlannerIsLeft) {
  Fixture f(250);
  const uint64_t a = f.Compile("a", 100);
  f.Compile("b", 100);
  f.memory.TouchMission(a);  // a plan looked a up: b is now the least recently used
  f.Compile("c", 100);
  EXPECT_EQ(f.missions->dropped, std::vector<std::string>{"b"});
  const PlannerMemory::Stats stats = f.memory.stats();
  EXPECT_EQ(stats.missions, 2u);
  EXPECT_EQ(stats.mission_bytes, 200u);
  EXPECT_EQ(stats.missions_evicted, 1u);
  EXPECT_EQ(stats.mission_bytes_evicted, 100u);
}

TEST(PlannerMemory, IdlePlannersGoBeforeAnyMission) {
  Fixture f(250);
  f.Compile("a", 100);
  f.BuildAndRelease(100);
  f.Compile("b", 100);
  EXPECT_EQ(f.holder->freed.size(), 1u);
  EXPECT_TRUE(f.missions->dropped.empty());
  EXPECT_EQ(f.memory.stats().missions_evicted, 0u);
}

TEST(PlannerMemory, MissionInUseIsKeptAndTheNextOldestIsDropped) {
  Fixture f(250);
  f.Compile("a", 100);
  f.Compile("b", 100);
  f.missions->busy.insert("a");  // a plan of a is running
  f.Compile("c", 100);
  EXPECT_EQ(f.missions->dropped, std::vector<std::string>{"b"});
  // a and c busy, and d counted before it is stored (as MissionStore::Put does): nothing can go, and the total
  // is reported over the budget as it is.
  f.missions->busy = {"a", "c"};
  f.Compile("d", 100);
  EXPECT_EQ(f.missions->dropped, std::vector<std::string>{"b"});
  EXPECT_EQ(f.memory.stats().mission_bytes, 300u);
  f.missions->busy.erase("a");  // a's plan ended: the next enforcement drops it, the oldest
  f.memory.Enforce();
  EXPECT_EQ(f.missions->dropped, (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(f.memory.stats().mission_bytes, 200u);
}

TEST(PlannerMemory, TheMissionUsedLastIsNeverDroppedEvenOverTheBudget) {
  Fixture f(0);  // no room at all
  f.Compile("a", 100);
  f.memory.Enforce();  // a's plan ended: a is alone and the one used last, so it stays
  EXPECT_TRUE(f.missions->dropped.empty());
  f.Compile("b", 100);
  EXPECT_EQ(f.missions->dropped, std::vector<std::string>{"a"});
  f.memory.Enforce();
  EXPECT_EQ(f.missions->dropped, std::vector<std::string>{"a"});  // b, used last, stays
  EXPECT_EQ(f.memory.stats().mission_bytes, 100u);
}

std::shared_ptr<MissionEntry> EntryWithReplyOf4000Bytes(const std::string& id) {
  auto mission = std::make_shared<MissionEntry>();
  mission->mission_id = id;
  mission->reply.set_mission_id(id);
  mission->reply.set_formula_infix(std::string(4000, 'x'));  // its tables' bytes are mostly this reply
  return mission;
}

// Any call's hold counts, not only a plan's: a mission held when room was needed goes once its last hold does.
TEST(MissionStoreEviction, AMissionHeldWhenRoomWasNeededIsDroppedWhenItsLastHoldGoes) {
  PlannerMemory memory(EntryWithReplyOf4000Bytes("m0")->TablesBytes() * 3 / 2);  // room for one mission
  auto store = std::make_shared<MissionStore>(&memory, "scene");
  store->Put(EntryWithReplyOf4000Bytes("m0"));
  absl::StatusOr<std::shared_ptr<const MissionEntry>> first = store->Get("m0", "scene");
  ASSERT_TRUE(first.ok());
  std::shared_ptr<const MissionEntry> copy = *first;  // e.g. handed on to a plan's thread
  store->Put(EntryWithReplyOf4000Bytes("m1"));        // m0 should go, but is held
  EXPECT_EQ(memory.stats().missions, 2u);
  first = absl::NotFoundError("released");
  EXPECT_EQ(memory.stats().missions, 2u);  // a copy still holds it
  copy.reset();
  EXPECT_EQ(memory.stats().missions, 1u);
  EXPECT_EQ(memory.stats().missions_evicted, 1u);
  EXPECT_THAT(store->Get("m0", "scene").status().message(), ::testing::HasSubstr("was dropped"));
  EXPECT_TRUE(store->Get("m1", "scene").ok());
}

// A real store: the mission dropped is the one no call holds; its id then says it was dropped, and compiling it
// again brings it back.
TEST(MissionStoreEviction, DroppedMissionAnswersNotFoundSayingSoUntilCompiledAgain) {
  auto entry = EntryWithReplyOf4000Bytes;
  const uint64_t bytes = entry("m0")->TablesBytes();
  PlannerMemory memory(bytes * 5 / 2);  // room for two missions
  auto store = std::make_shared<MissionStore>(&memory, "scene");
  store->Put(entry("m0"));
  store->Put(entry("m1"));
  absl::StatusOr<std::shared_ptr<const MissionEntry>> held = store->Get("m0", "scene");  // a call holds m0
  ASSERT_TRUE(held.ok());
  store->Put(entry("m2"));
  EXPECT_TRUE(store->Get("m0", "scene").ok());
  absl::StatusOr<std::shared_ptr<const MissionEntry>> dropped = store->Get("m1", "scene");
  EXPECT_TRUE(absl::IsNotFound(dropped.status()));
  EXPECT_THAT(dropped.status().message(), ::testing::HasSubstr("was dropped"));
  EXPECT_THAT(dropped.status().message(), ::testing::HasSubstr("--planner-memory-budget-bytes"));
  EXPECT_THAT(store->Get("never", "scene").status().message(), ::testing::HasSubstr("is not compiled"));
  EXPECT_EQ(memory.stats().missions_evicted, 1u);
  EXPECT_EQ(memory.stats().missions, 2u);
  held = absl::NotFoundError("released");  // the call ended
  store->Put(entry("m1"));                 // compiled again: now m2, the least recently used, goes
  EXPECT_TRUE(store->Get("m1", "scene").ok());
  EXPECT_TRUE(absl::IsNotFound(store->Get("m2", "scene").status()));
  EXPECT_EQ(memory.stats().missions, 2u);
}

}  // namespace
}  // namespace sgplan::server
