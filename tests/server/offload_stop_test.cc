// Integration: work offloaded to the worker pool stops with its call. A real sgplan-server (two worker threads,
// under an 8 GiB address-space cap) is given CompileMission calls whose automaton has 2^20 states (a minute of
// work unstopped): each ends DEADLINE_EXCEEDED or CANCELLED within a bound of its deadline or cancellation, the
// server stops spending CPU on it, its worker serves the next call at once and the demo still plans to its
// optimum. Eight such calls with short deadlines leave every worker free within a second of the deadlines; a
// state limit refuses such an automaton while it is built; a 200 KB reference HOA with 1000-term labels is
// imported in well under its deadline; SIGTERM with such work in flight exits 0 within 2 s.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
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
#include "tests/support/sanitized_build.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::ProcessCpuTicks;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
constexpr char kDemoFormula[] = "F(enter(room_20) & F reach(object_32))";
// Where a crash means std::bad_alloc, not swapping: as in the probes of hostile requests. Not under the
// sanitizers, whose shadow memory reserves far more address space; their slowdown stretches the time bounds.
constexpr bool kSanitized = ::sgplan::testing::kSanitizedBuild;
constexpr char kAddressSpaceCap[] = "--as=8589934592";
constexpr double kSlowdown = kSanitized ? 5.0 : 1.0;

// A time bound in seconds, stretched under the sanitizers.
double Bound(double seconds) { return seconds * kSlowdown; }

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double DemoOptimum(const scene::SceneGraph& graph) {
  ltl::FormulaStore store;
  absl::StatusOr<ltl::FormulaId> f = ltl::ParseFormula(ltl::Syntax::kInfix, kDemoFormula, store);
  EXPECT_TRUE(f.ok()) << f.status();
  std::vector<std::string> propositions = store.Atoms(*f);
  absl::StatusOr<scene::Labeling> labeling = scene::ComputeLabeling(graph, propositions);
  absl::StatusOr<ltl::Dfa> dfa = ltl::BuildDfa(store, *f, propositions);
  EXPECT_TRUE(labeling.ok() && dfa.ok());
  auto planner = plan::MissionPlanner::Create(graph, *labeling, propositions, *dfa, nullptr);
  EXPECT_TRUE(planner.ok()) << planner.status();
  return (*planner)->SolveWithOracle(0).cost;
}

// "F reach(o1) & ... & F reach(o20)" over 20 of the demo's objects: 2^20 automaton states.
std::string HeavyFormula(const scene::SceneGraph& graph) {
  std::string text;
  for (size_t i = 0; i < 20; ++i) {
    absl::StrAppend(&text, i > 0 ? " & " : "", "F reach(object_", graph.entity(graph.objects()[i]).id, ")");
  }
  return text;
}

// 16 APs, `edges` self-loops on state 0 labelled by `terms`-literal conjunctions (about 5 bytes a literal).
std::string HeavyHoa(int edges, int terms) {
  std::string text = "HOA: v1\nStates: 1\nStart: 0\nAP: 16";
  for (int p = 0; p < 16; ++p) absl::StrAppend(&text, " \"p", p, "\"");
  text += "\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n";
  for (int e = 0; e < edges; ++e) {
    text += "[";
    for (int t = 0; t < terms; ++t) absl::StrAppend(&text, t > 0 ? " & " : "", (e >> (t % 7)) & 1 ? "!" : "", t % 16);
    text += "] 0\n";
  }
  return text + "--END--\n";
}

class OffloadStopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
    ASSERT_TRUE(demo.ok()) << demo.status();
    ASSERT_GE(demo->objects().size(), 20u);
    heavy_formula_ = new std::string(HeavyFormula(*demo));
    demo_optimum_ = DemoOptimum(*demo);
    server_ = StartServer({});
    ASSERT_NE(server_, nullptr);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete heavy_formula_;
  }

  // A server with two workers under the address-space cap, the demo loaded and its mission compiled.
  static ServerProcess* StartServer(std::vector<std::string> extra) {
    // --listen given here: ServerProcess would put its own right after the binary, i.e. among prlimit's options.
    std::vector<std::string> args = {"--listen", "127.0.0.1:0", "--worker-threads", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<std::string> capped = {kAddressSpaceCap, kServer};
    capped.insert(capped.end(), args.begin(), args.end());
    auto* server = kSanitized ? new ServerProcess(kServer, args) : new ServerProcess("/usr/bin/prlimit", capped);
    if (!server->Start()) {
      ADD_FAILURE() << server->output();
      delete server;
      return nullptr;
    }
    auto stub = NewPlannerStub(server->address());
    v1::LoadSceneRequest load;
    load.set_scene_id("demo");
    *load.mutable_scene() = testing::DemoSceneMessage();
    v1::SceneInfo info;
    grpc::Status status = stub->LoadScene(ContextWithTimeout(std::chrono::seconds(60)).get(), load, &info);
    EXPECT_TRUE(status.ok()) << status.error_message();
    EXPECT_TRUE(Compile(*stub, "demo-1", kDemoFormula, std::chrono::seconds(60)).ok());
    return server;
  }

  static grpc::Status Compile(v1::ScenePlanner::Stub& stub, const std::string& mission_id, const std::string& formula,
                              milliseconds timeout, grpc::ClientContext* context = nullptr) {
    v1::CompileMissionRequest request;
    request.set_scene_id("demo");
    request.set_mission_id(mission_id);
    request.set_formula(formula);
    v1::Mission mission;
    auto own = ContextWithTimeout(timeout);
    return stub.CompileMission(context != nullptr ? context : own.get(), request, &mission);
  }

  // A quick call served at once: both workers are free.
  static void ExpectWorkersFree(v1::ScenePlanner::Stub& stub, const std::string& what) {
    const auto start = Clock::now();
    std::vector<std::thread> calls;
    std::atomic<int> ok{0};
    for (int i = 0; i < 2; ++i) {
      calls.emplace_back([&stub, &ok, i] {
        ok += Compile(stub, absl::StrCat("quick-", i), kDemoFormula, std::chrono::seconds(5)).ok() ? 1 : 0;
      });
    }
    for (auto& c : calls) c.join();
    EXPECT_EQ(ok.load(), 2) << what;
    EXPECT_LT(Seconds(Clock::now() - start), Bound(0.5)) << what << ": a worker was still busy";
  }

  void ExpectDemoPlansOptimally(const std::string& what) {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("demo-1");
    request.set_start_node(0);
    const PlanRun run = RunPlan(*stub_, request, std::chrono::seconds(30));
    ASSERT_TRUE(run.status.ok()) << what << ": " << run.status.error_message();
    ASSERT_FALSE(run.updates.empty()) << what;
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << what;
    EXPECT_NEAR(run.updates.back().cost(), demo_optimum_, 1e-6 * demo_optimum_) << what;
  }

  // The server's CPU seconds over `window`.
  static double CpuSecondsOver(milliseconds window) {
    const long before = ProcessCpuTicks(server_->pid());
    std::this_thread::sleep_for(window);
    return static_cast<double>(ProcessCpuTicks(server_->pid()) - before) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }

  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }

  static ServerProcess* server_;
  static std::string* heavy_formula_;
  static double demo_optimum_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

ServerProcess* OffloadStopTest::server_ = nullptr;
std::string* OffloadStopTest::heavy_formula_ = nullptr;
double OffloadStopTest::demo_optimum_ = 0;

TEST_F(OffloadStopTest, HeavyCompileEndsAtItsDeadlineAndFreesItsWorker) {
  const auto start = Clock::now();
  const grpc::Status status = Compile(*stub_, "heavy", *heavy_formula_, milliseconds(1000));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_LT(Seconds(Clock::now() - start), 1.0 + Bound(0.5));
  // Nothing goes on computing for nobody: the server is idle right after.
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_LT(CpuSecondsOver(milliseconds(1000)), Bound(0.2));
  ExpectWorkersFree(*stub_, "after a deadline");
  EXPECT_TRUE(server_->WaitForOutput("method=CompileMission")) << server_->output();
  EXPECT_TRUE(server_->WaitForOutput("stopped_by=deadline")) << server_->output();
  ExpectDemoPlansOptimally("after a deadline");
}

TEST_F(OffloadStopTest, HeavyCompileStopsWhenTheClientCancels) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  std::thread canceller([&context] {
    std::this_thread::sleep_for(milliseconds(300));
    context.TryCancel();
  });
  const grpc::Status status = Compile(*stub_, "heavy", *heavy_formula_, milliseconds(0), &context);
  canceller.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
  // The server's side of the cancellation: its stop reaches the construction within tens of milliseconds.
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_LT(CpuSecondsOver(milliseconds(1000)), Bound(0.2));
  ExpectWorkersFree(*stub_, "after a cancellation");
  EXPECT_TRUE(server_->WaitForOutput("stopped_by=cancelled")) << server_->output();
  ExpectDemoPlansOptimally("after a cancellation");
}

