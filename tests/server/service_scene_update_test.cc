// Integration: UpdateScene on a real sgplan-server over the demo building, as a robot's world changes under it. A
// closed door on the optimal path is never crossed by the next plan, which runs on the new version and validates
// there; reopening it gives back the first optimum; a bad update is INVALID_ARGUMENT naming its field and changes
// nothing; GetScene lists the versions; 15 plans racing an updater that closes and opens a door each get the optimum
// of the version they report; and, on a large building, a plan still searching when an update lands finishes on its
// own version.
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewConnectedPlannerStub;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
constexpr const char* kMission = "F (reach(object_14) & F enter(room_3))";
constexpr uint64_t kStart = 9000;

class ServiceSceneUpdateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess(kServer, {});
    ASSERT_TRUE(server_->Start()) << server_->output();
  }
  static void TearDownTestSuite() { delete server_; }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
    // A scene of its own per test: updates change it.
    scene_id_ = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    scene_id_ = scene_id_.substr(0, 60);
    ASSERT_TRUE(testing::LoadDemoScene(*stub_, scene_id_).ok());
    ASSERT_TRUE(testing::CompileFormula(*stub_, scene_id_, "m", kMission).ok());
  }

  void TearDown() override {
    // What the server said, when a check failed (a sanitizer's report ends up there).
    if (HasFailure() && server_ != nullptr) std::fprintf(stderr, "server output:\n%s\n", server_->output().c_str());
  }

  v1::PlanRequest Request() const {
    v1::PlanRequest request;
    request.set_scene_id(scene_id_);
    request.set_mission_id("m");
    request.set_start_node(kStart);
    return request;
  }
  v1::PlanUpdate Optimum() {
    const PlanRun run = RunPlan(*stub_, Request());
    EXPECT_TRUE(run.status.ok()) << run.status.error_message();
    if (run.updates.empty()) return {};
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << run.updates.back().message();
    return run.updates.back();
  }
  grpc::Status Update(const v1::UpdateSceneRequest& request, v1::SceneInfo* info = nullptr) {
    v1::SceneInfo ignored;
    return stub_->UpdateScene(ContextWithTimeout(std::chrono::seconds(30)).get(), request,
                              info != nullptr ? info : &ignored);
  }
  v1::UpdateSceneRequest Passage(std::pair<uint64_t, uint64_t> rooms, bool close) const {
    v1::UpdateSceneRequest request;
    request.set_scene_id(scene_id_);
    v1::Passage* passage =
        close ? request.add_changes()->mutable_close_passage() : request.add_changes()->mutable_open_passage();
    passage->set_room_a(rooms.first);
    passage->set_room_b(rooms.second);
    return request;
  }
  v1::SceneInfo Scene() {
    v1::GetSceneRequest request;
    request.set_scene_id(scene_id_);
    v1::SceneInfo info;
    EXPECT_TRUE(stub_->GetScene(ContextWithTimeout(std::chrono::seconds(30)).get(), request, &info).ok());
    return info;
  }
  // The room ids of the first step of `plan` from one room into another.
  static std::pair<uint64_t, uint64_t> FirstPassage(const v1::PlanUpdate& plan) {
    for (int i = 1; i < plan.path_size(); ++i) {
      const uint64_t a = plan.path(i - 1).room_id(), b = plan.path(i).room_id();
      if (a != 0 && b != 0 && a != b) return {a, b};
    }
    return {0, 0};
  }
  static bool Crosses(const v1::PlanUpdate& plan, std::pair<uint64_t, uint64_t> rooms) {
    for (int i = 1; i < plan.path_size(); ++i) {
      const std::pair<uint64_t, uint64_t> step{plan.path(i - 1).room_id(), plan.path(i).room_id()};
      if (step == rooms || step == std::pair{rooms.second, rooms.first}) return true;
    }
    return false;
  }

  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
  std::string scene_id_;
};

ServerProcess* ServiceSceneUpdateTest::server_ = nullptr;

