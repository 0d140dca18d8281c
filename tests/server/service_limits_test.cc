// Integration: a real sgplan-server under load — cancelling a long plan on a large generated scene mid-stream
// stops its planner (the process goes back to idle and serves the next call at once), a short client deadline
// ends a stream that has already delivered paths with DEADLINE_EXCEEDED, and admission control (--max-plans 2
// --max-queued-plans 14) serves 16 concurrent streams and refuses a 17th with RESOURCE_EXHAUSTED while health
// checks and ListScenes keep answering. Timing is made deterministic by gates: long plans whose state is
// observed through GetStats, not by sleeping.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "core/plan/mission_planner.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "core/scene/native_format.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewConnectedPlannerStub;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::ProcessCpuTicks;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::sgplan::testing::TempDir;
using ::sgplan::testing::WaitForStats;
using ::sgplan::testing::WaitUntilNoPlans;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
constexpr char kDemoFormula[] = "F(enter(room_20) & F reach(object_32))";

double OracleCost(const scene::SceneGraph& graph, const std::string& formula, scene::NodeIndex start) {
  ltl::FormulaStore store;
  absl::StatusOr<ltl::FormulaId> f = ltl::ParseFormula(ltl::Syntax::kInfix, formula, store);
  EXPECT_TRUE(f.ok()) << f.status();
  std::vector<std::string> propositions = store.Atoms(*f);
  absl::StatusOr<scene::Labeling> labeling = scene::ComputeLabeling(graph, propositions);
  EXPECT_TRUE(labeling.ok()) << labeling.status();
  absl::StatusOr<ltl::Dfa> dfa = ltl::BuildDfa(store, *f, propositions);
  EXPECT_TRUE(dfa.ok()) << dfa.status();
  auto planner = plan::MissionPlanner::Create(graph, *labeling, propositions, *dfa, nullptr);
  EXPECT_TRUE(planner.ok()) << planner.status();
  const plan::OracleResult oracle = (*planner)->SolveWithOracle(start);
  EXPECT_TRUE(oracle.feasible);
  return oracle.cost;
}

// Objects the long mission must reach, in any order (2^N automaton states).
constexpr size_t kLongMissionObjects = 10;

class ServiceLimitsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new TempDir();
    // A large building (about 3.6e5 nodes on 2 floors) and a mission over kLongMissionObjects objects spread
    // through it (1024 automaton states): the first path comes within milliseconds of the search's start, the
    // proven optimum only after seconds even with h_LTL's per-state product fields (they fit the states nearest
    // acceptance only), so a plan is reliably still running when the tests cancel it, let its deadline pass or
    // hold its slot. With 7 objects (128 states) the guided search proves the optimum within the 1.5 s deadline.
    absl::StatusOr<scene::SceneGraph> big =
        scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(300000, 2, /*seed=*/7));
    ASSERT_TRUE(big.ok()) << big.status();
    ASSERT_TRUE(scene::WriteSceneFile(*big, root_->path() + "/big.pb").ok());
    const auto& objects = big->objects();
    ASSERT_GE(objects.size(), 2 * kLongMissionObjects);
    long_formula_ = new std::string();
    for (size_t i = 0; i < kLongMissionObjects; ++i) {
      const scene::EntityIndex object = objects[(2 * i + 1) * objects.size() / (2 * kLongMissionObjects)];
      absl::StrAppend(long_formula_, i > 0 ? " & " : "", "F reach(object_", big->entity(object).id, ")");
    }
    absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
    ASSERT_TRUE(demo.ok()) << demo.status();
    demo_optimum_ = OracleCost(*demo, kDemoFormula, 0);

    server_ =
        new ServerProcess(kServer, {"--data-root", root_->path(), "--max-plans", "2", "--max-queued-plans", "14",
                                    // every stream here comes from 127.0.0.1: one client as far as the server knows
                                    "--max-plans-per-client", "0"});
    ASSERT_TRUE(server_->Start()) << server_->output();
    auto stub = NewPlannerStub(server_->address());
    v1::LoadSceneRequest load;
    load.set_scene_id("big");
    load.set_path("big.pb");
    auto context = ContextWithTimeout(std::chrono::seconds(300));
    v1::SceneInfo info;
    grpc::Status status = stub->LoadScene(context.get(), load, &info);
    ASSERT_TRUE(status.ok()) << status.error_message();
    load.set_scene_id("demo");
    *load.mutable_scene() = testing::DemoSceneMessage();
    context = ContextWithTimeout(std::chrono::seconds(60));
    status = stub->LoadScene(context.get(), load, &info);
    ASSERT_TRUE(status.ok()) << status.error_message();
    for (const auto& [scene_id, mission_id, formula] : {std::make_tuple("big", "long", *long_formula_),
                                                        std::make_tuple("demo", "demo-1", std::string(kDemoFormula))}) {
      v1::CompileMissionRequest compile;
      compile.set_scene_id(scene_id);
      compile.set_mission_id(mission_id);
      compile.set_formula(formula);
      context = ContextWithTimeout(std::chrono::seconds(60));
      v1::Mission mission;
      status = stub->CompileMission(context.get(), compile, &mission);
      ASSERT_TRUE(status.ok()) << formula << ": " << status.error_message();
    }
  }
  static void TearDownTestSuite() {
    delete server_;
    delete root_;
    delete long_formula_;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }

  static v1::PlanRequest LongPlan() {
    v1::PlanRequest request;
    request.set_scene_id("big");
    request.set_mission_id("long");
    request.set_start_node(0);
    request.set_config(v1::ALL);
    return request;
  }
  static v1::PlanRequest DemoPlan() {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("demo-1");
    request.set_start_node(0);
    return request;
  }

  // Compiles the long mission again under `mission_id` (a fresh planner pool: the next plan is cold).
  std::string CompileLongMission(const std::string& mission_id) {
    v1::CompileMissionRequest compile;
    compile.set_scene_id("big");
    compile.set_mission_id(mission_id);
    compile.set_formula(*long_formula_);
    auto context = ContextWithTimeout(std::chrono::seconds(60));
    v1::Mission mission;
    const grpc::Status status = stub_->CompileMission(context.get(), compile, &mission);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return mission_id;
  }

  v1::ServerStats Stats() {
    auto context = ContextWithTimeout(std::chrono::seconds(10));
    v1::ServerStats stats;
    const grpc::Status status = stub_->GetStats(context.get(), v1::GetStatsRequest(), &stats);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return stats;
  }
  // Waits (up to 3 s) for GetStats to report a plan freed later than `freed_before`, then expects that free to
  // come no earlier than the plan's stop: a stopped plan gives its slot back first and its memory after.
  void ExpectFreedAfterStopped(double freed_before, const std::string& what) {
    ASSERT_TRUE(WaitForStats(
        *stub_, [&](const v1::ServerStats& s) { return s.last_plan_freed_unix_s() > freed_before; },
        std::chrono::seconds(3)))
        << what << "'s memory was never freed";
    const v1::ServerStats after = Stats();
    EXPECT_GT(after.last_plan_stopped_unix_s(), 0) << what;
    EXPECT_GE(after.last_plan_freed_unix_s(), after.last_plan_stopped_unix_s()) << what;
  }
  // The server's CPU time over a one-second pause, in clock ticks.
  long CpuTicksOverOneSecond() {
    const long before = ProcessCpuTicks(server_->pid());
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const long after = ProcessCpuTicks(server_->pid());
    EXPECT_GE(before, 0);
    return after - before;
  }
  // Expects the server to go idle (under a tenth of a core over one second) within `windows` consecutive
  // one-second windows: a planner still running uses a whole core in every window, while releasing a stopped
  // plan's large tables may take a fraction of the first one.
  void ExpectIdleWithin(int windows, const std::string& what) {
    std::string seen;
    for (int i = 0; i < windows; ++i) {
      const long ticks = CpuTicksOverOneSecond();
      absl::StrAppend(&seen, i > 0 ? ", " : "", ticks);
      if (ticks < sysconf(_SC_CLK_TCK) / 10) return;
    }
    ADD_FAILURE() << what << ": the server never idled; CPU ticks per second: " << seen;
  }
  // The Plan log line of the next plan on `mission_id` after `offset` in the server's output (waits up to 3 s:
  // the line is written once the plan has let go of everything); "" when none came.
  static std::string NextPlanLogLine(const std::string& mission_id, size_t offset) {
    const auto until = Clock::now() + std::chrono::seconds(3);
    while (true) {
      const std::string& out = server_->output();
      for (size_t at = out.find("method=Plan ", offset); at != std::string::npos;
           at = out.find("method=Plan ", at + 1)) {
        const size_t begin = out.rfind('\n', at) == std::string::npos ? 0 : out.rfind('\n', at) + 1;
        const size_t end = out.find('\n', at);
        if (end == std::string::npos) break;
        const std::string line = out.substr(begin, end - begin);
        if (line.find(" mission=" + mission_id + " ") != std::string::npos) return line;
      }
      if (Clock::now() > until) return "";
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void ExpectDemoOptimal(const PlanRun& run, const std::string& what) {
    ASSERT_TRUE(run.status.ok()) << what << ": " << run.status.error_message();
    ASSERT_GE(run.updates.size(), 2u) << what;
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << what;
    EXPECT_NEAR(run.updates.back().cost(), demo_optimum_, 1e-6 * demo_optimum_) << what;
  }

  static TempDir* root_;
  static std::string* long_formula_;
  static double demo_optimum_;
  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

TempDir* ServiceLimitsTest::root_ = nullptr;
std::string* ServiceLimitsTest::long_formula_ = nullptr;
double ServiceLimitsTest::demo_optimum_ = 0;
ServerProcess* ServiceLimitsTest::server_ = nullptr;

TEST_F(ServiceLimitsTest, CancellingMidStreamStopsThePlannerAndTheNextCallIsServedAtOnce) {
  const double freed_before = Stats().last_plan_freed_unix_s();
  Clock::time_point cancelled_at;
  const PlanRun run = RunPlan(*stub_, LongPlan(), std::chrono::seconds(300),
                              [&](const v1::PlanUpdate& update, grpc::ClientContext& context) {
                                if (update.status() == v1::IMPROVED && cancelled_at == Clock::time_point()) {
                                  cancelled_at = Clock::now();
                                  context.TryCancel();
                                }
                              });
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::CANCELLED) << run.status.error_message();
  ASSERT_GE(run.updates.size(), 1u);
  EXPECT_EQ(run.updates.front().status(), v1::IMPROVED);
  EXPECT_FALSE(run.updates.front().path().empty());

  // The server's planner notices within a fraction of a second and gives its slot back.
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 0; }, std::chrono::seconds(3)))
      << "the cancelled plan still holds its slot";
  EXPECT_LT(Clock::now() - cancelled_at, std::chrono::seconds(3));
  // Its search's tables were freed after the slot went back, not while the slot was held.
  ASSERT_NO_FATAL_FAILURE(ExpectFreedAfterStopped(freed_before, "the cancelled plan"));
  ExpectIdleWithin(3, "after the cancellation");

  const PlanRun next = RunPlan(*stub_, DemoPlan(), std::chrono::seconds(30));
  ExpectDemoOptimal(next, "the call after the cancellation");
  EXPECT_LT(next.first_update, std::chrono::seconds(5));
}

