// Integration: missions' planners and tables are bounded by --planner-memory-budget-bytes. A real sgplan-server (under
// an 8 GiB address-space cap) plans many distinct missions to their optimum on a generated scene: the planner memory
// and mission tables GetStats reports stay within the budget after every plan, the server's resident size grows by
// about the budget (not by a planner per mission), GetStats and the log show the evictions, and an evicted mission
// plans again to the same optimum. A budget below one planner still lets every plan run (a planner in use is never
// freed). Once no idle planner is left, idle missions are dropped: Plan on one is NOT_FOUND saying so, and
// compiling it again plans to the same optimum.
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/support/sanitized_build.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::sgplan::testing::TempDir;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
// The sanitizers' shadow memory and ASan's quarantine of freed blocks make the resident size say nothing of
// what the server holds; the accounted figures still do.
constexpr bool kSanitized = ::sgplan::testing::kSanitizedBuild;
// Room for two or three planners of the missions below (over 10 MB each: 7 tables of 1.6 MB).
constexpr uint64_t kBudget = uint64_t{40} << 20;
constexpr int kMissions = 12;

// Resident set of `pid` in bytes (VmRSS), -1 when unreadable.
int64_t ResidentBytes(pid_t pid) {
  std::ifstream status(absl::StrCat("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  }
  return -1;
}

class PlannerEvictionTest : public ::testing::Test {
 protected:
  void StartServer(uint64_t budget) {
    // About 2e5 nodes: a planner holds over 10 MB, so a dozen missions are several budgets' worth.
    absl::StatusOr<scene::SceneGraph> scene =
        scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(200000, 1, /*seed=*/11));
    ASSERT_TRUE(scene.ok()) << scene.status();
    ASSERT_TRUE(scene::WriteSceneFile(*scene, root_.path() + "/scene.pb").ok());
    for (scene::EntityIndex object : scene->objects()) object_ids_.push_back(scene->entity(object).id);
    ASSERT_GT(object_ids_.size(), static_cast<size_t>(2 * kMissions));
    std::vector<std::string> args = {
        "--listen", "127.0.0.1:0", "--data-root", root_.path(), "--planner-memory-budget-bytes", absl::StrCat(budget)};
    std::vector<std::string> capped = {"--as=8589934592", kServer};  // 8 GiB: a runaway is bad_alloc, not swap
    capped.insert(capped.end(), args.begin(), args.end());
    server_ = kSanitized ? std::make_unique<ServerProcess>(kServer, args)
                         : std::make_unique<ServerProcess>("/usr/bin/prlimit", capped);
    ASSERT_TRUE(server_->Start()) << server_->output();
    stub_ = NewPlannerStub(server_->address());
    v1::LoadSceneRequest load;
    load.set_scene_id("big");
    load.set_path("scene.pb");
    v1::SceneInfo info;
    const grpc::Status status = stub_->LoadScene(ContextWithTimeout(std::chrono::seconds(120)).get(), load, &info);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  // Mission i: reach three objects in any order, two of them its own: 8 automaton states, so 7 tables.
  void CompileMission(int i) {
    v1::CompileMissionRequest request;
    request.set_scene_id("big");
    request.set_mission_id(absl::StrCat("m", i));
    request.set_formula(absl::StrCat("F reach(object_", object_ids_[i], ") & F reach(object_",
                                     object_ids_[kMissions + i], ") & F reach(object_", object_ids_.back(), ")"));
    v1::Mission mission;
    const grpc::Status status =
        stub_->CompileMission(ContextWithTimeout(std::chrono::seconds(60)).get(), request, &mission);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }

  double PlanToOptimum(int i) {
    v1::PlanRequest request;
    request.set_scene_id("big");
    request.set_mission_id(absl::StrCat("m", i));
    request.set_start_node(0);
    const PlanRun run = RunPlan(*stub_, request, std::chrono::seconds(120));
    EXPECT_TRUE(run.status.ok()) << run.status.error_message();
    if (run.updates.empty()) return -1;
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << "mission " << i;
    return run.updates.back().cost();
  }

  v1::ServerStats Stats() {
    v1::ServerStats stats;
    EXPECT_TRUE(
        stub_->GetStats(ContextWithTimeout(std::chrono::seconds(10)).get(), v1::GetStatsRequest(), &stats).ok());
    return stats;
  }

  TempDir root_;
  std::vector<uint64_t> object_ids_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

TEST_F(PlannerEvictionTest, ManyMissionsStayWithinTheBudgetAndEvictedOnesPlanTheSame) {
  StartServer(kBudget);
  std::vector<double> optimum(kMissions);
  CompileMission(0);
  optimum[0] = PlanToOptimum(0);
  const uint64_t one_planner = Stats().planner_memory_bytes();
  ASSERT_GT(one_planner, 0u);
  ASSERT_GT(one_planner * kMissions, 3 * kBudget) << "planners too small for the test to tell anything";
  const int64_t resident_after_first = ResidentBytes(server_->pid());
  for (int i = 1; i < kMissions; ++i) {
    CompileMission(i);
    optimum[i] = PlanToOptimum(i);
    const v1::ServerStats stats = Stats();
    EXPECT_LE(stats.planner_memory_bytes() + stats.mission_memory_bytes(), kBudget) << "after mission " << i;
    EXPECT_EQ(stats.missions_compiled(), static_cast<uint32_t>(i + 1));
    EXPECT_EQ(stats.planners_in_use(), 0u);
  }
  const int64_t growth = ResidentBytes(server_->pid()) - resident_after_first;
  const v1::ServerStats stats = Stats();
  EXPECT_EQ(stats.planner_memory_budget_bytes(), kBudget);
  EXPECT_GE(stats.planners_evicted(), static_cast<uint64_t>(kMissions) - kBudget / one_planner - 1);
  EXPECT_GE(stats.planner_bytes_evicted(), stats.planners_evicted() * one_planner / 2);
  // Kept planners grow it by at most the budget; the rest is the missions' own tables and allocator slack —
  // far from the kMissions planners it kept before.
  if (!kSanitized) {
    EXPECT_LT(growth, static_cast<int64_t>(kBudget + one_planner * kMissions / 3))
        << "one planner " << one_planner << " bytes; resident growth " << growth;
  }
  EXPECT_TRUE(server_->WaitForOutput("msg=\"planner evicted\"")) << server_->output();
  // Mission 0's planner went first; planning it again rebuilds it, to the same optimum.
  EXPECT_EQ(PlanToOptimum(0), optimum[0]);
  EXPECT_GT(Stats().planners_evicted(), stats.planners_evicted() - 1);
}

TEST_F(PlannerEvictionTest, BudgetBelowOnePlannerStillPlansEveryMission) {
  StartServer(0);
  for (int i = 0; i < 3; ++i) {
    CompileMission(i);
    const double first = PlanToOptimum(i);
    EXPECT_GT(first, 0);
    EXPECT_EQ(PlanToOptimum(i), first);  // rebuilt: nothing is kept idle
  }
  const v1::ServerStats stats = Stats();
  EXPECT_EQ(stats.planner_memory_bytes(), 0u);
  EXPECT_EQ(stats.planners_idle(), 0u);
  EXPECT_EQ(stats.planners_evicted(), 6u);
}

TEST_F(PlannerEvictionTest, DroppedMissionIsNotFoundSayingSoUntilCompiledAgain) {
  StartServer(0);  // no room at all: each new mission drops every idle one
  CompileMission(0);
  const double optimum = PlanToOptimum(0);
  CompileMission(1);
  v1::PlanRequest request;
  request.set_scene_id("big");
  request.set_mission_id("m0");
  request.set_start_node(0);
  const PlanRun dropped = RunPlan(*stub_, request, std::chrono::seconds(30));
  EXPECT_EQ(dropped.status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(dropped.status.error_message(), HasSubstr("was dropped"));
  EXPECT_THAT(dropped.status.error_message(), HasSubstr("--planner-memory-budget-bytes"));
  v1::ServerStats stats = Stats();
  EXPECT_EQ(stats.missions_compiled(), 1u);
  EXPECT_GE(stats.missions_evicted(), 1u);
  EXPECT_GT(stats.mission_bytes_evicted(), 0u);
  EXPECT_TRUE(server_->WaitForOutput("msg=\"mission evicted\"")) << server_->output();
  CompileMission(0);
  EXPECT_EQ(PlanToOptimum(0), optimum);
}

}  // namespace
}  // namespace sgplan
