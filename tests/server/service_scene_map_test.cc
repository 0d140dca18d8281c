// Integration: GetSceneMap on a real sgplan-server, over gRPC and POST /v1/GetSceneMap: every floor, room and object
// of the scene, a raster that fits its bounds, the scene version after an update; NOT_FOUND for a scene not loaded,
// INVALID_ARGUMENT naming the field for a bad request; a 520 000-node building answers in well under a second and a
// few MB. The HTTP door serves the viewer's files at / and /viewer/<file> with their types and a policy that allows
// nothing but this server.
#include <httplib.h>

#include <google/protobuf/util/json_util.h>

#include <chrono>
#include <cstdio>
#include <regex>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/support/sanitized_build.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";

class SceneMapRpcTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new testing::TempDir();
    server_ = new testing::ServerProcess(kServer, {"--data-root", root_->path(), "--http-listen", "127.0.0.1:0"});
    ASSERT_TRUE(server_->Start()) << server_->output();
    std::smatch match;
    const std::string& out = server_->output();
    ASSERT_TRUE(std::regex_search(out, match, std::regex(R"(msg="serving http" .*port=(\d+))"))) << out;
    http_port_ = std::stoi(match[1]);
    auto stub = testing::NewPlannerStub(server_->address());
    const grpc::Status loaded = testing::LoadDemoScene(*stub, "demo");
    ASSERT_TRUE(loaded.ok()) << loaded.error_message();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete root_;
  }
  void TearDown() override {
    if (HasFailure()) std::fprintf(stderr, "server output:\n%s\n", server_->output().c_str());
  }
  static grpc::Status GetMap(const v1::GetSceneMapRequest& request, v1::SceneMap* map) {
    auto stub = testing::NewPlannerStub(server_->address());
    return stub->GetSceneMap(testing::ContextWithTimeout(std::chrono::seconds(60)).get(), request, map);
  }
  static v1::GetSceneMapRequest RequestFor(const std::string& scene_id) {
    v1::GetSceneMapRequest request;
    request.set_scene_id(scene_id);
    return request;
  }
  static httplib::Client Http() {
    httplib::Client client("127.0.0.1", http_port_);
    client.set_read_timeout(60, 0);
    return client;
  }
  static testing::TempDir* root_;
  static testing::ServerProcess* server_;
  static int http_port_;
};
testing::TempDir* SceneMapRpcTest::root_ = nullptr;
testing::ServerProcess* SceneMapRpcTest::server_ = nullptr;
int SceneMapRpcTest::http_port_ = 0;

TEST_F(SceneMapRpcTest, TheDemoMapHasEveryFloorRoomAndObject) {
  v1::SceneMap map;
  const grpc::Status status = GetMap(RequestFor("demo"), &map);
  ASSERT_TRUE(status.ok()) << status.error_message();
  auto stub = testing::NewPlannerStub(server_->address());
  v1::SceneInfo info;
  v1::GetSceneRequest get;
  get.set_scene_id("demo");
  ASSERT_TRUE(stub->GetScene(testing::ContextWithTimeout(std::chrono::seconds(30)).get(), get, &info).ok());
  EXPECT_EQ(map.scene_id(), "demo");
  EXPECT_EQ(map.version(), 0u);
  ASSERT_EQ(static_cast<uint32_t>(map.floors_size()), info.num_floors());
  uint64_t nodes = 0, rooms = 0, objects = 0;
  for (const v1::FloorMap& floor : map.floors()) {
    nodes += floor.num_nodes();
    rooms += floor.rooms_size();
    objects += floor.objects_size();
    EXPECT_FALSE(floor.name().empty());
    EXPECT_LT(floor.bounds().min_x(), floor.bounds().max_x());
    const v1::FreeSpaceRaster& raster = floor.free_space();
    EXPECT_EQ(raster.cells().size(), static_cast<size_t>(raster.width()) * raster.height());
    // The raster covers the bounds.
    EXPECT_LE(raster.origin_x(), floor.bounds().min_x());
    EXPECT_GE(raster.origin_x() + raster.width() * raster.cell_size(), floor.bounds().max_x());
    EXPECT_GE(raster.origin_y() + raster.height() * raster.cell_size(), floor.bounds().max_y());
    for (const v1::RoomMap& room : floor.rooms()) {
      EXPECT_GE(room.outline_size(), 3) << room.name();
      EXPECT_LE(room.outline_size(), 32) << room.name();
      EXPECT_GT(room.num_nodes(), 0u);
    }
  }
  EXPECT_EQ(nodes, info.num_nodes());
  EXPECT_EQ(rooms, info.num_rooms());
  EXPECT_EQ(objects, info.num_objects());
}

