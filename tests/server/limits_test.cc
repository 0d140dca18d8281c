// Request size limits of a real sgplan-server: scenes over --max-scene-nodes/-edges/-entities and missions over
// --max-formula-bytes/--max-automaton-states are RESOURCE_EXHAUSTED naming the flag, and nothing is kept.
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "gtest/gtest.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/server_process.h"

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

}  // namespace
}  // namespace sgplan