TEST_F(ServiceSceneUpdateTest, AClosedDoorOnThePathIsNeverCrossedAndReopeningItRestoresTheOptimum) {
  const v1::PlanUpdate before = Optimum();
  EXPECT_EQ(before.scene_version(), 0u);
  const auto door = FirstPassage(before);
  ASSERT_NE(door.first, 0u) << "the optimal path crosses no door";
  const v1::SceneInfo loaded = Scene();
  v1::SceneInfo closed;
  ASSERT_TRUE(Update(Passage(door, true), &closed).ok());
  EXPECT_EQ(closed.version(), 1u);
  EXPECT_NE(closed.digest(), closed.loaded_digest());
  const uint64_t removed = Scene().updates(0).edges_removed();
  EXPECT_GT(removed, 0u);
  EXPECT_EQ(closed.num_edges() + removed, loaded.num_edges());

  const v1::PlanUpdate after = Optimum();
  EXPECT_EQ(after.scene_version(), 1u);
  EXPECT_FALSE(Crosses(after, door));
  EXPECT_GT(after.cost(), before.cost());
  v1::ValidatePathRequest validate;
  validate.set_scene_id(scene_id_);
  validate.set_mission_id("m");
  for (const v1::Waypoint& w : before.path()) validate.add_nodes(w.node());
  v1::ValidatePathResponse verdict;
  ASSERT_TRUE(stub_->ValidatePath(ContextWithTimeout(std::chrono::seconds(30)).get(), validate, &verdict).ok());
  EXPECT_FALSE(verdict.valid()) << "the old path goes through the closed door";

  v1::SceneInfo reopened;
  ASSERT_TRUE(Update(Passage(door, false), &reopened).ok());
  EXPECT_EQ(reopened.version(), 2u);
  EXPECT_EQ(reopened.digest(), reopened.loaded_digest());
  EXPECT_NEAR(Optimum().cost(), before.cost(), 1e-9 * before.cost());
}

TEST_F(ServiceSceneUpdateTest, ABadUpdateIsInvalidArgumentNamingTheFieldAndChangesNothing) {
  const v1::PlanUpdate plan = Optimum();
  const auto door = FirstPassage(plan);
  ASSERT_NE(door.first, 0u);
  const uint64_t floor = plan.path(0).floor_id();
  const auto expect_refused = [&](const v1::UpdateSceneRequest& request, const std::string& field) {
    const grpc::Status status = Update(request);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(field));
  };
  v1::UpdateSceneRequest request = Passage({door.first, 987654321}, true);
  expect_refused(request, "changes[0].close_passage.room_b");
  request = Passage({door.first, door.first}, true);
  expect_refused(request, "changes[0].close_passage");
  // A good first change and a bad second one: nothing applies.
  request = Passage(door, true);
  v1::CostScale* scale = request.add_changes()->mutable_scale_costs();
  scale->set_factor(0.5);
  scale->mutable_region()->set_floor_id(floor);
  scale->mutable_region()->mutable_disk()->set_radius(2);
  expect_refused(request, "changes[1].scale_costs.factor");
  request = Passage(door, true);
  v1::Region* region = request.add_changes()->mutable_block()->mutable_region();
  region->set_floor_id(floor);
  region->mutable_disk()->set_x(1e4);
  region->mutable_disk()->set_radius(1);
  expect_refused(request, "changes[1].block.region");
  request = Passage(door, true);
  request.add_changes()->mutable_unblock()->add_nodes(uint64_t{1} << 40);
  expect_refused(request, "changes[1].unblock.nodes[0]");
  request = Passage(door, true);
  request.add_changes();
  expect_refused(request, "changes[1] sets no change");
  request.clear_changes();
  expect_refused(request, "changes is empty");

  const v1::SceneInfo info = Scene();
  EXPECT_EQ(info.version(), 0u);
  EXPECT_EQ(info.updates_size(), 0);
  EXPECT_EQ(info.digest(), info.loaded_digest());
}