TEST_F(SceneMapRpcTest, AStartAtARoomsAnchorAndTheFloorsHeightPlansFromThatRoom) {
  v1::SceneMap map;
  ASSERT_TRUE(GetMap(RequestFor("demo"), &map).ok());
  const v1::FloorMap& floor = map.floors(map.floors_size() - 1);
  const v1::RoomMap& room = floor.rooms(0);
  auto stub = testing::NewPlannerStub(server_->address());
  ASSERT_TRUE(
      testing::CompileFormula(*stub, "demo", "to-room", "F enter(room_" + std::to_string(room.room_id()) + ")").ok());
  v1::PlanRequest plan;
  plan.set_scene_id("demo");
  plan.set_mission_id("to-room");
  plan.mutable_start_position()->set_x(room.label_anchor().x());
  plan.mutable_start_position()->set_y(room.label_anchor().y());
  plan.mutable_start_position()->set_z(floor.z());
  const testing::PlanRun run = testing::RunPlan(*stub, plan);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  const v1::Waypoint& start = run.updates.back().path(0);
  EXPECT_EQ(start.floor_id(), floor.floor_id());
  EXPECT_EQ(start.room_id(), room.room_id());
  EXPECT_DOUBLE_EQ(start.position().x(), room.label_anchor().x());
}

TEST_F(SceneMapRpcTest, AnUpdatedSceneAnswersItsNewVersion) {
  auto stub = testing::NewPlannerStub(server_->address());
  ASSERT_TRUE(testing::LoadDemoScene(*stub, "demo-updated").ok());
  v1::UpdateSceneRequest update;
  update.set_scene_id("demo-updated");
  update.add_changes()->mutable_block()->add_nodes(5);
  v1::SceneInfo info;
  ASSERT_TRUE(stub->UpdateScene(testing::ContextWithTimeout(std::chrono::seconds(30)).get(), update, &info).ok());
  v1::SceneMap map;
  ASSERT_TRUE(GetMap(RequestFor("demo-updated"), &map).ok());
  EXPECT_EQ(map.version(), 1u);
}

TEST_F(SceneMapRpcTest, ASceneNotLoadedIsNotFound) {
  v1::SceneMap map;
  const grpc::Status status = GetMap(RequestFor("no-such-scene"), &map);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(status.error_message(), HasSubstr("no-such-scene"));
}

TEST_F(SceneMapRpcTest, BadRequestsAreInvalidArgumentNamingTheField) {
  const auto expect_invalid = [](const v1::GetSceneMapRequest& request, const std::string& field) {
    v1::SceneMap map;
    const grpc::Status status = GetMap(request, &map);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(field));
  };
  expect_invalid(RequestFor(""), "GetSceneMapRequest.scene_id");
  expect_invalid(RequestFor("../etc"), "GetSceneMapRequest.scene_id");
  v1::GetSceneMapRequest request = RequestFor("demo");
  request.set_max_raster_cells(5'000'000);
  expect_invalid(request, "GetSceneMapRequest.max_raster_cells");
  request = RequestFor("demo");
  request.set_max_outline_points(3);
  expect_invalid(request, "GetSceneMapRequest.max_outline_points");
}

TEST_F(SceneMapRpcTest, TheRequestsBoundsHold) {
  v1::GetSceneMapRequest request = RequestFor("demo");
  request.set_max_raster_cells(2000);
  request.set_max_outline_points(4);
  v1::SceneMap map;
  ASSERT_TRUE(GetMap(request, &map).ok());
  for (const v1::FloorMap& floor : map.floors()) {
    EXPECT_LE(floor.free_space().cells().size(), 2000u);
    for (const v1::RoomMap& room : floor.rooms()) EXPECT_LE(room.outline_size(), 4);
  }
}

