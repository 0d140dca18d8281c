// Request size limits of a real sgplan-server: scenes over --max-scene-nodes/-edges/-entities and missions over
// --max-formula-bytes/--max-automaton-states are RESOURCE_EXHAUSTED naming the flag, and nothing is kept; a
// client over --max-plans-per-client is refused while another client is still admitted.
#include <stdlib.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "gtest/gtest.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace fs = std::filesystem;
using sgplan::testing::RunCommand;
using sgplan::testing::ServerProcess;

class LimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = fs::temp_directory_path() / "sgplan-limits-XXXXXX";
    ASSERT_NE(mkdtemp(templ.data()), nullptr);
    dir_ = templ;
    // 1 floor, 2 rooms (ids 2, 3), 1 object: 64 nodes, 368 directed edges, 4 entities.
    std::string output;
    ASSERT_EQ(RunCommand({std::string(SGPLAN_BIN_DIR) + "/sgplan", "scene", "generate", "--seed", "2", "--floors", "1",
                          "--rooms-per-floor", "1", "--room-cells", "8", "--corridor-cells", "3", "--objects-per-room",
                          "1", (dir_ / "small.pb").string()},
                         &output),
              0)
        << output;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<ServerProcess> Start(std::vector<std::string> args) {
    args.insert(args.end(), {"--data-root", dir_.string()});
    auto server = std::make_unique<ServerProcess>(std::string(SGPLAN_BIN_DIR) + "/sgplan-server", args);
    EXPECT_TRUE(server->Start()) << server->output();
    stub_ = v1::ScenePlanner::NewStub(grpc::CreateChannel(server->address(), grpc::InsecureChannelCredentials()));
    return server;
  }

  grpc::Status Load() {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    v1::LoadSceneRequest request;
    request.set_scene_id("small");
    request.set_path((dir_ / "small.pb").string());
    v1::SceneInfo info;
    return stub_->LoadScene(&context, request, &info);
  }

  grpc::Status Compile(const std::string& formula) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
    v1::CompileMissionRequest request;
    request.set_scene_id("small");
    request.set_formula(formula);
    v1::Mission mission;
    return stub_->CompileMission(&context, request, &mission);
  }

  int LoadedScenes() {
    grpc::ClientContext context;
    v1::ListScenesResponse response;
    EXPECT_TRUE(stub_->ListScenes(&context, {}, &response).ok());
    return response.scenes_size();
  }

  fs::path dir_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

