// A mission's exact h_LTL tables are built once per scene version, however many calls plan it at once: a call
// that finds no idle planner shares the tables of one in use, and a call arriving while another builds them waits
// for that build (until its own stop; if the build is stopped, the waiter builds the tables itself). Planners over
// shared tables plan the same optima and count the tables in full (the budget never undercounts). Where the tables are
// not exact, each call builds its own, as before.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/interrupt.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "server/mission_store.h"
#include "server/planner_memory.h"

namespace sgplan::server {
namespace {

// A generated building and an any-order mission over `goals` of its objects, as a store would hold them.
struct Fixture {
  scene::SceneGraph scene;
  std::shared_ptr<MissionEntry> mission;
};

Fixture MakeFixture(uint64_t nodes, int goals) {
  Fixture f;
  auto built = scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(nodes, 1, /*seed=*/71));
  EXPECT_TRUE(built.ok()) << built.status();
  f.scene = *std::move(built);
  const auto objects = f.scene.objects();
  std::vector<std::string> visits;
  for (int i = 0; i < goals; ++i) {
    const auto object = objects[(static_cast<size_t>(i) * 7 + 3) % objects.size()];
    visits.push_back(absl::StrCat("F reach(object_", f.scene.entity(object).id, ")"));
  }
  ltl::FormulaStore store;
  auto compiled = ltl::CompileMission(store, ltl::Syntax::kInfix, absl::StrJoin(visits, " & "));
  EXPECT_TRUE(compiled.ok()) << compiled.status();
  f.mission = std::make_shared<MissionEntry>();
  f.mission->mission_id = "fleet";
  f.mission->propositions = compiled->propositions;
  f.mission->dfa = compiled->dfa;
  auto labeling = scene::ComputeLabeling(f.scene, f.mission->propositions);
  EXPECT_TRUE(labeling.ok()) << labeling.status();
  f.mission->labeling = *std::move(labeling);
  return f;
}

// Starts `pool`'s full build of the fixture's planner on a thread (into *lease) and returns once it is running.
std::thread StartBuild(const Fixture& f, absl::StatusOr<PlannerPool::Lease>* lease,
                       const common::Interrupt* stop = nullptr) {
  std::thread builder([&f, lease, stop] { *lease = f.mission->planners.Acquire(f.scene, *f.mission, stop); });
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (f.mission->planners.builds_in_flight() == 0 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  EXPECT_EQ(f.mission->planners.builds_in_flight(), 1) << "the build did not start, or ended, within 30 s";
  return builder;
}

double OptimumFrom(plan::MissionPlanner& planner, scene::NodeIndex start) {
  absl::StatusOr<plan::PlanOutcome> outcome = planner.Plan(start, {}, {});
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_EQ(outcome->status, search::SearchStatus::kOptimal);
  return outcome->best.cost;
}

TEST(SharedTablesTest, APlannerBuiltWhileAnotherIsInUseSharesItsExactTablesAndPlansTheSameOptima) {
  PlannerMemory memory(uint64_t{1} << 40);  // outlives the fixture's pool, which counts in it
  const Fixture f = MakeFixture(20000, 3);
  f.mission->planners.Attach(&memory, "scene/fleet", f.mission->TablesBytes(), {}, "fleet");
  absl::StatusOr<PlannerPool::Lease> first = f.mission->planners.Acquire(f.scene, *f.mission);
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_TRUE(first->planner->ltl_heuristic().ExactOnEveryReachableState());
  absl::StatusOr<PlannerPool::Lease> second = f.mission->planners.Acquire(f.scene, *f.mission);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_TRUE(second->built);
  EXPECT_EQ(second->planner->shared_ltl_heuristic(), first->planner->shared_ltl_heuristic());
  EXPECT_EQ(second->planner->preprocess_stats().fields_computed, 0u);
  // Counted in full: it may outlive the planner that built the tables.
  EXPECT_EQ(second->memory.bytes(), second->planner->preprocess_stats().memory_bytes);
  EXPECT_EQ(memory.stats().in_use_bytes,
            first->planner->preprocess_stats().memory_bytes + second->planner->preprocess_stats().memory_bytes);
  for (scene::NodeIndex start = 0; start < f.scene.num_nodes(); start += f.scene.num_nodes() / 5) {
    EXPECT_EQ(OptimumFrom(*second->planner, start), OptimumFrom(*first->planner, start)) << "start " << start;
  }
  // Released, the building planner goes; the sharing one still plans on the tables it holds.
  const double from_zero = OptimumFrom(*first->planner, 0);
  first->planner.reset();
  EXPECT_EQ(OptimumFrom(*second->planner, 0), from_zero);
}

TEST(SharedTablesTest, ACallArrivingDuringABuildWaitsForItAndSharesItsTables) {
  const Fixture f = MakeFixture(300000, 4);  // 15 tables over the building: a build of a few hundred ms
  absl::StatusOr<PlannerPool::Lease> first, second;
  std::thread builder = StartBuild(f, &first);
  second = f.mission->planners.Acquire(f.scene, *f.mission);
  builder.join();
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_TRUE(second.ok()) << second.status();
  ASSERT_TRUE(first->planner->ltl_heuristic().ExactOnEveryReachableState());
  EXPECT_EQ(second->planner->shared_ltl_heuristic(), first->planner->shared_ltl_heuristic());
  EXPECT_LT(second->planner->preprocess_stats().seconds, first->planner->preprocess_stats().seconds);
}

TEST(SharedTablesTest, AWaitForAnotherCallsBuildEndsWithTheWaitersStop) {
  const Fixture f = MakeFixture(300000, 4);
  absl::StatusOr<PlannerPool::Lease> first;
  std::thread builder = StartBuild(f, &first);
  const common::Interrupt stop(nullptr, /*time_limit_s=*/0.005);
  absl::StatusOr<PlannerPool::Lease> waiter = f.mission->planners.Acquire(f.scene, *f.mission, &stop);
  builder.join();
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_TRUE(absl::IsDeadlineExceeded(waiter.status())) << waiter.status();
  EXPECT_NE(waiter.status().message().find("waiting for another call's build"), std::string::npos) << waiter.status();
}

TEST(SharedTablesTest, AWaiterWhoseBuilderIsStoppedBuildsTheTablesItself) {
  const Fixture f = MakeFixture(300000, 4);
  absl::StatusOr<PlannerPool::Lease> first, waiter;
  std::atomic<bool> cancel_builder{false};
  const common::Interrupt builder_stop(&cancel_builder, /*time_limit_s=*/0);
  std::thread builder = StartBuild(f, &first, &builder_stop);
  std::thread waiting([&f, &waiter] { waiter = f.mission->planners.Acquire(f.scene, *f.mission); });
  std::this_thread::sleep_for(std::chrono::milliseconds(10));  // the waiter is waiting; the build takes ~200 ms
  cancel_builder = true;                                       // the builder's client goes away mid-build
  builder.join();
  waiting.join();
  EXPECT_TRUE(absl::IsCancelled(first.status())) << first.status();
  ASSERT_TRUE(waiter.ok()) << waiter.status();
  EXPECT_TRUE(waiter->built);
  EXPECT_FALSE(waiter->planner->preprocess_stats().inherited_lower_bounds);
  EXPECT_TRUE(waiter->planner->ltl_heuristic().ExactOnEveryReachableState());
  EXPECT_EQ(f.mission->planners.builds_in_flight(), 0);
}

TEST(SharedTablesTest, TablesThatAreNotExactAreNotSharedEachCallBuildsItsOwn) {
  PlannerMemory memory(uint64_t{1} << 40, /*heuristic_table_bytes=*/0);  // outlives the fixture's pool
  const Fixture f = MakeFixture(20000, 3);
  f.mission->planners.Attach(&memory, "scene/fleet", f.mission->TablesBytes(), {}, "fleet");
  absl::StatusOr<PlannerPool::Lease> first = f.mission->planners.Acquire(f.scene, *f.mission);
  ASSERT_TRUE(first.ok()) << first.status();
  ASSERT_FALSE(first->planner->ltl_heuristic().ExactOnEveryReachableState());
  absl::StatusOr<PlannerPool::Lease> second = f.mission->planners.Acquire(f.scene, *f.mission);
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_NE(second->planner->shared_ltl_heuristic(), first->planner->shared_ltl_heuristic());
  EXPECT_FALSE(second->planner->preprocess_stats().inherited_lower_bounds);
  EXPECT_EQ(OptimumFrom(*second->planner, 0), OptimumFrom(*first->planner, 0));
}

}  // namespace
}  // namespace sgplan::server