TEST_F(ServiceSceneUpdateTest, GetSceneListsTheVersionAndTheUpdatesAndAStaleExpectedVersionIsAborted) {
  const auto door = FirstPassage(Optimum());
  ASSERT_NE(door.first, 0u);
  v1::UpdateSceneRequest close = Passage(door, true);
  close.set_note("door closed");
  close.set_expected_version(0);
  ASSERT_TRUE(Update(close).ok());
  v1::UpdateSceneRequest block;
  block.set_scene_id(scene_id_);
  block.add_changes()->mutable_block()->add_nodes(kStart + 7);
  ASSERT_TRUE(Update(block).ok());
  const grpc::Status stale = Update(close);  // still expects version 0
  EXPECT_EQ(stale.error_code(), grpc::StatusCode::ABORTED) << stale.error_message();
  EXPECT_THAT(stale.error_message(), HasSubstr("is at version 2"));

  const v1::SceneInfo info = Scene();
  EXPECT_EQ(info.version(), 2u);
  ASSERT_EQ(info.updates_size(), 2);
  EXPECT_EQ(info.updates(0).version(), 1u);
  EXPECT_EQ(info.updates(0).note(), "door closed");
  EXPECT_GT(info.updates(0).edges_removed(), 0u);
  EXPECT_EQ(info.updates(1).nodes_blocked(), 1u);
  EXPECT_EQ(info.updates(1).digest(), info.digest());
  EXPECT_NE(info.updates(0).digest(), info.updates(1).digest());

  v1::PlanRequest from_blocked = Request();
  from_blocked.set_start_node(kStart + 7);
  const grpc::Status refused = RunPlan(*stub_, from_blocked).status;
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(refused.error_message(), HasSubstr("is blocked in version 2"));
}

TEST_F(ServiceSceneUpdateTest, PlansRacingUpdatesEachGetTheOptimumOfTheVersionTheyReport) {
  const v1::PlanUpdate open_plan = Optimum();
  const auto door = FirstPassage(open_plan);
  ASSERT_NE(door.first, 0u);
  ASSERT_TRUE(Update(Passage(door, true)).ok());
  const double closed_cost = Optimum().cost();
  ASSERT_TRUE(Update(Passage(door, false)).ok());  // version 2: open again; odd versions have the door closed

  std::atomic<bool> done{false};
  std::thread updater([&] {
    auto stub = NewConnectedPlannerStub(server_->address());
    for (int i = 0; i < 40 && !done.load(); ++i) {
      v1::SceneInfo ignored;
      const grpc::Status s =
          stub->UpdateScene(ContextWithTimeout(std::chrono::seconds(30)).get(), Passage(door, i % 2 == 0), &ignored);
      EXPECT_TRUE(s.ok()) << s.error_message();
    }
  });
  std::vector<std::thread> planners;
  std::atomic<int> plans{0};
  for (int t = 0; t < 15; ++t) {
    planners.emplace_back([&] {
      auto stub = NewConnectedPlannerStub(server_->address());
      for (int i = 0; i < 4; ++i) {
        const PlanRun run = RunPlan(*stub, Request());
        ASSERT_TRUE(run.status.ok()) << run.status.error_message();
        const v1::PlanUpdate& last = run.updates.back();
        ASSERT_EQ(last.status(), v1::OPTIMAL);
        const bool closed = last.scene_version() % 2 == 1;
        const double expected = closed ? closed_cost : open_plan.cost();
        EXPECT_NEAR(last.cost(), expected, 1e-9 * expected) << "version " << last.scene_version();
        EXPECT_FALSE(closed && Crosses(last, door)) << "version " << last.scene_version();
        plans.fetch_add(1);
      }
    });
  }
  for (std::thread& t : planners) t.join();
  done.store(true);
  updater.join();
  EXPECT_EQ(plans.load(), 60);
}

// A building large enough, and a mission long enough (6 objects in any order), that a plan is still searching when
// its first path arrives: the update lands mid-search, not after the plan has found its optimum.
// The first waypoint where `proposition` holds, or null.
const v1::Waypoint* FirstWhere(const v1::PlanUpdate& plan, const std::string& proposition) {
  for (const v1::Waypoint& w : plan.path()) {
    for (const std::string& p : w.propositions()) {
      if (p == proposition) return &w;
    }
  }
  return nullptr;
}

