// Clients that go away: a CLI process SIGKILLed in the middle of its Plan stream (the TCP connection drops
// without a cancel), and plans cancelled at random points (fixed seed, many iterations: by TryCancel after a
// random delay, after the n-th update, or by a short deadline). Afterwards the server has no plan running or
// queued, is SERVING, and plans to OPTIMAL.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/faults/fault_server.h"
#include "tests/support/service_client.h"

extern char** environ;

namespace sgplan::faults {
namespace {

namespace v1 = ::sgplan::v1;
using Clock = std::chrono::steady_clock;

const std::string kCli = std::string(SGPLAN_BIN_DIR) + "/sgplan";
// Four goals on a 440k-node, 3-floor generated building: about a second of search without guidance.
constexpr char kLongMission[] = "F reach(object_78) & F reach(object_5) & F reach(object_69) & F enter(room_39)";

// The building `sgplan scene generate --nodes 400000 --floors 3 --seed 5` writes.
absl::Status WriteMidScene(const std::string& path) {
  scene::GeneratorParams p;
  p.floors = 3;
  p.seed = 5;
  const scene::GeneratorParams sized = scene::GeneratorParams::ForNodeCount(400000, p.floors, p.seed);
  p.room_cells = sized.room_cells;
  p.corridor_cells = sized.corridor_cells;
  p.rooms_per_floor = sized.rooms_per_floor;
  absl::StatusOr<scene::SceneGraph> graph = scene::GenerateBuilding(p);
  if (!graph.ok()) return graph.status();
  return scene::WriteSceneFile(*graph, path);
}

class StreamFaultTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(WriteMidScene(dir_.path() + "/mid.pb").ok());
    server_ = std::make_unique<FaultServer>(std::vector<std::string>{
        "--data-root", dir_.path(), "--max-plans", "2", "--max-queued-plans", "64", "--worker-threads", "2"});
    ASSERT_TRUE(server_->Start()) << server_->output();
    ASSERT_TRUE(server_->LoadDemo().ok());
    v1::LoadSceneRequest load;
    load.set_scene_id("mid");
    load.set_path(dir_.path() + "/mid.pb");
    v1::SceneInfo info;
    auto context = sgplan::testing::ContextWithTimeout(std::chrono::seconds(120));
    const grpc::Status loaded = server_->stub().LoadScene(context.get(), load, &info);
    ASSERT_TRUE(loaded.ok()) << loaded.error_message();
    v1::CompileMissionRequest compile;
    compile.set_scene_id("mid");
    compile.set_formula(kLongMission);
    compile.set_mission_id("long");
    v1::Mission mission;
    auto compile_context = sgplan::testing::ContextWithTimeout(std::chrono::seconds(60));
    const grpc::Status compiled = server_->stub().CompileMission(compile_context.get(), compile, &mission);
    ASSERT_TRUE(compiled.ok()) << compiled.error_message();
  }

  // After the faults: nothing left running, and the server still plans.
  void ExpectStillServing() {
    EXPECT_TRUE(sgplan::testing::WaitUntilNoPlans(server_->stub(), std::chrono::seconds(15))) << server_->output();
    v1::ServerStats stats;
    ASSERT_TRUE(server_->Stats(&stats).ok());
    EXPECT_EQ(stats.plans_running(), 0u);
    EXPECT_EQ(stats.plans_queued(), 0u);
    EXPECT_EQ(stats.plans_started(), stats.plans_finished());
    EXPECT_EQ(server_->Health(), "SERVING");
    EXPECT_EQ(server_->PlanDemo(), "OPTIMAL") << server_->output();
  }

  v1::PlanRequest LongPlan() const {
    v1::PlanRequest request;
    request.set_scene_id("mid");
    request.set_mission_id("long");
    request.set_start_node(0);
    request.set_config(v1::NO_LLM);
    return request;
  }

  sgplan::testing::TempDir dir_;
  std::unique_ptr<FaultServer> server_;
};

