// Integration: the scene RPCs of a real sgplan-server — LoadScene of the paper scenes (reference grid through a
// --data-root) and of the demo scene (inline and by path), ListScenes / GetScene / DeleteScene, deduplicated
// concurrent loads, paths that leave the data roots, unknown ids and oversized requests.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <future>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::ServerProcess;
using ::sgplan::testing::TempDir;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
// Normalised: a LoadScene path may not contain "..".
const std::string kPaperScenes =
    std::filesystem::path(std::string(SGPLAN_SHARED_DIR) + "/data/paper-scenes").lexically_normal().string();

bool HavePaperScenes() { return std::filesystem::exists(kPaperScenes + "/Allensville/building.yaml"); }

class ServiceSceneTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    demo_root_ = new TempDir();
    outside_ = new TempDir();
    absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
    ASSERT_TRUE(demo.ok()) << demo.status();
    ASSERT_TRUE(scene::WriteSceneFile(*demo, demo_root_->path() + "/demo_scene.pb").ok());
    ASSERT_TRUE(scene::WriteSceneFile(*demo, outside_->path() + "/secret.pb").ok());
    // A symlink inside the data root that leads out of it.
    ASSERT_EQ(symlink((outside_->path() + "/secret.pb").c_str(), (demo_root_->path() + "/escape.pb").c_str()), 0);
    std::vector<std::string> args = {"--data-root", demo_root_->path()};
    if (HavePaperScenes()) {
      args.push_back("--data-root");
      args.push_back(kPaperScenes);
    }
    server_ = new ServerProcess(kServer, args);
    ASSERT_TRUE(server_->Start()) << server_->output();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete demo_root_;
    delete outside_;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }

  grpc::Status Load(const v1::LoadSceneRequest& request, v1::SceneInfo* info) {
    auto context = ContextWithTimeout(std::chrono::seconds(120));
    return stub_->LoadScene(context.get(), request, info);
  }
  grpc::Status LoadPath(const std::string& path, const std::string& id, v1::SceneInfo* info) {
    v1::LoadSceneRequest request;
    request.set_path(path);
    request.set_scene_id(id);
    return Load(request, info);
  }
  std::vector<v1::SceneInfo> List() {
    auto context = ContextWithTimeout(std::chrono::seconds(10));
    v1::ListScenesResponse response;
    const grpc::Status status = stub_->ListScenes(context.get(), v1::ListScenesRequest(), &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return {response.scenes().begin(), response.scenes().end()};
  }
  bool Listed(const std::string& id) {
    for (const v1::SceneInfo& info : List()) {
      if (info.scene_id() == id) return true;
    }
    return false;
  }

  static TempDir* demo_root_;
  static TempDir* outside_;
  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

TempDir* ServiceSceneTest::demo_root_ = nullptr;
TempDir* ServiceSceneTest::outside_ = nullptr;
ServerProcess* ServiceSceneTest::server_ = nullptr;

TEST_F(ServiceSceneTest, LoadsBothPaperScenesAsReferenceGrids) {
  if (!HavePaperScenes()) GTEST_SKIP() << "paper scenes not found under " << kPaperScenes << " (SGPLAN_SHARED_DIR)";
  struct Case {
    const char* name;
    double robot_radius;
    uint32_t floors;
  };
  // Radii from the paper scenes' README.
  for (const Case& c : {Case{"Allensville", 0.15, 1}, Case{"Benevolence", 0.2, 3}}) {
    v1::LoadSceneRequest request;
    request.set_path(kPaperScenes + "/" + c.name);
    request.set_scene_id(c.name);
    request.set_format(v1::REFERENCE_GRID);
    request.set_robot_radius(c.robot_radius);
    request.set_object_reach_distance(0.7);
    v1::SceneInfo info;
    const grpc::Status status = Load(request, &info);
    ASSERT_TRUE(status.ok()) << c.name << ": " << status.error_message();
    EXPECT_EQ(info.scene_id(), c.name);
    EXPECT_EQ(info.num_floors(), c.floors) << c.name;
    EXPECT_GT(info.num_nodes(), 100000u) << c.name;
    EXPECT_GT(info.num_edges(), info.num_nodes()) << c.name;
    EXPECT_GT(info.num_rooms(), 5u) << c.name;
    EXPECT_GT(info.num_objects(), 5u) << c.name;
    EXPECT_EQ(info.digest().size(), 64u) << c.name;
    EXPECT_GT(info.memory_bytes(), 0u) << c.name;
    EXPECT_TRUE(Listed(c.name)) << c.name;

    // A relative path under the data root names the same source: the same scene comes back.
    v1::LoadSceneRequest relative = request;
    relative.set_path(c.name);
    v1::SceneInfo again;
    ASSERT_TRUE(Load(relative, &again).ok());
    EXPECT_EQ(again.scene_id(), c.name);
    EXPECT_EQ(again.digest(), info.digest());
  }
}

TEST_F(ServiceSceneTest, LoadsTheDemoSceneInlineAndByPathWithTheSameDigest) {
  v1::LoadSceneRequest inline_request;
  inline_request.set_scene_id("demo-inline");
  *inline_request.mutable_scene() = testing::DemoSceneMessage();
  ASSERT_GT(inline_request.scene().ByteSizeLong(), 0u);
  v1::SceneInfo inline_info;
  grpc::Status status = Load(inline_request, &inline_info);
  ASSERT_TRUE(status.ok()) << status.error_message();

  v1::SceneInfo path_info;
  status = LoadPath("demo_scene.pb", "demo-path", &path_info);
  ASSERT_TRUE(status.ok()) << status.error_message();

  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok());
  for (const v1::SceneInfo* info : {&inline_info, &path_info}) {
    EXPECT_EQ(info->num_nodes(), demo->num_nodes());
    EXPECT_EQ(info->num_edges(), demo->num_edges());
    EXPECT_EQ(info->num_floors(), 2u);
    EXPECT_EQ(info->num_rooms(), demo->rooms().size());
    EXPECT_EQ(info->num_objects(), demo->objects().size());
  }
  EXPECT_EQ(inline_info.digest(), path_info.digest());
  EXPECT_TRUE(Listed("demo-inline"));
  EXPECT_TRUE(Listed("demo-path"));
}