double PlanarDistance(const v1::Point& a, const v1::Point& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

TEST_F(ServiceSceneUpdateTest, AMovedObjectIsReachedWhereItNowIsAndARemovedOneMakesItsMissionInfeasible) {
  const v1::PlanUpdate before = Optimum();
  const v1::Waypoint* reached = FirstWhere(before, "reach(object_14)");
  ASSERT_NE(reached, nullptr);
  // Onto the start: the mission then only has to enter room 3.
  const v1::Point target = before.path(0).position();
  ASSERT_GT(PlanarDistance(reached->position(), target), 3.0) << "the object is not already near the start";
  v1::UpdateSceneRequest move;
  move.set_scene_id(scene_id_);
  move.add_changes()->mutable_move_object()->set_object_id(14);
  *move.mutable_changes(0)->mutable_move_object()->mutable_position() = target;
  v1::SceneInfo moved;
  ASSERT_TRUE(Update(move, &moved).ok());
  EXPECT_EQ(moved.version(), 1u);
  EXPECT_NE(moved.digest(), moved.loaded_digest());
  EXPECT_EQ(moved.num_objects(), Scene().num_objects());

  const v1::PlanUpdate after = Optimum();
  EXPECT_EQ(after.scene_version(), 1u);
  const v1::Waypoint* reached_now = FirstWhere(after, "reach(object_14)");
  ASSERT_NE(reached_now, nullptr);
  EXPECT_LT(PlanarDistance(reached_now->position(), target), 2.0);
  EXPECT_LT(after.cost(), before.cost());

  v1::UpdateSceneRequest remove;
  remove.set_scene_id(scene_id_);
  remove.add_changes()->set_remove_object(14);
  v1::SceneInfo removed;
  ASSERT_TRUE(Update(remove, &removed).ok());
  EXPECT_EQ(removed.num_objects() + 1, moved.num_objects());
  const PlanRun run = RunPlan(*stub_, Request());
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  EXPECT_EQ(run.updates.back().status(), v1::INFEASIBLE);
  EXPECT_THAT(run.updates.back().message(), HasSubstr("a scene update removed object 14"));
  const grpc::Status compile = testing::CompileFormula(*stub_, scene_id_, "again", "F reach(object_14)");
  EXPECT_EQ(compile.error_code(), grpc::StatusCode::NOT_FOUND) << compile.error_message();
  EXPECT_THAT(compile.error_message(), HasSubstr("a scene update removed it"));
}

TEST_F(ServiceSceneUpdateTest, AnAddedObjectCanBePlannedToAndTheMapShowsObjectsWhereTheyNowAre) {
  const v1::PlanUpdate before = Optimum();
  const v1::Waypoint* reached = FirstWhere(before, "reach(object_14)");
  ASSERT_NE(reached, nullptr);
  v1::UpdateSceneRequest update;
  update.set_scene_id(scene_id_);
  v1::NewObject* added = update.add_changes()->mutable_add_object();
  added->set_object_id(990001);
  added->set_name("parcel");
  *added->mutable_position() = before.path(before.path_size() / 2).position();
  added->mutable_size()->set_x(0.4);
  added->mutable_size()->set_y(0.4);
  added->add_affordances("pick up");
  v1::ObjectMove* move = update.add_changes()->mutable_move_object();
  move->set_object_id(14);
  *move->mutable_position() = before.path(0).position();
  v1::SceneInfo info;
  ASSERT_TRUE(Update(update, &info).ok());
  EXPECT_EQ(info.num_objects(), Scene().num_objects());
  ASSERT_TRUE(testing::CompileFormula(*stub_, scene_id_, "parcel", "F reach(object_990001) & F enter(room_3)").ok());
  v1::PlanRequest request = Request();
  request.set_mission_id("parcel");
  const PlanRun run = RunPlan(*stub_, request);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  ASSERT_EQ(run.updates.back().status(), v1::OPTIMAL) << run.updates.back().message();
  const v1::Waypoint* at_parcel = FirstWhere(run.updates.back(), "reach(object_990001)");
  ASSERT_NE(at_parcel, nullptr);
  EXPECT_LT(PlanarDistance(at_parcel->position(), added->position()), 2.0);

  // The map shows both where they now are.
  v1::GetSceneMapRequest map_request;
  map_request.set_scene_id(scene_id_);
  v1::SceneMap map;
  ASSERT_TRUE(stub_->GetSceneMap(ContextWithTimeout(std::chrono::seconds(30)).get(), map_request, &map).ok());
  int listed = 0;
  for (const v1::FloorMap& floor : map.floors()) {
    for (const v1::ObjectMap& object : floor.objects()) {
      const v1::Point& expected = object.object_id() == 14 ? before.path(0).position() : added->position();
      if (object.object_id() != 14 && object.object_id() != 990001) continue;
      ++listed;
      EXPECT_NEAR(object.position().x(), expected.x(), 1e-9) << "object " << object.object_id();
      EXPECT_NEAR(object.position().y(), expected.y(), 1e-9) << "object " << object.object_id();
    }
  }
  EXPECT_EQ(listed, 2);
}

TEST_F(ServiceSceneUpdateTest, ABadObjectChangeIsInvalidArgumentNamingTheFieldAndChangesNothing) {
  const v1::PlanUpdate plan = Optimum();
  const v1::Point on_map = plan.path(0).position();
  const auto expect_refused = [&](const v1::SceneChange& change, const std::string& field) {
    v1::UpdateSceneRequest request;
    request.set_scene_id(scene_id_);
    *request.add_changes() = change;
    const grpc::Status status = Update(request);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(field));
  };
  v1::SceneChange change;
  change.mutable_move_object()->set_object_id(987654321);
  *change.mutable_move_object()->mutable_position() = on_map;
  expect_refused(change, "changes[0].move_object.object_id");
  change.mutable_move_object()->set_object_id(14);
  change.mutable_move_object()->mutable_position()->set_x(1e5);
  expect_refused(change, "changes[0].move_object.position");
  change.mutable_move_object()->mutable_position()->set_x(std::nan(""));
  expect_refused(change, "changes[0].move_object.position.x");
  change.mutable_move_object()->clear_position();
  expect_refused(change, "changes[0].move_object.position is missing");
  change.Clear();
  change.mutable_add_object()->set_object_id(14);
  change.mutable_add_object()->set_name("chair");
  *change.mutable_add_object()->mutable_position() = on_map;
  expect_refused(change, "changes[0].add_object.object_id");
  change.mutable_add_object()->set_object_id(990002);
  change.mutable_add_object()->set_name("");
  expect_refused(change, "changes[0].add_object.name");
  change.mutable_add_object()->set_name("crate");
  change.mutable_add_object()->mutable_size()->set_x(-1);
  expect_refused(change, "changes[0].add_object.size.x");
  change.mutable_add_object()->mutable_size()->set_x(1);
  change.mutable_add_object()->set_room_id(987654321);
  expect_refused(change, "changes[0].add_object.room_id");
  change.Clear();
  change.set_remove_object(987654321);
  expect_refused(change, "changes[0].remove_object");

  const v1::SceneInfo info = Scene();
  EXPECT_EQ(info.version(), 0u);
  EXPECT_EQ(info.digest(), info.loaded_digest());
}

