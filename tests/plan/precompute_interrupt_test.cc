// MissionPlanner precomputation stops on a cancellation flag or a time limit: before Create() starts, while its
// distance fields and h_LTL fields are being built (on every field thread), and inside Plan() when fields are
// computed lazily. An interrupted Create() leaves nothing behind (or hands its half-built planner to a caller that
// asks for it, MissionPlannerOptions::keep_unfinished), and a later one on the same inputs succeeds.
// Plan() hands its search's tables to a caller that asks for them (PlanOptions::keep_tables).
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/plan/mission_planner.h"
#include "tests/plan/generated_mission.h"

namespace sgplan::plan {
namespace {

// A generated two-floor building (about 200k nodes) and "visit four objects in order": Create() takes long
// enough (tens of fields' worth of Dijkstra) to be interrupted midway.
using Problem = testing::GeneratedMission;

const Problem& GetProblem() {
  static const Problem* problem =
      testing::MakeGeneratedMission(scene::GeneratorParams::ForNodeCount(200000, 2, 7), [](const auto& scene) {
        const auto objects = scene.objects();
        auto reach = [&](size_t i) {
          return absl::StrCat("reach(object_", scene.entity(objects[(i * 7919 + 13) % objects.size()]).id, ")");
        };
        return absl::StrCat("F (", reach(0), " & F (", reach(1), " & F (", reach(2), " & F ", reach(3), ")))");
      }).release();
  return *problem;
}

absl::StatusOr<std::unique_ptr<MissionPlanner>> CreateWith(const MissionPlannerOptions& options,
                                                           const common::Interrupt* stop = nullptr) {
  const Problem& p = GetProblem();
  return MissionPlanner::Create(p.scene, p.labeling, p.props, p.dfa, nullptr, options, stop);
}

// Create() stopped by `stop`, whose flag `cancel` is raised 5 ms in, while the fields are being built.
absl::StatusOr<std::unique_ptr<MissionPlanner>> CreateCancelledMidway(const MissionPlannerOptions& o,
                                                                      std::atomic<bool>& cancel,
                                                                      const common::Interrupt& stop) {
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    cancel.store(true);
  });
  auto planner = CreateWith(o, &stop);
  canceller.join();
  return planner;
}

scene::NodeIndex Start() { return static_cast<scene::NodeIndex>(GetProblem().scene.num_nodes() / 3); }

TEST(PrecomputeInterrupt, CancelledBeforeCreate) {
  std::atomic<bool> cancel{true};
  const common::Interrupt stop(&cancel, 0);
  auto planner = CreateWith(MissionPlannerOptions{}, &stop);
  ASSERT_EQ(planner.status().code(), absl::StatusCode::kCancelled) << planner.status();
  EXPECT_NE(planner.status().message().find("cancelled after 0 of"), std::string::npos) << planner.status();
  EXPECT_NE(planner.status().message().find("distance fields"), std::string::npos) << planner.status();
}

TEST(PrecomputeInterrupt, CancelledWhileFieldsAreBuiltThenALaterCreateSucceeds) {
  // Every thread count: the flag must reach each field thread.
  for (int threads : {1, 2}) {
    SCOPED_TRACE(absl::StrCat(threads, " field threads"));
    std::atomic<bool> cancel{false};
    MissionPlannerOptions o;
    o.field_threads = threads;
    o.ltl.threads = threads;
    const common::Interrupt stop(&cancel, 0);
    auto planner = CreateCancelledMidway(o, cancel, stop);
    ASSERT_EQ(planner.status().code(), absl::StatusCode::kCancelled) << planner.status();
    EXPECT_NE(planner.status().message().find("mission precomputation cancelled after "), std::string::npos)
        << planner.status();

    cancel.store(false);
    const common::Interrupt again_stop(&cancel, 0);  // the same flag, lowered: a new stop condition that has not fired
    auto again = CreateWith(o, &again_stop);
    ASSERT_TRUE(again.ok()) << again.status();
    PlanOptions po;
    auto outcome = (*again)->Plan(Start(), po, nullptr);
    ASSERT_TRUE(outcome.ok()) << outcome.status();
    const OracleResult oracle = (*again)->SolveWithOracle(Start());
    ASSERT_TRUE(oracle.feasible);
    EXPECT_EQ(outcome->status, search::SearchStatus::kOptimal);
    EXPECT_NEAR(outcome->best.cost, oracle.cost, 1e-9 * oracle.cost);
  }
}