TEST_F(ServiceSceneTest, GetSceneIncludesTheHierarchyAndDeleteUnloads) {
  v1::SceneInfo loaded;
  ASSERT_TRUE(LoadPath("demo_scene.pb", "demo-get", &loaded).ok());

  auto context = ContextWithTimeout(std::chrono::seconds(10));
  v1::GetSceneRequest get;
  get.set_scene_id("demo-get");
  v1::SceneInfo info;
  grpc::Status status = stub_->GetScene(context.get(), get, &info);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(info.digest(), loaded.digest());
  EXPECT_THAT(info.attribute_hierarchy_yaml(), HasSubstr("floors:"));
  EXPECT_THAT(info.attribute_hierarchy_yaml(), HasSubstr("rooms:"));
  EXPECT_THAT(info.attribute_hierarchy_yaml(), HasSubstr("kitchen"));
  EXPECT_GT(info.hierarchy_tokens(), 50u);
  // ListScenes leaves the hierarchy out (it can be large).
  for (const v1::SceneInfo& listed : List()) EXPECT_TRUE(listed.attribute_hierarchy_yaml().empty());

  context = ContextWithTimeout(std::chrono::seconds(10));
  v1::DeleteSceneRequest del;
  del.set_scene_id("demo-get");
  v1::DeleteSceneResponse deleted;
  status = stub_->DeleteScene(context.get(), del, &deleted);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(deleted.deleted());
  EXPECT_FALSE(Listed("demo-get"));

  context = ContextWithTimeout(std::chrono::seconds(10));
  status = stub_->GetScene(context.get(), get, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("demo-get"));

  context = ContextWithTimeout(std::chrono::seconds(10));
  status = stub_->DeleteScene(context.get(), del, &deleted);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("demo-get"));
}

TEST_F(ServiceSceneTest, ConcurrentLoadsOfOnePathShareOneLoad) {
  // Under another name, so no earlier test has loaded this source already.
  std::filesystem::copy_file(demo_root_->path() + "/demo_scene.pb", demo_root_->path() + "/twice.pb");
  const size_t before = List().size();
  auto load = [] {
    auto stub = NewPlannerStub(server_->address());
    v1::LoadSceneRequest request;
    request.set_path("twice.pb");
    auto context = ContextWithTimeout(std::chrono::seconds(60));
    v1::SceneInfo info;
    const grpc::Status status = stub->LoadScene(context.get(), request, &info);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return info;
  };
  auto first = std::async(std::launch::async, load);
  auto second = std::async(std::launch::async, load);
  const v1::SceneInfo a = first.get();
  const v1::SceneInfo b = second.get();
  EXPECT_FALSE(a.scene_id().empty());
  EXPECT_EQ(a.scene_id(), b.scene_id());
  EXPECT_EQ(a.digest(), b.digest());
  // One load happened: both answers carry that load's own duration.
  EXPECT_EQ(a.load_seconds(), b.load_seconds());
  EXPECT_EQ(List().size(), before + 1);
}

TEST_F(ServiceSceneTest, PathsOutsideTheDataRootsArePermissionDenied) {
  const std::vector<std::string> paths = {"../etc/passwd", "demo_scene.pb/../../x.pb", "/etc/passwd",
                                          outside_->path() + "/secret.pb", "escape.pb"};
  for (const std::string& path : paths) {
    v1::SceneInfo info;
    const grpc::Status status = LoadPath(path, "", &info);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED) << path << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr("LoadSceneRequest.path")) << path;
    EXPECT_THAT(status.error_message(), HasSubstr(path)) << path;
  }
  v1::SceneInfo info;
  const grpc::Status missing = LoadPath("no_such_scene.pb", "", &info);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::NOT_FOUND) << missing.error_message();
  EXPECT_THAT(missing.error_message(), HasSubstr("no_such_scene.pb"));
}