std::string Xyz(const v1::Point& p) { return absl::StrCat(p.x(), ",", p.y(), ",", p.z()); }

TEST_F(ServiceSceneUpdateTest, TheCliAddsMovesAndRemovesObjectsAndRefusesAMalformedFlag) {
  const v1::PlanUpdate plan = Optimum();
  const std::string cli = std::string(SGPLAN_BIN_DIR) + "/sgplan";
  const std::vector<std::string> update = {cli, "--server", server_->address(), "scene", "update", scene_id_};
  auto run = [&](std::vector<std::string> flags, std::string* out) {
    std::vector<std::string> argv = update;
    argv.insert(argv.end(), flags.begin(), flags.end());
    return testing::RunCommand(argv, out);
  };
  std::string out;
  EXPECT_EQ(run({"--add-object", "990003:crate@" + Xyz(plan.path(1).position()) + ":0.5,0.5,0.5"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("version 1"));
  EXPECT_EQ(run({"--move-object", "990003@" + Xyz(plan.path(plan.path_size() / 2).position())}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("version 2"));
  EXPECT_EQ(run({"--remove-object", "990003"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("version 3"));
  EXPECT_EQ(run({"--move-object", "14"}, &out), 2) << out;
  EXPECT_THAT(out, HasSubstr("--move-object takes OBJECT_ID@X,Y,Z"));
  EXPECT_EQ(run({"--remove-object", "990003"}, &out), 1) << out;
  EXPECT_THAT(out, HasSubstr("changes[0].remove_object"));

  const v1::SceneInfo info = Scene();
  ASSERT_EQ(info.updates_size(), 3);
  EXPECT_TRUE(info.updates(0).changes(0).has_add_object());
  EXPECT_EQ(info.updates(0).changes(0).add_object().name(), "crate");
  EXPECT_DOUBLE_EQ(info.updates(0).changes(0).add_object().size().x(), 0.5);
  EXPECT_TRUE(info.updates(1).changes(0).has_move_object());
  EXPECT_EQ(info.updates(2).changes(0).remove_object(), 990003u);
}

class ServiceSceneUpdateOnALargeBuildingTest : public ServiceSceneUpdateTest {
 protected:
  static void SetUpTestSuite() {
    root_ = new testing::TempDir();
    absl::StatusOr<scene::SceneGraph> big =
        scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(200000, 2, /*seed=*/7));
    ASSERT_TRUE(big.ok()) << big.status();
    ASSERT_TRUE(scene::WriteSceneFile(*big, root_->path() + "/big.pb").ok());
    formula_ = new std::string();
    for (size_t i = 0; i < 6; ++i) {
      const auto& objects = big->objects();
      absl::StrAppend(formula_, i > 0 ? " & " : "", "F reach(object_",
                      big->entity(objects[(2 * i + 1) * objects.size() / 12]).id, ")");
    }
    server_ = new ServerProcess(kServer, {"--data-root", root_->path()});
    ASSERT_TRUE(server_->Start()) << server_->output();
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    delete formula_;
    delete root_;
  }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }
  // Loads the building as `scene_id` with the mission as "m"; Request() plans it from node kStart.
  void LoadBig(const std::string& scene_id) {
    v1::LoadSceneRequest load;
    load.set_scene_id(scene_id);
    load.set_path(root_->path() + "/big.pb");
    v1::SceneInfo info;
    ASSERT_TRUE(stub_->LoadScene(ContextWithTimeout(std::chrono::seconds(120)).get(), load, &info).ok());
    ASSERT_TRUE(testing::CompileFormula(*stub_, scene_id, "m", *formula_).ok());
    scene_id_ = scene_id;
  }
  static testing::TempDir* root_;
  static std::string* formula_;
};

testing::TempDir* ServiceSceneUpdateOnALargeBuildingTest::root_ = nullptr;
std::string* ServiceSceneUpdateOnALargeBuildingTest::formula_ = nullptr;

TEST_F(ServiceSceneUpdateOnALargeBuildingTest, APlanStillSearchingWhenAnUpdateLandsFinishesOnItsOwnVersion) {
  // The optimum on an identical scene of its own: what the plan below must end with, and the door it crosses.
  ASSERT_NO_FATAL_FAILURE(LoadBig("twin"));
  const v1::PlanUpdate expected = Optimum();
  const auto door = FirstPassage(expected);
  ASSERT_NE(door.first, 0u) << "the optimal path crosses no door";

  ASSERT_NO_FATAL_FAILURE(LoadBig("big"));
  bool updated = false, landed_mid_search = false;
  const PlanRun run =
      RunPlan(*stub_, Request(), std::chrono::seconds(120), [&](const v1::PlanUpdate& update, grpc::ClientContext&) {
        if (updated) return;
        landed_mid_search = update.status() != v1::OPTIMAL;
        updated = Update(Passage(door, true)).ok();
      });
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_TRUE(updated);
  EXPECT_TRUE(landed_mid_search) << "the first path was already the optimum: the update landed after the search";
  EXPECT_EQ(Scene().version(), 1u);
  for (const v1::PlanUpdate& update : run.updates) EXPECT_EQ(update.scene_version(), 0u);
  EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL);
  EXPECT_NEAR(run.updates.back().cost(), expected.cost(), 1e-9 * expected.cost());

  const v1::PlanUpdate next = Optimum();
  EXPECT_EQ(next.scene_version(), 1u);
  EXPECT_FALSE(Crosses(next, door));
  EXPECT_GT(next.cost(), expected.cost());
}

}  // namespace
}  // namespace sgplan