TEST_F(ServiceLimitsTest, ShortDeadlineEndsWithDeadlineExceededAfterPathsStreamed) {
  // A first plan, cancelled at its first path, leaves a precomputed planner in the pool: the deadline below
  // then measures the search, not the per-mission precomputation (seconds on a loaded machine).
  const size_t warm_offset = server_->output().size();
  const PlanRun warm = RunPlan(*stub_, LongPlan(), std::chrono::seconds(300),
                               [](const v1::PlanUpdate&, grpc::ClientContext& context) { context.TryCancel(); });
  ASSERT_EQ(warm.status.error_code(), grpc::StatusCode::CANCELLED) << warm.status.error_message();
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 0; }, std::chrono::seconds(3)));

  // The warm plan logs once it let go of everything, after its slot: read past its line first.
  const std::string warm_line = NextPlanLogLine("long", warm_offset);
  ASSERT_FALSE(warm_line.empty()) << "the warm plan was never logged";
  const size_t log_offset = server_->output().find(warm_line, warm_offset) + warm_line.size();
  const PlanRun run = RunPlan(*stub_, LongPlan(), std::chrono::milliseconds(1500));
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << run.status.error_message();
  ASSERT_GE(run.updates.size(), 1u) << "no path arrived within the deadline";
  std::printf("first path after %lld ms, %zu updates before the deadline\n",
              static_cast<long long>(run.first_update.count()), run.updates.size());
  for (const v1::PlanUpdate& update : run.updates) {
    EXPECT_EQ(update.status(), v1::IMPROVED);
    EXPECT_FALSE(update.path().empty());
  }
  EXPECT_LT(run.duration, std::chrono::seconds(4));
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 0; }, std::chrono::seconds(3)))
      << "the expired plan still holds its slot";
  // The planner was given the deadline and stopped at it on its own clock (TIME_LIMIT), not when the call's
  // cancellation reached it (CANCELLED); the call still ends DEADLINE_EXCEEDED, and its stop time is logged.
  const std::string line = NextPlanLogLine("long", log_offset);
  EXPECT_THAT(line, HasSubstr(" outcome=TIME_LIMIT ")) << line;
  EXPECT_THAT(line, HasSubstr(" code=DEADLINE_EXCEEDED ")) << line;
  EXPECT_THAT(line, ::testing::Not(HasSubstr(" stop_ms=\"\" "))) << line;
  ExpectIdleWithin(3, "after the deadline");
}