TEST_F(LimitsTest, OversizedScenesAreRefusedAndNotKept) {
  for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{
           {"--max-scene-nodes", "63"}, {"--max-scene-edges", "367"}, {"--max-scene-entities", "3"}}) {
    SCOPED_TRACE(flag);
    auto server = Start({flag, value});
    const grpc::Status status = Load();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
    EXPECT_NE(status.error_message().find(flag), std::string::npos) << status.error_message();
    EXPECT_NE(status.error_message().find("LoadSceneRequest.path"), std::string::npos) << status.error_message();
    EXPECT_EQ(LoadedScenes(), 0);
  }
  // At the limit exactly the scene loads.
  auto server = Start({"--max-scene-nodes", "64", "--max-scene-edges", "368", "--max-scene-entities", "4"});
  const grpc::Status status = Load();
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(LimitsTest, LongFormulasAndLargeAutomataAreRefused) {
  auto server = Start({"--max-formula-bytes", "40", "--max-automaton-states", "2"});
  ASSERT_TRUE(Load().ok());
  const grpc::Status simple = Compile("F enter(room_3)");  // 2 states
  EXPECT_TRUE(simple.ok()) << simple.error_message();

  const grpc::Status long_formula = Compile("F enter(room_3) & F enter(room_2) & F reach(object_4)");
  EXPECT_EQ(long_formula.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << long_formula.error_message();
  EXPECT_NE(long_formula.error_message().find("--max-formula-bytes"), std::string::npos)
      << long_formula.error_message();

  const grpc::Status sequence = Compile("F (enter(room_3) & F enter(room_2))");  // 3 states
  EXPECT_EQ(sequence.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << sequence.error_message();
  EXPECT_NE(sequence.error_message().find("--max-automaton-states"), std::string::npos) << sequence.error_message();
  EXPECT_NE(sequence.error_message().find("CompileMissionRequest.formula"), std::string::npos)
      << sequence.error_message();
}

TEST_F(LimitsTest, OversizedMessagesAreRefusedByTransport) {
  auto server = Start({"--max-message-bytes", "2048"});
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::LoadSceneRequest request;
  request.set_scene_id("big");
  request.mutable_scene()->set_name(std::string(4096, 'x'));
  v1::SceneInfo info;
  const grpc::Status status = stub_->LoadScene(&context, request, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_EQ(LoadedScenes(), 0);
}

// A Plan stream held open on its own thread until Cancel(); what it ended with comes from Wait().
class HeldPlan {
 public:
  HeldPlan(v1::ScenePlanner::Stub& stub, const v1::PlanRequest& request, const std::string& token) {
    context_.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
    context_.AddMetadata("authorization", "Bearer " + token);
    done_ = std::async(std::launch::async, [this, &stub, request] {
      auto reader = stub.Plan(&context_, request);
      v1::PlanUpdate update;
      while (reader->Read(&update)) updates_.fetch_add(1);
      return reader->Finish();
    });
  }
  ~HeldPlan() {
    Cancel();
    if (done_.valid()) done_.wait();
  }
  void Cancel() { context_.TryCancel(); }
  grpc::Status Wait() { return done_.get(); }
  bool Ended() const { return done_.wait_for(std::chrono::seconds(0)) == std::future_status::ready; }

 private:
  grpc::ClientContext context_;
  std::atomic<int> updates_{0};
  std::future<grpc::Status> done_;
};

TEST_F(LimitsTest, ClientOverItsPlanLimitIsRefusedWhileAnotherIsAdmitted) {
  // A large building and a mission over ten objects spread through it (1024 automaton states): a plan runs for
  // many seconds, so the ones below are still running or queued when the limit is checked.
  absl::StatusOr<scene::SceneGraph> big =
      scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(300000, 2, /*seed=*/7));
  ASSERT_TRUE(big.ok()) << big.status();
  ASSERT_TRUE(scene::WriteSceneFile(*big, (dir_ / "big.pb").string()).ok());
  std::string formula;
  const auto& objects = big->objects();
  for (size_t i = 0; i < 10; ++i) {
    absl::StrAppend(&formula, i > 0 ? " & " : "", "F reach(object_",
                    big->entity(objects[(2 * i + 1) * objects.size() / 20]).id, ")");
  }
  std::ofstream(dir_ / "tokens") << "token-a\ntoken-b\n";
  auto server = Start({"--auth-token-file", (dir_ / "tokens").string(), "--max-plans", "1", "--max-queued-plans", "8",
                       "--max-plans-per-client", "2"});
  const auto with_token = [](grpc::ClientContext& context, const char* token) {
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    context.AddMetadata("authorization", std::string("Bearer ") + token);
  };
  {
    grpc::ClientContext context;
    with_token(context, "token-a");
    v1::LoadSceneRequest load;
    load.set_scene_id("big");
    load.set_path((dir_ / "big.pb").string());
    v1::SceneInfo info;
    const grpc::Status status = stub_->LoadScene(&context, load, &info);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  {
    grpc::ClientContext context;
    with_token(context, "token-a");
    v1::CompileMissionRequest compile;
    compile.set_scene_id("big");
    compile.set_mission_id("long");
    compile.set_formula(formula);
    v1::Mission mission;
    const grpc::Status status = stub_->CompileMission(&context, compile, &mission);
    ASSERT_TRUE(status.ok()) << status.error_message();
  }
  const auto stats = [this]() {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    context.AddMetadata("authorization", "Bearer token-b");
    v1::ServerStats out;
    EXPECT_TRUE(stub_->GetStats(&context, {}, &out).ok());
    return out;
  };
  const auto wait_for = [&stats](auto done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until && !done(stats())) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return done(stats());
  };
  v1::PlanRequest request;
  request.set_scene_id("big");
  request.set_mission_id("long");
  request.set_start_node(0);

  // Client A fills its quota: one plan running (the only slot), one queued.
  auto a1 = std::make_unique<HeldPlan>(*stub_, request, "token-a");
  ASSERT_TRUE(wait_for([](const v1::ServerStats& s) { return s.plans_running() == 1; }));
  auto a2 = std::make_unique<HeldPlan>(*stub_, request, "token-a");
  ASSERT_TRUE(wait_for([](const v1::ServerStats& s) { return s.plans_running() == 1 && s.plans_queued() == 1; }));

  // A's third is refused at once, naming the flag, though the global queue has room ...
  {
    grpc::ClientContext context;
    with_token(context, "token-a");
    auto reader = stub_->Plan(&context, request);
    v1::PlanUpdate update;
    EXPECT_FALSE(reader->Read(&update));
    const grpc::Status refused = reader->Finish();
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refused.error_message();
    EXPECT_NE(refused.error_message().find("--max-plans-per-client 2"), std::string::npos) << refused.error_message();
  }
  // ... while client B, from the same address, is admitted (it waits in the queue behind A's plans).
  auto b = std::make_unique<HeldPlan>(*stub_, request, "token-b");
  ASSERT_TRUE(wait_for([](const v1::ServerStats& s) { return s.plans_queued() == 2; }))
      << "running " << stats().plans_running() << ", queued " << stats().plans_queued() << server->output();
  EXPECT_FALSE(b->Ended());
  const v1::ServerStats full = stats();
  EXPECT_EQ(full.plans_refused(), 1u);
  EXPECT_EQ(full.plans_started(), 1u);  // the refused and the queued plans have not started

  // Once A's running plan ends, A may plan again.
  a1->Cancel();
  EXPECT_EQ(a1->Wait().error_code(), grpc::StatusCode::CANCELLED);
  ASSERT_TRUE(wait_for([](const v1::ServerStats& s) { return s.plans_started() == 2; }));
  auto a3 = std::make_unique<HeldPlan>(*stub_, request, "token-a");
  ASSERT_TRUE(wait_for([](const v1::ServerStats& s) { return s.plans_queued() == 2; }));
  EXPECT_FALSE(a3->Ended());
  EXPECT_EQ(stats().plans_refused(), 1u);
}

}  // namespace
}  // namespace sgplan
