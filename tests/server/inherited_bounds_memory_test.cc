// A mission carried to a new scene version inherits its h_LTL, which every planner of the new version shares: the
// planner memory counts it once, with the mission, and each planner only for what it holds itself.
#include <memory>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/mission.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "server/mission_store.h"
#include "server/planner_memory.h"

namespace sgplan::server {
namespace {

// A generated building and a two-step mission over it, as a store would hold them.
struct CarriedMission {
  scene::SceneGraph scene;
  std::shared_ptr<MissionEntry> Entry() const {
    auto mission = std::make_shared<MissionEntry>();
    mission->mission_id = "carried";
    mission->propositions = propositions;
    mission->dfa = dfa;
    auto labeling = scene::ComputeLabeling(scene, propositions);
    EXPECT_TRUE(labeling.ok()) << labeling.status();
    mission->labeling = *std::move(labeling);
    return mission;
  }
  std::vector<std::string> propositions;
  ltl::Dfa dfa;
};

CarriedMission MakeMission() {
  CarriedMission m;
  auto built = scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(20000, 1, /*seed=*/53));
  EXPECT_TRUE(built.ok()) << built.status();
  m.scene = *std::move(built);
  const auto objects = m.scene.objects();
  ltl::FormulaStore store;
  auto compiled =
      ltl::CompileMission(store, ltl::Syntax::kInfix,
                          absl::StrCat("F (reach(object_", m.scene.entity(objects[1]).id, ") & F reach(object_",
                                       m.scene.entity(objects[objects.size() - 2]).id, "))"));
  EXPECT_TRUE(compiled.ok()) << compiled.status();
  m.dfa = compiled->dfa;
  m.propositions = compiled->propositions;
  return m;
}

TEST(InheritedBoundsMemoryTest, SharedLowerBoundsCountOnceWithTheMissionNotOncePerPlanner) {
  const CarriedMission m = MakeMission();
  PlannerMemory memory(uint64_t{1} << 40);
  // The version the mission was compiled on: its planner builds h_LTL and counts all of it.
  std::shared_ptr<MissionEntry> previous = m.Entry();
  previous->planners.Attach(&memory, "scene/carried", previous->TablesBytes(), {}, "carried");
  absl::StatusOr<PlannerPool::Lease> built = previous->planners.Acquire(m.scene, *previous);
  ASSERT_TRUE(built.ok()) << built.status();
  const uint64_t full = built->planner->preprocess_stats().memory_bytes;
  const uint64_t bounds = built->planner->shared_ltl_heuristic()->MemoryBytes();
  ASSERT_GT(bounds, 0u);
  EXPECT_EQ(built->memory.bytes(), full);

  // The next version inherits it; two plans run at once there.
  std::shared_ptr<MissionEntry> next = m.Entry();
  next->planners.InheritLowerBounds(previous->planners.LowerBoundsFor(nullptr));
  next->planners.Attach(&memory, "scene/carried", next->TablesBytes(), {}, "carried");
  const uint64_t missions_before = memory.stats().mission_bytes;
  absl::StatusOr<PlannerPool::Lease> first = next->planners.Acquire(m.scene, *next);
  absl::StatusOr<PlannerPool::Lease> second = next->planners.Acquire(m.scene, *next);
  ASSERT_TRUE(first.ok() && second.ok());
  ASSERT_TRUE(first->planner->preprocess_stats().inherited_lower_bounds);
  EXPECT_EQ(first->planner->shared_ltl_heuristic(), built->planner->shared_ltl_heuristic());
  const uint64_t own = first->planner->preprocess_stats().memory_bytes - bounds;
  EXPECT_EQ(first->memory.bytes(), own);
  EXPECT_EQ(second->memory.bytes(), own);
  EXPECT_EQ(memory.stats().in_use_bytes, full + 2 * own);
  EXPECT_EQ(missions_before, previous->TablesBytes() + next->TablesBytes() + bounds);

  // Inheriting after the mission is counted recounts it too.
  std::shared_ptr<MissionEntry> later = m.Entry();
  later->planners.Attach(&memory, "scene/carried", later->TablesBytes(), {}, "carried");
  const uint64_t before_inheriting = memory.stats().mission_bytes;
  later->planners.InheritLowerBounds(previous->planners.LowerBoundsFor(nullptr));
  EXPECT_EQ(memory.stats().mission_bytes, before_inheriting + bounds);
}

}  // namespace
}  // namespace sgplan::server