TEST_F(ServiceLimitsTest, TimeLimitEndsWithTheBestPathSoFar) {
  // A cold planner spends its first seconds on lazily computed distance fields, which count against the time
  // limit; warm the pool first so that the limit bounds the search.
  const PlanRun warm = RunPlan(*stub_, LongPlan(), std::chrono::seconds(300),
                               [](const v1::PlanUpdate&, grpc::ClientContext& context) { context.TryCancel(); });
  ASSERT_EQ(warm.status.error_code(), grpc::StatusCode::CANCELLED) << warm.status.error_message();
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 0; }, std::chrono::seconds(3)));

  v1::PlanRequest request = LongPlan();
  request.set_time_limit_s(1.0);
  const PlanRun run = RunPlan(*stub_, request, std::chrono::seconds(300));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  ASSERT_GE(run.updates.size(), 2u) << "only " << v1::PlanStatus_Name(run.updates[0].status()) << ": "
                                    << run.updates[0].message() << " after " << run.updates[0].search_s()
                                    << " s of search, " << run.updates[0].preprocessing_s() << " s preprocessing";
  const v1::PlanUpdate& last = run.updates.back();
  EXPECT_EQ(last.status(), v1::TIME_LIMIT) << last.message();
  EXPECT_FALSE(last.path().empty());
  EXPECT_GT(last.suboptimality_bound(), 1.0);  // not proven optimal
  EXPECT_LE(last.cost(), run.updates.front().cost());
  EXPECT_GE(last.search_s(), 1.0);
  EXPECT_LT(last.search_s(), 3.0);
  EXPECT_EQ(last.preprocessing_s(), run.updates.front().preprocessing_s());

  // A limit too short for any solution: the final update says so instead of ending bare.
  request.set_time_limit_s(1e-6);
  const PlanRun bare = RunPlan(*stub_, request, std::chrono::seconds(60));
  ASSERT_TRUE(bare.status.ok()) << bare.status.error_message();
  ASSERT_FALSE(bare.updates.empty());
  EXPECT_EQ(bare.updates.back().status(), v1::TIME_LIMIT);
  std::printf("time limit 1e-6 s: %zu updates, final message '%s'\n", bare.updates.size(),
              bare.updates.back().message().c_str());
  if (bare.updates.back().path().empty()) {
    EXPECT_THAT(bare.updates.back().message(), HasSubstr("no solution within the time limit"));
    EXPECT_THAT(bare.updates.back().message(), HasSubstr("PlanRequest.time_limit_s"));
  } else {
    EXPECT_GT(bare.updates.back().suboptimality_bound(), 1.0);
  }
}

TEST_F(ServiceLimitsTest, CancelDuringThePrecomputationEndsCancelledAndTheNextPlanBuildsAgain) {
  // A mission compiled under a new id has no planner yet: its first plan spends seconds on the precomputation.
  const std::string mission_id = CompileLongMission("long-cold-cancel");
  const double freed_before = Stats().last_plan_freed_unix_s();
  v1::PlanRequest request = LongPlan();
  request.set_mission_id(mission_id);
  Clock::time_point cancelled_at;
  std::atomic<bool> cancel_now{false};
  std::thread canceller;
  const PlanRun run = [&] {
    auto context = ContextWithTimeout(std::chrono::seconds(300));
    canceller = std::thread([&, raw = context.get()] {
      ASSERT_TRUE(WaitForStats(
          *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 1; }, std::chrono::seconds(30)));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));  // well inside the precomputation
      cancelled_at = Clock::now();
      cancel_now.store(true);
      raw->TryCancel();
    });
    PlanRun out;
    auto reader = stub_->Plan(context.get(), request);
    v1::PlanUpdate update;
    while (reader->Read(&update)) out.updates.push_back(update);
    out.status = reader->Finish();
    canceller.join();
    return out;
  }();
  ASSERT_TRUE(cancel_now.load());
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::CANCELLED) << run.status.error_message();
  EXPECT_TRUE(run.updates.empty()) << "a path came before the precomputation could have finished";
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 0; }, std::chrono::seconds(2)))
      << "the cancelled precomputation still holds its slot";
  std::printf("slot free %lld ms after the cancel during the precomputation\n",
              static_cast<long long>(
                  std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - cancelled_at).count()));
  // Its half-built planner was freed after the slot went back, not while the slot was held.
  ASSERT_NO_FATAL_FAILURE(ExpectFreedAfterStopped(freed_before, "the cancelled precomputation"));
  ExpectIdleWithin(3, "after the cancelled precomputation");

  // Nothing half-built was kept: the next plan precomputes again and streams paths.
  const PlanRun next = RunPlan(*stub_, request, std::chrono::seconds(300),
                               [](const v1::PlanUpdate&, grpc::ClientContext& context) { context.TryCancel(); });
  EXPECT_EQ(next.status.error_code(), grpc::StatusCode::CANCELLED) << next.status.error_message();
  ASSERT_GE(next.updates.size(), 1u);
  EXPECT_EQ(next.updates.front().status(), v1::IMPROVED);
  EXPECT_GT(next.updates.front().preprocessing_s(), 0.2);
}

