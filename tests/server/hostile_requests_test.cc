// Integration: a real sgplan-server under a 4 GiB address-space cap (so an allocation blow-up aborts it, as in
// production under a memory limit) answers small hostile requests quickly with a specific status and stays
// able to plan: YAML alias bombs in reference_guide_yaml and building.yaml, map paths and links leading out of
// the data root, building.yaml as a FIFO or a link to /dev/zero, a .nan stairs cost, grids whose maps decode to
// more cells or nodes than the limits allow, and imports outliving their call's deadline or cancelled by the
// client (the only worker is free again at once and the log says what stopped the import).
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/string_view.h"
#include "tests/scene/scene_test_util.h"
#include "tests/support/hostile_inputs.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace fs = std::filesystem;
namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::ServerProcess;
using Clock = std::chrono::steady_clock;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
constexpr char kDemoFormula[] = "F(enter(room_20) & F reach(object_32))";

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // sanitizers reserve terabytes of address space: no cap then
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Peak resident memory of `pid` in MiB (VmHWM), -1 when unreadable.
long PeakRssMib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (absl::StartsWith(line, "VmHWM:")) return std::stol(line.substr(6)) / 1024;
  }
  return -1;
}

class HostileRequestsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = new fs::path(scene::testing::MakeTempDir("hostile"));
    const fs::path root = *base_ / "root", outside = *base_ / "outside";
    fs::create_directories(root);
    fs::create_directories(outside);
    // A building with nested aliases (150^3 affordances from 8 KB).
    const scene::testing::SyntheticBuilding synthetic = scene::testing::WriteSyntheticBuilding("hostile_src");
    fs::copy(synthetic.dir, root / "bomb", fs::copy_options::recursive);
    scene::testing::WriteText(root / "bomb" / "building.yaml", sgplan::testing::BuildingAliasBomb(150));
    // Map paths leading out, and what they point at.
    scene::testing::WriteGrayPng(outside / "x.png", scene::testing::SyntheticBuilding::kCols,
                                 scene::testing::SyntheticBuilding::kRows, synthetic.rooms[0]);
    for (const auto& [name, map] :
         std::vector<std::pair<std::string, std::string>>{{"dotdot", "../../outside/x.png"},
                                                          {"abs_existing", (outside / "x.png").string()},
                                                          {"abs_missing", (outside / "nope.png").string()}}) {
      fs::copy(synthetic.dir, root / name, fs::copy_options::recursive);
      scene::testing::WriteText(
          root / name / "building.yaml",
          absl::StrReplaceAll(synthetic.yaml, {{"room_map: room_maps/0.png", "room_map: " + map}}));
    }
    fs::copy(synthetic.dir, root / "nan", fs::copy_options::recursive);
    scene::testing::WriteText(root / "nan" / "building.yaml",
                              absl::StrReplaceAll(synthetic.yaml, {{"up_stairs_cost: 3.5", "up_stairs_cost: .nan"}}));
    // Special files.
    fs::create_directories(root / "devzero");
    fs::create_symlink("/dev/zero", root / "devzero" / "building.yaml");
    fs::create_directories(root / "fifo");
    mkfifo((root / "fifo" / "building.yaml").c_str(), 0600);
    // Grids: 4096^2 cells (over --max-grid-cells = 4 x 4e6), 2200^2 nodes (over --max-scene-nodes 4e6 but
    // within the cells), and 2000^2 nodes, within every limit but seconds of work.
    scene::testing::WriteOpenGridBuilding(root / "cells", 4096, 4096);
    scene::testing::WriteOpenGridBuilding(root / "nodes", 2200, 2200);
    scene::testing::WriteOpenGridBuilding(root / "long", 2000, 2000);
    fs::remove_all(synthetic.dir);

    std::vector<std::string> args = {kServer,       "--listen",          "127.0.0.1:0",
                                     "--data-root", root.string(),       "--worker-threads",
                                     "1",           "--max-scene-nodes", "4000000"};
    std::string binary = kServer;
    if (!kSanitized) {
      binary = "/usr/bin/prlimit";
      args.insert(args.begin(), {"--as=4294967296", "--"});
    } else {
      args.erase(args.begin());
    }
    server_ = new ServerProcess(binary, args);
    ASSERT_TRUE(server_->Start()) << server_->output();
    auto stub = NewPlannerStub(server_->address());
    ASSERT_TRUE(testing::LoadDemoScene(*stub, "demo").ok());
    ASSERT_TRUE(testing::CompileFormula(*stub, "demo", "m", kDemoFormula).ok());
  }
  static void TearDownTestSuite() {
    delete server_;
    if (base_ != nullptr) fs::remove_all(*base_);
    delete base_;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }
  // Every test ends with the server alive, small, and planning the demo mission to its optimum.
  void TearDown() override {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("m");
    request.set_start_node(0);
    const testing::PlanRun run = testing::RunPlan(*stub_, request, std::chrono::seconds(60));
    ASSERT_TRUE(run.status.ok()) << run.status.error_message() << "\n" << server_->output();
    ASSERT_FALSE(run.updates.empty());
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL);
    EXPECT_LT(PeakRssMib(server_->pid()), 1024) << "peak RSS in MiB";
  }

  grpc::Status LoadPath(const std::string& path, std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    v1::LoadSceneRequest request;
    request.set_scene_id("hostile");
    request.set_path(path);
    auto context = ContextWithTimeout(timeout);
    v1::SceneInfo info;
    return stub_->LoadScene(context.get(), request, &info);
  }

  grpc::Status ImportGuide(const std::string& yaml, std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    v1::GenerateGuidanceRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("m");
    request.set_reference_guide_yaml(yaml);
    auto context = ContextWithTimeout(timeout);
    v1::Guidance guidance;
    return stub_->GenerateGuidance(context.get(), request, &guidance);
  }

  // The only worker answers a small import at once (so no earlier import still holds it).
  void ExpectWorkerFree() {
    v1::LoadSceneRequest request;
    request.set_scene_id("small" + std::to_string(next_small_++));
    *request.mutable_scene() = testing::DemoSceneMessage();
    const Clock::time_point start = Clock::now();
    auto context = ContextWithTimeout(std::chrono::seconds(30));
    v1::SceneInfo info;
    const grpc::Status status = stub_->LoadScene(context.get(), request, &info);
    EXPECT_TRUE(status.ok()) << status.error_message();
    EXPECT_LT(SecondsSince(start), 1.0) << "the worker was still busy";
  }

  // The server's log once it has a line containing both texts (the log is written asynchronously), or all of it.
  static std::string WaitForLog(const std::string& a, const std::string& b) {
    const Clock::time_point start = Clock::now();
    while (SecondsSince(start) < 3.0) {
      const std::string& log = server_->output();
      size_t line_start = 0;
      while (line_start < log.size()) {
        const size_t end = std::min(log.find('\n', line_start), log.size());
        const absl::string_view line(log.data() + line_start, end - line_start);
        if (absl::StrContains(line, a) && absl::StrContains(line, b)) return std::string(line);
        line_start = end + 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return server_->output();
  }

  static inline int next_small_ = 0;
  static fs::path* base_;
  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

fs::path* HostileRequestsTest::base_ = nullptr;
ServerProcess* HostileRequestsTest::server_ = nullptr;

TEST_F(HostileRequestsTest, GuideYamlAliasBombIsRefusedInMilliseconds) {
  const std::string bomb = testing::GuideAliasBomb(650);  // 23 KB, 2.7e8 calls expanded
  const Clock::time_point start = Clock::now();
  const grpc::Status status = ImportGuide(bomb);
  EXPECT_LT(SecondsSince(start), 2.0);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "GenerateGuidanceRequest.reference_guide_yaml"))
      << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--max-yaml-nodes")) << status.error_message();
}