// A `sgplan plan` client process, its output thrown away.
pid_t SpawnPlanClient(const std::string& address) {
  std::vector<std::string> args = {kCli,   "--server",     address, "plan",     "mid",
                                   "long", "--start-node", "0",     "--config", "NO_LLM"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, kCli.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

TEST_F(StreamFaultTest, ClientsKilledMidStreamLeaveNoPlanBehind) {
  std::mt19937 random(20261215);
  int killed_running = 0;
  for (int round = 0; round < 6; ++round) {
    // Three clients for two plan slots: one of them waits in the queue when the kills come.
    std::vector<pid_t> clients;
    for (int i = 0; i < 3; ++i) clients.push_back(SpawnPlanClient(server_->address()));
    for (pid_t pid : clients) ASSERT_GT(pid, 0);
    const auto until = Clock::now() + std::chrono::seconds(10);
    v1::ServerStats stats;
    while (Clock::now() < until) {
      if (server_->Stats(&stats).ok() && stats.plans_running() >= 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (stats.plans_running() >= 1) killed_running++;
    for (pid_t pid : clients) {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 150)(random)));
      kill(pid, SIGKILL);
    }
    for (pid_t pid : clients) {
      int status = 0;
      waitpid(pid, &status, 0);
    }
  }
  EXPECT_GE(killed_running, 1) << "no kill landed while a plan was running";
  ExpectStillServing();
}

// Each call plans a mission compiled for it alone, so it precomputes (about 0.5 s here) before its search: a warm
// planner answers this scene in tens of milliseconds, before most cancels could land.
TEST_F(StreamFaultTest, PlansCancelledAtRandomPointsLeaveNoPlanBehind) {
  std::mt19937 random(7);
  int cancelled = 0;
  for (int round = 0; round < 30; ++round) {
    const int concurrent = std::uniform_int_distribution<int>(1, 4)(random);
    std::vector<std::thread> threads;
    std::vector<grpc::Status> statuses(concurrent);
    for (int i = 0; i < concurrent; ++i) {
      const int how = std::uniform_int_distribution<int>(0, 2)(random);
      const int delay_ms = std::uniform_int_distribution<int>(0, 400)(random);
      const int after_updates = std::uniform_int_distribution<int>(1, 3)(random);
      threads.emplace_back([&, round, i, how, delay_ms, after_updates] {
        v1::PlanRequest request = LongPlan();
        request.set_mission_id(absl::StrCat("long-", round, "-", i));
        statuses[i] = sgplan::testing::CompileFormula(server_->stub(), "mid", request.mission_id(), kLongMission);
        if (!statuses[i].ok()) return;
        if (how == 0) {
          // TryCancel from another thread after a random delay.
          grpc::ClientContext context;
          std::thread canceller([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
            context.TryCancel();
          });
          auto reader = server_->stub().Plan(&context, request);
          v1::PlanUpdate update;
          while (reader->Read(&update)) {
          }
          statuses[i] = reader->Finish();
          canceller.join();
        } else if (how == 1) {
          // Cancelled by the reader after its n-th update.
          int seen = 0;
          statuses[i] = sgplan::testing::RunPlan(server_->stub(), request, std::chrono::seconds(60),
                                                 [&](const v1::PlanUpdate&, grpc::ClientContext& context) {
                                                   if (++seen == after_updates) context.TryCancel();
                                                 })
                            .status;
        } else {
          // A deadline that runs out mid-search.
          statuses[i] =
              sgplan::testing::RunPlan(server_->stub(), request, std::chrono::milliseconds(delay_ms + 1)).status;
        }
      });
    }
    for (std::thread& t : threads) t.join();
    for (const grpc::Status& s : statuses) {
      EXPECT_TRUE(s.ok() || s.error_code() == grpc::StatusCode::CANCELLED ||
                  s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED)
          << s.error_code() << ": " << s.error_message();
      cancelled += s.ok() ? 0 : 1;
    }
  }
  EXPECT_GT(cancelled, 40) << "too few calls were cut short to test anything";
  ExpectStillServing();
}

}  // namespace
}  // namespace sgplan::faults