TEST_F(ServiceLimitsTest, TimeLimitDuringThePrecomputationEndsTimeLimitWithAHint) {
  const std::string mission_id = CompileLongMission("long-cold-limit");
  v1::PlanRequest request = LongPlan();
  request.set_mission_id(mission_id);
  request.set_time_limit_s(0.1);
  const PlanRun run = RunPlan(*stub_, request, std::chrono::seconds(60));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.updates.size(), 1u);
  EXPECT_EQ(run.updates.back().status(), v1::TIME_LIMIT);
  EXPECT_TRUE(run.updates.back().path().empty());
  EXPECT_THAT(run.updates.back().message(), HasSubstr("precomputation did not finish"));
  EXPECT_THAT(run.updates.back().message(), HasSubstr("PlanRequest.time_limit_s"));
  EXPECT_LT(run.duration, std::chrono::seconds(2));
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 0; }, std::chrono::seconds(2)));
}

TEST_F(ServiceLimitsTest, SigtermDuringAPlanEndsTheStreamAndExitsPromptly) {
  ServerProcess server(kServer, {"--data-root", root_->path()});
  ASSERT_TRUE(server.Start()) << server.output();
  auto stub = NewPlannerStub(server.address());
  v1::LoadSceneRequest load;
  load.set_scene_id("big");
  load.set_path("big.pb");
  auto context = ContextWithTimeout(std::chrono::seconds(300));
  v1::SceneInfo info;
  grpc::Status status = stub->LoadScene(context.get(), load, &info);
  ASSERT_TRUE(status.ok()) << status.error_message();
  v1::CompileMissionRequest compile;
  compile.set_scene_id("big");
  compile.set_mission_id("long");
  compile.set_formula(*long_formula_);
  context = ContextWithTimeout(std::chrono::seconds(60));
  v1::Mission mission;
  status = stub->CompileMission(context.get(), compile, &mission);
  ASSERT_TRUE(status.ok()) << status.error_message();

  testing::ProcessExit exit;
  const PlanRun run =
      RunPlan(*stub, LongPlan(), std::chrono::seconds(300), [&](const v1::PlanUpdate& update, grpc::ClientContext&) {
        if (update.status() == v1::IMPROVED && !exit.exited && exit.waited.count() == 0) {
          exit = server.Stop(SIGTERM, std::chrono::seconds(10));
        }
      });
  EXPECT_TRUE(exit.exited) << server.output();
  EXPECT_EQ(exit.exit_code, 0) << server.output();
  EXPECT_LT(exit.waited, std::chrono::seconds(3)) << "the running plan held up the shutdown";
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::UNAVAILABLE) << run.status.error_message();
  ASSERT_GE(run.updates.size(), 1u);
  EXPECT_NE(run.updates.back().status(), v1::OPTIMAL);
}