TEST_F(ServiceSceneTest, UnknownScenesAreNotFound) {
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  v1::GetSceneRequest get;
  get.set_scene_id("never-loaded");
  v1::SceneInfo info;
  grpc::Status status = stub_->GetScene(context.get(), get, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("never-loaded"));

  context = ContextWithTimeout(std::chrono::seconds(10));
  v1::CompileMissionRequest compile;
  compile.set_scene_id("never-loaded");
  compile.set_formula("F reach(object_1)");
  v1::Mission mission;
  status = stub_->CompileMission(context.get(), compile, &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("never-loaded"));
}

TEST_F(ServiceSceneTest, BadLoadRequestsNameTheField) {
  v1::LoadSceneRequest request;
  request.set_path("demo_scene.pb");
  request.set_robot_radius(-1);
  v1::SceneInfo info;
  grpc::Status status = Load(request, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("LoadSceneRequest.robot_radius"));

  request.set_robot_radius(0);
  request.set_scene_id("bad id!");
  status = Load(request, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("LoadSceneRequest.scene_id"));

  status = Load(v1::LoadSceneRequest(), &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("LoadSceneRequest.source"));
}

TEST(ServiceMessageLimitTest, OversizedRequestIsResourceExhausted) {
  ServerProcess server(kServer, {"--max-message-bytes", "1048576"});
  ASSERT_TRUE(server.Start()) << server.output();
  auto stub = NewPlannerStub(server.address());
  v1::LoadSceneRequest request;
  *request.mutable_scene() = testing::DemoSceneMessage();
  ASSERT_GT(request.ByteSizeLong(), 1048576u) << "the demo scene should be larger than the limit under test";
  auto context = ContextWithTimeout(std::chrono::seconds(30));
  v1::SceneInfo info;
  const grpc::Status status = stub->LoadScene(context.get(), request, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();

  // The server is still serving after refusing it.
  context = ContextWithTimeout(std::chrono::seconds(10));
  v1::ListScenesResponse listed;
  EXPECT_TRUE(stub->ListScenes(context.get(), v1::ListScenesRequest(), &listed).ok());
  EXPECT_EQ(listed.scenes_size(), 0);
}

TEST(ServiceSceneBudgetTest, LeastRecentlyUsedSceneIsEvictedBeyondTheMemoryBudget) {
  // Two demo-sized buildings (about 2.9 MiB each) under a 5 MiB budget: the second load evicts the first.
  ServerProcess server(kServer, {"--scene-memory-budget-bytes", "5242880"});
  ASSERT_TRUE(server.Start()) << server.output();
  auto stub = NewPlannerStub(server.address());
  auto load = [&](const std::string& id, uint64_t seed, v1::SceneInfo* info) {
    scene::GeneratorParams params = scene::DemoSceneParams();
    params.seed = seed;
    absl::StatusOr<scene::SceneGraph> graph = scene::GenerateBuilding(params);
    EXPECT_TRUE(graph.ok()) << graph.status();
    v1::LoadSceneRequest request;
    request.set_scene_id(id);
    scene::ToProto(*graph, request.mutable_scene());
    auto context = ContextWithTimeout(std::chrono::seconds(60));
    return stub->LoadScene(context.get(), request, info);
  };
  v1::SceneInfo first, second;
  ASSERT_TRUE(load("first", 11, &first).ok());
  ASSERT_GT(first.memory_bytes(), 5242880u / 2) << "the scenes must not both fit for this test";
  ASSERT_LT(first.memory_bytes(), 5242880u);
  ASSERT_TRUE(load("second", 12, &second).ok());
  EXPECT_NE(first.digest(), second.digest());

  auto get = [&](const std::string& id) {
    auto context = ContextWithTimeout(std::chrono::seconds(10));
    v1::GetSceneRequest request;
    request.set_scene_id(id);
    v1::SceneInfo info;
    return stub->GetScene(context.get(), request, &info);
  };
  EXPECT_TRUE(get("second").ok());
  const grpc::Status evicted = get("first");
  EXPECT_EQ(evicted.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(evicted.error_message(), HasSubstr("'first'"));
  EXPECT_THAT(evicted.error_message(), HasSubstr("evicted"));

  auto context = ContextWithTimeout(std::chrono::seconds(10));
  v1::ServerStats stats;
  ASSERT_TRUE(stub->GetStats(context.get(), v1::GetStatsRequest(), &stats).ok());
  EXPECT_EQ(stats.scenes_loaded(), 1u);
  EXPECT_LE(stats.scene_memory_bytes(), 5242880u);
}

}  // namespace
}  // namespace sgplan