TEST_F(OffloadStopTest, EightHeavyCallsFreeEveryWorkerWithinASecondOfTheirDeadlines) {
  constexpr int kCalls = 8;
  const milliseconds deadline(800);
  const auto start = Clock::now();
  std::vector<std::thread> calls;
  std::vector<grpc::StatusCode> codes(kCalls, grpc::StatusCode::OK);
  for (int i = 0; i < kCalls; ++i) {
    calls.emplace_back([i, deadline, &codes] {
      auto stub = NewPlannerStub(server_->address());
      codes[i] = Compile(*stub, absl::StrCat("heavy-", i), *heavy_formula_, deadline).error_code();
    });
  }
  for (auto& c : calls) c.join();
  for (int i = 0; i < kCalls; ++i) EXPECT_EQ(codes[i], grpc::StatusCode::DEADLINE_EXCEEDED) << "call " << i;
  ExpectWorkersFree(*stub_, "after eight deadlines");
  EXPECT_LT(Seconds(Clock::now() - start), Seconds(deadline) + Bound(1.0)) << "the workers were not free within 1 s";
  // LoadScene too (it shares the workers).
  v1::LoadSceneRequest load;
  load.set_scene_id("demo-again");
  *load.mutable_scene() = testing::DemoSceneMessage();
  v1::SceneInfo info;
  const auto load_start = Clock::now();
  const grpc::Status loaded = stub_->LoadScene(ContextWithTimeout(std::chrono::seconds(5)).get(), load, &info);
  EXPECT_TRUE(loaded.ok()) << loaded.error_message();
  EXPECT_LT(Seconds(Clock::now() - load_start), Bound(1.0));
  ExpectDemoPlansOptimally("after eight deadlines");
}

TEST_F(OffloadStopTest, HeavyReferenceHoaIsImportedWellWithinItsDeadline) {
  v1::GenerateGuidanceRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("demo-1");
  request.set_reference_guide_yaml("20:\n  0: []\n");
  request.set_reference_automaton_hoa(HeavyHoa(100, 1000));
  ASSERT_GT(request.reference_automaton_hoa().size(), 200000u);
  v1::Guidance guidance;
  const auto start = Clock::now();
  const grpc::Status status =
      stub_->GenerateGuidance(ContextWithTimeout(std::chrono::seconds(10)).get(), request, &guidance);
  // Its propositions are not the mission's: refused once read, which takes well under a second now.
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_LT(Seconds(Clock::now() - start), Bound(2.0));
  ExpectDemoPlansOptimally("after a heavy HOA");
}

TEST_F(OffloadStopTest, StateLimitRefusesTheAutomatonWhileItIsBuilt) {
  std::unique_ptr<ServerProcess> limited(StartServer({"--max-automaton-states", "1000"}));
  ASSERT_NE(limited, nullptr);
  auto stub = NewPlannerStub(limited->address());
  const auto start = Clock::now();
  const grpc::Status status = Compile(*stub, "heavy", *heavy_formula_, std::chrono::seconds(30));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("--max-automaton-states 1000"));
  EXPECT_LT(Seconds(Clock::now() - start), Bound(1.0));  // refused at 1001 states, not after 2^20
}

TEST_F(OffloadStopTest, SigtermWithHeavyWorkInFlightExitsWithinTwoSeconds) {
  std::unique_ptr<ServerProcess> doomed(StartServer({}));
  ASSERT_NE(doomed, nullptr);
  std::vector<std::thread> calls;
  for (int i = 0; i < 4; ++i) {
    calls.emplace_back([&doomed, i] {
      auto stub = NewPlannerStub(doomed->address());
      Compile(*stub, absl::StrCat("heavy-", i), *heavy_formula_, std::chrono::seconds(60));
    });
  }
  std::this_thread::sleep_for(milliseconds(500));  // both workers deep in construction, two calls queued
  const testing::ProcessExit exit = doomed->Stop(SIGTERM, std::chrono::seconds(10));
  for (auto& c : calls) c.join();
  EXPECT_TRUE(exit.exited) << doomed->output();
  EXPECT_EQ(exit.exit_code, 0) << doomed->output();
  EXPECT_LT(exit.waited.count(), 2000) << doomed->output();
  EXPECT_THAT(doomed->output(), HasSubstr("stopped_by=shutdown"));
}

}  // namespace
}  // namespace sgplan