TEST_F(SceneMapRpcTest, AHalfMillionNodeBuildingAnswersFastAndSmall) {
  absl::StatusOr<scene::SceneGraph> big =
      scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(520000, 2, /*seed=*/11));
  ASSERT_TRUE(big.ok()) << big.status();
  ASSERT_TRUE(scene::WriteSceneFile(*big, root_->path() + "/big.pb").ok());
  auto stub = testing::NewPlannerStub(server_->address());
  v1::LoadSceneRequest load;
  load.set_scene_id("big");
  load.set_path(root_->path() + "/big.pb");
  v1::SceneInfo info;
  const grpc::Status loaded =
      stub->LoadScene(testing::ContextWithTimeout(std::chrono::seconds(120)).get(), load, &info);
  ASSERT_TRUE(loaded.ok()) << loaded.error_message();
  ASSERT_GT(info.num_nodes(), 450000u);
  v1::SceneMap map;
  const auto start = std::chrono::steady_clock::now();
  const grpc::Status status = GetMap(RequestFor("big"), &map);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(status.ok()) << status.error_message();
  std::printf("GetSceneMap of %llu nodes: %.3f s, %zu bytes\n", static_cast<unsigned long long>(info.num_nodes()),
              seconds, map.ByteSizeLong());
  EXPECT_LT(map.ByteSizeLong(), 3u << 20);
  EXPECT_LT(seconds, testing::kSanitizedBuild ? 10.0 : 1.0);
  // Its JSON, as the viewer reads it, stays within a few MB too.
  httplib::Result res = Http().Post("/v1/GetSceneMap", R"({"sceneId": "big"})", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  std::printf("its JSON: %zu bytes\n", res->body.size());
  EXPECT_LT(res->body.size(), 4u << 20);
  // As a browser asks for it (Chromium accepts brotli): compressed, and as fast.
  httplib::Client browser("127.0.0.1", http_port_);
  browser.set_read_timeout(60, 0);
  const auto asked = std::chrono::steady_clock::now();
  httplib::Result compressed = browser.Post("/v1/GetSceneMap", {{"Accept-Encoding", "gzip, deflate, br"}},
                                            R"({"sceneId": "big"})", "application/json");
  const double browser_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  ASSERT_TRUE(compressed);
  EXPECT_EQ(compressed->status, 200);
  EXPECT_EQ(compressed->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(compressed->body, res->body);
  std::printf("with Accept-Encoding: gzip, deflate, br: %.3f s\n", browser_seconds);
  EXPECT_LT(browser_seconds, testing::kSanitizedBuild ? 10.0 : 1.0);
}

TEST_F(SceneMapRpcTest, PostV1GetSceneMapAnswersJson) {
  httplib::Result res = Http().Post("/v1/GetSceneMap", R"({"sceneId": "demo"})", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
  v1::SceneMap map;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(res->body, &map).ok());
  EXPECT_EQ(map.floors_size(), 2);
  httplib::Result missing = Http().Post("/v1/GetSceneMap", R"({"sceneId": "gone"})", "application/json");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_THAT(missing->body, HasSubstr("NOT_FOUND"));
}

TEST_F(SceneMapRpcTest, TheViewerIsServedWithItsTypesAndAPolicyOfThisServerOnly) {
  const std::pair<std::string, std::string> files[] = {{"/", "text/html; charset=utf-8"},
                                                       {"/viewer/index.html", "text/html; charset=utf-8"},
                                                       {"/viewer/viewer.js", "text/javascript; charset=utf-8"},
                                                       {"/viewer/viewer.css", "text/css; charset=utf-8"}};
  for (const auto& [path, type] : files) {
    httplib::Result res = Http().Get(path.c_str());
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path;
    EXPECT_EQ(res->get_header_value("Content-Type"), type) << path;
    EXPECT_THAT(res->get_header_value("Content-Security-Policy"), HasSubstr("default-src 'none'")) << path;
    EXPECT_THAT(res->get_header_value("Content-Security-Policy"), HasSubstr("connect-src 'self'")) << path;
    EXPECT_FALSE(res->body.empty()) << path;
    // Nothing from anywhere else: the only absolute URLs in the files are XML namespace names.
    const std::regex url(R"(https?://[^"'`\s)]*)");
    for (auto it = std::sregex_iterator(res->body.begin(), res->body.end(), url); it != std::sregex_iterator(); ++it) {
      EXPECT_THAT(it->str(), ::testing::AnyOf("http://www.w3.org/2000/svg", "http://www.w3.org/1999/xhtml")) << path;
    }
  }
  EXPECT_THAT(Http().Get("/")->body, HasSubstr("/viewer/viewer.js"));
  httplib::Result missing = Http().Get("/viewer/nothing.js");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_THAT(missing->body, HasSubstr("NOT_FOUND"));
}

}  // namespace
}  // namespace sgplan