TEST_F(HostileRequestsTest, BuildingYamlAliasBombIsRefusedInMilliseconds) {
  const Clock::time_point start = Clock::now();
  const grpc::Status status = LoadPath("bomb");
  EXPECT_LT(SecondsSince(start), 2.0);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "LoadSceneRequest.path")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--max-yaml-nodes")) << status.error_message();
}

TEST_F(HostileRequestsTest, MapPathsOutOfTheDataRootAreRefusedWithoutTellingWhatIsThere) {
  const grpc::Status dotdot = LoadPath("dotdot");
  EXPECT_EQ(dotdot.error_code(), grpc::StatusCode::PERMISSION_DENIED) << dotdot.error_message();
  EXPECT_TRUE(absl::StrContains(dotdot.error_message(), "room_map")) << dotdot.error_message();
  const grpc::Status existing = LoadPath("abs_existing"), missing = LoadPath("abs_missing");
  EXPECT_EQ(existing.error_code(), grpc::StatusCode::PERMISSION_DENIED) << existing.error_message();
  EXPECT_EQ(missing.error_code(), existing.error_code()) << missing.error_message();
  const std::string outside = (*base_ / "outside").string();
  EXPECT_EQ(absl::StrReplaceAll(existing.error_message(), {{outside + "/x.png", "<map>"}, {"abs_existing", "<dir>"}}),
            absl::StrReplaceAll(missing.error_message(), {{outside + "/nope.png", "<map>"}, {"abs_missing", "<dir>"}}));
}