TEST_F(ServiceLimitsTest, SixteenStreamsAreServedAndASeventeenthIsRefused) {
  // Gates: two long plans take both running slots.
  std::vector<std::future<PlanRun>> gates;
  std::atomic<bool> release{false};
  for (int i = 0; i < 2; ++i) {
    gates.push_back(std::async(std::launch::async, [&release] {
      auto stub = NewPlannerStub(server_->address());
      std::unique_ptr<grpc::ClientContext> context = ContextWithTimeout(std::chrono::seconds(300));
      PlanRun run;
      auto reader = stub->Plan(context.get(), LongPlan());
      v1::PlanUpdate update;
      while (reader->Read(&update)) {
        run.updates.push_back(update);
        if (update.status() == v1::IMPROVED && run.updates.size() == 1) {
          // Hold the slot until the test has checked the full queue (the plan itself runs for many seconds more).
          const auto until = Clock::now() + std::chrono::seconds(120);
          while (!release.load() && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
          context->TryCancel();
        }
      }
      run.status = reader->Finish();
      return run;
    }));
  }
  ASSERT_TRUE(WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 2; }, std::chrono::seconds(60)));

  // Fourteen demo plans queue behind them.
  std::vector<std::future<PlanRun>> queued;
  for (int i = 0; i < 14; ++i) {
    queued.push_back(std::async(std::launch::async, [] {
      auto stub = NewPlannerStub(server_->address());
      return RunPlan(*stub, DemoPlan(), std::chrono::seconds(300));
    }));
  }
  const bool full = WaitForStats(
      *stub_, [](const v1::ServerStats& s) { return s.plans_running() == 2 && s.plans_queued() == 14; },
      std::chrono::seconds(30));
  EXPECT_TRUE(full) << "running " << Stats().plans_running() << ", queued " << Stats().plans_queued();

  // The seventeenth is refused at once, naming the limits; it is counted as refused, not as started.
  const v1::ServerStats before = Stats();
  const PlanRun refused = RunPlan(*stub_, DemoPlan(), std::chrono::seconds(10));
  const v1::ServerStats after = Stats();
  EXPECT_EQ(after.plans_refused(), before.plans_refused() + 1);
  EXPECT_EQ(after.plans_started(), before.plans_started());
  EXPECT_EQ(after.plans_finished(), before.plans_finished());
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(), HasSubstr("--max-queued-plans 14"));
  EXPECT_TRUE(refused.updates.empty());
  EXPECT_LT(refused.duration, std::chrono::seconds(5));

  // Health and ListScenes answer while the slots and the queue are full.
  {
    auto health =
        grpc::health::v1::Health::NewStub(grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials()));
    auto context = ContextWithTimeout(std::chrono::seconds(2));
    grpc::health::v1::HealthCheckResponse response;
    const grpc::Status status = health->Check(context.get(), grpc::health::v1::HealthCheckRequest(), &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
    context = ContextWithTimeout(std::chrono::seconds(2));
    v1::ListScenesResponse scenes;
    EXPECT_TRUE(stub_->ListScenes(context.get(), v1::ListScenesRequest(), &scenes).ok());
    EXPECT_EQ(scenes.scenes_size(), 2);
  }

  // Release the gates: they end CANCELLED, and every queued plan runs to the optimum.
  release.store(true);
  for (auto& gate : gates) {
    const PlanRun run = gate.get();
    EXPECT_EQ(run.status.error_code(), grpc::StatusCode::CANCELLED) << run.status.error_message();
    EXPECT_GE(run.updates.size(), 1u);
  }
  for (size_t i = 0; i < queued.size(); ++i) ExpectDemoOptimal(queued[i].get(), absl::StrCat("queued plan ", i));
  EXPECT_TRUE(WaitUntilNoPlans(*stub_, std::chrono::seconds(5)));
}

TEST_F(ServiceLimitsTest, SixteenConcurrentDemoStreamsAllEndOptimal) {
  std::vector<std::future<PlanRun>> runs;
  for (int i = 0; i < 16; ++i) {
    runs.push_back(std::async(std::launch::async, [] {
      auto stub = NewConnectedPlannerStub(server_->address());
      return RunPlan(*stub, DemoPlan(), std::chrono::seconds(300));
    }));
  }
  auto context = ContextWithTimeout(std::chrono::seconds(2));
  v1::ListScenesResponse scenes;
  EXPECT_TRUE(stub_->ListScenes(context.get(), v1::ListScenesRequest(), &scenes).ok());
  for (size_t i = 0; i < runs.size(); ++i) ExpectDemoOptimal(runs[i].get(), absl::StrCat("stream ", i));
  const v1::ServerStats stats = Stats();
  EXPECT_EQ(stats.plans_running(), 0u);
  EXPECT_EQ(stats.plans_queued(), 0u);
}

}  // namespace
}  // namespace sgplan