TEST(PrecomputeInterrupt, CancelledCreateHandsItsHalfBuiltPlannerToTheCallerWhenAsked) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE(absl::StrCat(threads, " field threads"));
    std::atomic<bool> cancel{false};  // with `stop`, outlives `unfinished`: its field threads may still poll it
    const common::Interrupt stop(&cancel, 0);
    std::unique_ptr<MissionPlanner> unfinished;
    MissionPlannerOptions o;
    o.field_threads = threads;
    o.keep_unfinished = &unfinished;
    auto planner = CreateCancelledMidway(o, cancel, stop);
    ASSERT_EQ(planner.status().code(), absl::StatusCode::kCancelled) << planner.status();
    ASSERT_NE(unfinished, nullptr) << "the stopped precomputation was freed inside Create()";
    unfinished.reset();  // joins whatever field thread is still finishing, then frees
  }
  // A finished Create() has nothing unfinished to hand back.
  std::unique_ptr<MissionPlanner> unfinished;
  MissionPlannerOptions o;
  o.keep_unfinished = &unfinished;
  auto planner = CreateWith(o);
  ASSERT_TRUE(planner.ok()) << planner.status();
  EXPECT_EQ(unfinished, nullptr);
  EXPECT_NE(*planner, nullptr);
}

TEST(PrecomputeInterrupt, TinyTimeLimitIsDeadlineExceeded) {
  const common::Interrupt stop(nullptr, 1e-6);
  auto planner = CreateWith(MissionPlannerOptions{}, &stop);
  ASSERT_EQ(planner.status().code(), absl::StatusCode::kDeadlineExceeded) << planner.status();
  EXPECT_NE(planner.status().message().find("time limit after"), std::string::npos) << planner.status();
}

TEST(PrecomputeInterrupt, TimeLimitDuringHltlFields) {
  // Fields are lazy here, so the deadline falls in h_LTL's proposition fields or its per-state fields.
  MissionPlannerOptions o;
  o.precompute_fields = false;
  const common::Interrupt stop(nullptr, 0.003);
  auto planner = CreateWith(o, &stop);
  ASSERT_EQ(planner.status().code(), absl::StatusCode::kDeadlineExceeded) << planner.status();
}

TEST(PrecomputeInterrupt, LazyFieldsInsidePlanStopOnCancel) {
  MissionPlannerOptions o;
  o.precompute_fields = false;
  // No h_LTL tables: over exact ones a search runs the anchor alone and needs no jump field.
  o.ltl.product_fields_max_bytes = 0;
  auto planner = CreateWith(o);
  ASSERT_TRUE(planner.ok()) << planner.status();
  const size_t before = (*planner)->preprocess_stats().fields_computed;

  std::atomic<bool> cancel{true};
  const common::Interrupt stop(&cancel, 0);
  auto cancelled = (*planner)->Plan(Start(), PlanOptions{}, nullptr, &stop);
  ASSERT_TRUE(cancelled.ok()) << cancelled.status();
  EXPECT_EQ(cancelled->status, search::SearchStatus::kCancelled);
  // No jump field was finished (or kept half-done) under the raised flag.
  EXPECT_EQ((*planner)->preprocess_stats().fields_computed, before);

  PlanOptions search;
  search.walk_cost_to_go = false;  // a search, which computes the jump fields it needs
  auto outcome = (*planner)->Plan(Start(), search, nullptr);
  ASSERT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_GT((*planner)->preprocess_stats().fields_computed, before);
  const OracleResult oracle = (*planner)->SolveWithOracle(Start());
  ASSERT_TRUE(oracle.feasible);
  EXPECT_EQ(outcome->status, search::SearchStatus::kOptimal);
  EXPECT_NEAR(outcome->best.cost, oracle.cost, 1e-9 * oracle.cost);
}

TEST(PlanTables, PlanLeavesTheSearchTablesToTheCallerWhenAsked) {
  auto planner = CreateWith(MissionPlannerOptions{});
  ASSERT_TRUE(planner.ok()) << planner.status();
  search::SearchTables tables;
  PlanOptions po;
  po.keep_tables = &tables;
  po.walk_cost_to_go = false;  // a search (a walk keeps no tables)
  auto outcome = (*planner)->Plan(Start(), po, nullptr);
  ASSERT_TRUE(outcome.ok()) << outcome.status();
  ASSERT_EQ(outcome->status, search::SearchStatus::kOptimal);
  // What the search stored is still there after Plan() returned, as much as the search reported.
  EXPECT_EQ(tables.slots.size(), outcome->stats.states_stored);
  EXPECT_EQ(tables.MemoryBytes(), outcome->stats.memory_bytes);
  EXPECT_GT(tables.MemoryBytes(), 0u);
  tables.Release();
  EXPECT_EQ(tables.MemoryBytes(), 0u);
}

}  // namespace
}  // namespace sgplan::plan