TEST_F(HostileRequestsTest, SpecialFilesAreRefusedAtOnce) {
  const Clock::time_point start = Clock::now();
  const grpc::Status dev_zero = LoadPath("devzero");
  EXPECT_EQ(dev_zero.error_code(), grpc::StatusCode::PERMISSION_DENIED) << dev_zero.error_message();
  const grpc::Status fifo = LoadPath("fifo");
  EXPECT_EQ(fifo.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << fifo.error_message();
  EXPECT_TRUE(absl::StrContains(fifo.error_message(), "not a regular file")) << fifo.error_message();
  const grpc::Status fifo_file = LoadPath("fifo/building.yaml");
  EXPECT_EQ(fifo_file.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << fifo_file.error_message();
  EXPECT_LT(SecondsSince(start), 3.0);
  ExpectWorkerFree();
}

TEST_F(HostileRequestsTest, NanStairsCostIsInvalidArgumentNamingTheField) {
  const grpc::Status status = LoadPath("nan");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "up_stairs_cost")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "line 14")) << status.error_message();
}

TEST_F(HostileRequestsTest, GridOverTheCellLimitIsRefusedBeforeDecoding) {
  const Clock::time_point start = Clock::now();
  const grpc::Status status = LoadPath("cells");
  EXPECT_LT(SecondsSince(start), 2.0);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--max-grid-cells")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "16777216")) << status.error_message();
}

TEST_F(HostileRequestsTest, GridOverTheNodeLimitIsRefusedBeforeAssembly) {
  const long peak_before = PeakRssMib(server_->pid());
  const grpc::Status status = LoadPath("nodes");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "--max-scene-nodes")) << status.error_message();
  EXPECT_TRUE(absl::StrContains(status.error_message(), "4840000")) << status.error_message();
  // The decoded cells cost about 20 bytes each (90 MiB); the graph of 4.84e6 nodes would have cost ~700 MiB.
  EXPECT_LT(PeakRssMib(server_->pid()) - peak_before, 150);
}

TEST_F(HostileRequestsTest, SceneImportPastItsDeadlineFreesTheWorkerAndSaysWhy) {
  const Clock::time_point start = Clock::now();
  const grpc::Status status = LoadPath("long", std::chrono::milliseconds(200));  // the import takes seconds
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  ExpectWorkerFree();
  EXPECT_LT(SecondsSince(start), 1.5);
  const std::string line = WaitForLog("msg=import_stopped method=LoadScene", "the call's deadline passed");
  EXPECT_TRUE(absl::StrContains(line, "scene import ran out of its time limit")) << line;
}

TEST_F(HostileRequestsTest, CancelledGuideImportFreesTheWorkerAndSaysWhy) {
  std::string table;  // about 8e5 calls in 11 MB: seconds of parsing
  for (int room = 0; room < 600; ++room) {
    table += std::to_string(room) + ":\n";
    for (int state = 0; state < 30; ++state) {
      table += "  " + std::to_string(state) + ":\n";
      for (int call = 0; call < 45; ++call) table += "  - move(2, 9)\n";
    }
  }
  v1::GenerateGuidanceRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("m");
  request.set_reference_guide_yaml(table);
  grpc::ClientContext context;
  v1::Guidance guidance;
  // The cancel must land while the import runs (seconds of parsing): under the sanitizers the 11 MB request alone
  // takes longer than 200 ms to arrive, and a cancel before the work starts is another case (the call ends at
  // once, with no import to stop).
  const std::chrono::milliseconds cancel_after(kSanitized ? 1500 : 200);
  std::thread cancel([&context, cancel_after] {
    std::this_thread::sleep_for(cancel_after);
    context.TryCancel();
  });
  const Clock::time_point start = Clock::now();
  const grpc::Status status = stub_->GenerateGuidance(&context, request, &guidance);
  cancel.join();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::CANCELLED) << status.error_message();
  ExpectWorkerFree();
  EXPECT_LT(SecondsSince(start), std::chrono::duration<double>(cancel_after).count() + 1.3);
  const std::string line = WaitForLog("msg=import_stopped method=GenerateGuidance", "the client cancelled the call");
  EXPECT_TRUE(absl::StrContains(line, "cancelled after")) << line;
}

}  // namespace
}  // namespace sgplan
