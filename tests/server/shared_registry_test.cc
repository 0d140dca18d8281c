// Integration: two real sgplan-server replicas sharing one workflow registry on a private (append-only) Redis,
// as replicas behind a load balancer do. Every call of a workflow is answered right by either replica: a
// replica that lacks the scene or mission rebuilds it from its record (and logs it), to the same digest and the
// same optimum; a scene deleted through one is gone on the other; a replica started afresh and a restarted
// Redis still answer; concurrent calls on a cold replica rebuild once; a scene file changed since it was loaded is
// refused rather than planned on a different building.
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "tests/llm/redis_server_process.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::llm::testing::RedisServerProcess;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::sgplan::testing::TempDir;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
constexpr auto kCallTimeout = std::chrono::seconds(60);

struct Replica {
  std::unique_ptr<ServerProcess> process;
  std::unique_ptr<v1::ScenePlanner::Stub> stub;
};

class SharedRegistryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(redis_.Start(&error)) << error;
    WriteScene(/*seed=*/5);
    for (int i = 0; i < 2; ++i) ASSERT_NO_FATAL_FAILURE(StartReplica(i));
  }

  void WriteScene(uint32_t seed) {
    absl::StatusOr<scene::SceneGraph> scene =
        scene::GenerateBuilding(scene::GeneratorParams::ForNodeCount(4000, 2, seed));
    ASSERT_TRUE(scene.ok()) << scene.status();
    ASSERT_TRUE(scene::WriteSceneFile(*scene, root_.path() + "/building.pb").ok());
    room_ids_.clear();
    for (scene::EntityIndex room : scene->rooms()) room_ids_.push_back(scene->entity(room).id);
  }

  void StartReplica(int i) {
    replicas_[i].process = std::make_unique<ServerProcess>(
        kServer, std::vector<std::string>{"--listen", "127.0.0.1:0", "--data-root", root_.path(), "--registry-url",
                                          redis_.url(0)});
    ASSERT_TRUE(replicas_[i].process->Start()) << replicas_[i].process->output();
    replicas_[i].stub = NewPlannerStub(replicas_[i].process->address());
  }

  v1::ScenePlanner::Stub& On(int i) { return *replicas_[i].stub; }

  grpc::Status Load(int i, const std::string& id) {
    v1::LoadSceneRequest request;
    request.set_scene_id(id);
    request.set_path("building.pb");
    v1::SceneInfo info;
    return On(i).LoadScene(ContextWithTimeout(kCallTimeout).get(), request, &info);
  }

  grpc::Status Compile(int i, const std::string& scene_id, const std::string& mission_id) {
    v1::CompileMissionRequest request;
    request.set_scene_id(scene_id);
    request.set_mission_id(mission_id);
    request.set_formula(absl::StrCat("F(enter(room_", room_ids_[1], ") & F enter(room_", room_ids_.back(), "))"));
    v1::Mission mission;
    return On(i).CompileMission(ContextWithTimeout(kCallTimeout).get(), request, &mission);
  }

  PlanRun Plan(int i, const std::string& scene_id, const std::string& mission_id) {
    v1::PlanRequest request;
    request.set_scene_id(scene_id);
    request.set_mission_id(mission_id);
    request.set_start_node(0);
    return RunPlan(On(i), request, kCallTimeout);
  }

  double OptimumOn(int i, const std::string& scene_id, const std::string& mission_id) {
    const PlanRun run = Plan(i, scene_id, mission_id);
    EXPECT_TRUE(run.status.ok()) << "replica " << i << ": " << run.status.error_message();
    if (run.updates.empty()) return -1;
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL);
    return run.updates.back().cost();
  }

  std::vector<std::string> ListedOn(int i) {
    v1::ListScenesResponse listed;
    EXPECT_TRUE(On(i).ListScenes(ContextWithTimeout(kCallTimeout).get(), v1::ListScenesRequest(), &listed).ok());
    std::vector<std::string> ids;
    for (const v1::SceneInfo& info : listed.scenes()) ids.push_back(info.scene_id());
    return ids;
  }

  RedisServerProcess redis_{/*append_only=*/true};
  TempDir root_;
  std::vector<uint64_t> room_ids_;
  Replica replicas_[2];
};

TEST_F(SharedRegistryTest, EveryCallOfAWorkflowIsAnsweredByEitherReplica) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(1, "b", "m").ok());  // replica 1 never loaded b: it loads it from the record
  EXPECT_TRUE(replicas_[1].process->WaitForOutput("msg=\"rebuilt from the registry\" kind=scene scene=b"))
      << replicas_[1].process->output();
  const double optimum = OptimumOn(0, "b", "m");  // replica 0 never compiled m
  EXPECT_TRUE(replicas_[0].process->WaitForOutput("kind=mission scene=b mission=m")) << replicas_[0].process->output();
  EXPECT_GT(optimum, 0);
  EXPECT_EQ(OptimumOn(1, "b", "m"), optimum);

  const PlanRun run = Plan(1, "b", "m");
  ASSERT_TRUE(run.status.ok());
  v1::ValidatePathRequest validate;
  validate.set_scene_id("b");
  validate.set_mission_id("m");
  for (const v1::Waypoint& waypoint : run.updates.back().path()) validate.add_nodes(waypoint.node());
  v1::ValidatePathResponse verdict;
  ASSERT_TRUE(On(0).ValidatePath(ContextWithTimeout(kCallTimeout).get(), validate, &verdict).ok());
  EXPECT_TRUE(verdict.valid()) << verdict.reason();
  EXPECT_DOUBLE_EQ(verdict.cost(), optimum);

  v1::SceneInfo info0, info1;
  v1::GetSceneRequest get;
  get.set_scene_id("b");
  ASSERT_TRUE(On(0).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &info0).ok());
  ASSERT_TRUE(On(1).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &info1).ok());
  EXPECT_EQ(info0.digest(), info1.digest());
  EXPECT_EQ(ListedOn(0), std::vector<std::string>{"b"});
  EXPECT_EQ(ListedOn(1), std::vector<std::string>{"b"});
}

TEST_F(SharedRegistryTest, SceneDeletedThroughOneReplicaIsGoneOnTheOther) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(0, "b", "m").ok());
  ASSERT_GT(OptimumOn(1, "b", "m"), 0);  // replica 1 holds its own copy now
  v1::DeleteSceneRequest del;
  del.set_scene_id("b");
  v1::DeleteSceneResponse deleted;
  ASSERT_TRUE(On(0).DeleteScene(ContextWithTimeout(kCallTimeout).get(), del, &deleted).ok());
  EXPECT_TRUE(deleted.deleted());
  const PlanRun gone = Plan(1, "b", "m");
  EXPECT_EQ(gone.status.error_code(), grpc::StatusCode::NOT_FOUND) << gone.status.error_message();
  v1::SceneInfo info;
  v1::GetSceneRequest get;
  get.set_scene_id("b");
  EXPECT_EQ(On(1).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &info).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_TRUE(ListedOn(0).empty());
  EXPECT_TRUE(ListedOn(1).empty());
  // Deleting it again, through the other replica: nothing is left to delete.
  EXPECT_EQ(On(1).DeleteScene(ContextWithTimeout(kCallTimeout).get(), del, &deleted).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(SharedRegistryTest, AFreshReplicaAndARestartedRedisStillAnswer) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(0, "b", "m").ok());
  const double optimum = OptimumOn(0, "b", "m");
  replicas_[1].process->Stop(SIGKILL, std::chrono::seconds(5));
  ASSERT_NO_FATAL_FAILURE(StartReplica(1));  // as after a rollout or an OOM kill: it remembers nothing itself
  EXPECT_EQ(OptimumOn(1, "b", "m"), optimum);
  std::string error;
  ASSERT_TRUE(redis_.Restart(&error)) << error;
  EXPECT_EQ(OptimumOn(0, "b", "m"), optimum);
  EXPECT_EQ(OptimumOn(1, "b", "m"), optimum);
  ASSERT_TRUE(Compile(1, "b", "m2").ok());
  EXPECT_GT(OptimumOn(0, "b", "m2"), 0);
}

v1::UpdateSceneRequest CloseFirstDoor(const v1::PlanUpdate& plan, const std::string& scene_id) {
  v1::UpdateSceneRequest request;
  request.set_scene_id(scene_id);
  for (int i = 1; i < plan.path_size(); ++i) {
    const uint64_t a = plan.path(i - 1).room_id(), b = plan.path(i).room_id();
    if (a != 0 && b != 0 && a != b) {
      request.add_changes()->mutable_close_passage()->set_room_a(a);
      request.mutable_changes(0)->mutable_close_passage()->set_room_b(b);
      break;
    }
  }
  return request;
}

TEST_F(SharedRegistryTest, AnUpdateThroughOneReplicaIsReplayedByEveryOther) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(0, "b", "m").ok());
  ASSERT_GT(OptimumOn(1, "b", "m"), 0);  // replica 1 holds version 0 now
  const PlanRun before = Plan(0, "b", "m");
  ASSERT_TRUE(before.status.ok());
  const v1::UpdateSceneRequest close = CloseFirstDoor(before.updates.back(), "b");
  ASSERT_EQ(close.changes_size(), 1) << "the optimal path crosses no door";
  v1::SceneInfo updated;
  ASSERT_TRUE(On(0).UpdateScene(ContextWithTimeout(kCallTimeout).get(), close, &updated).ok());
  ASSERT_EQ(updated.version(), 1u);

  const auto final_on = [&](int i) {
    const PlanRun run = Plan(i, "b", "m");
    EXPECT_TRUE(run.status.ok()) << "replica " << i << ": " << run.status.error_message();
    return run.updates.empty() ? v1::PlanUpdate() : run.updates.back();
  };
  const v1::PlanUpdate on0 = final_on(0), on1 = final_on(1);
  EXPECT_EQ(on1.scene_version(), 1u);
  EXPECT_EQ(on1.status(), on0.status());
  EXPECT_NEAR(on1.cost(), on0.cost(), 1e-9 * on0.cost());
  EXPECT_TRUE(replicas_[1].process->WaitForOutput("scene=b")) << replicas_[1].process->output();
  v1::SceneInfo info1;
  v1::GetSceneRequest get;
  get.set_scene_id("b");
  ASSERT_TRUE(On(1).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &info1).ok());
  EXPECT_EQ(info1.version(), 1u);
  EXPECT_EQ(info1.digest(), updated.digest());
  ASSERT_EQ(info1.updates_size(), 1);

  // The next update through the other replica builds on version 1 (the registry's conditional write accepts it);
  // one that expects version 0 is refused.
  v1::UpdateSceneRequest reopen = close;
  *reopen.mutable_changes(0)->mutable_open_passage() = close.changes(0).close_passage();
  reopen.set_expected_version(1);
  v1::SceneInfo reopened;
  ASSERT_TRUE(On(1).UpdateScene(ContextWithTimeout(kCallTimeout).get(), reopen, &reopened).ok());
  EXPECT_EQ(reopened.version(), 2u);
  EXPECT_EQ(reopened.digest(), reopened.loaded_digest());
  v1::UpdateSceneRequest stale = close;
  stale.set_expected_version(0);
  EXPECT_EQ(On(0).UpdateScene(ContextWithTimeout(kCallTimeout).get(), stale, &updated).error_code(),
            grpc::StatusCode::ABORTED);

  // A replica started afresh loads the scene from its record and replays both updates.
  replicas_[0].process->Stop(SIGKILL, std::chrono::seconds(5));
  ASSERT_NO_FATAL_FAILURE(StartReplica(0));
  const v1::PlanUpdate fresh = final_on(0);
  EXPECT_EQ(fresh.scene_version(), 2u);
  EXPECT_NEAR(fresh.cost(), before.updates.back().cost(), 1e-9 * before.updates.back().cost());
}

// The updates are a list of their own in the registry, not part of the scene's record that every call reads: no
// listing carries them, UpdateScene answers the one it applied, GetScene all; a scene deleted and loaded again
// starts a new list.
TEST_F(SharedRegistryTest, UpdatesAreListedApartAndANewLoadStartsTheirListAfresh) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(0, "b", "m").ok());
  const PlanRun before = Plan(0, "b", "m");
  ASSERT_TRUE(before.status.ok());
  const v1::UpdateSceneRequest close = CloseFirstDoor(before.updates.back(), "b");
  ASSERT_EQ(close.changes_size(), 1) << "the optimal path crosses no door";
  v1::UpdateSceneRequest reopen = close;
  *reopen.mutable_changes(0)->mutable_open_passage() = close.changes(0).close_passage();
  v1::SceneInfo updated;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(On(0).UpdateScene(ContextWithTimeout(kCallTimeout).get(), k % 2 == 0 ? close : reopen, &updated).ok());
    ASSERT_EQ(updated.updates_size(), 1) << "UpdateScene answers the update it applied";
    EXPECT_EQ(updated.updates(0).version(), k + 1u);
  }
  for (int i = 0; i < 2; ++i) {
    v1::ListScenesResponse listed;
    ASSERT_TRUE(On(i).ListScenes(ContextWithTimeout(kCallTimeout).get(), v1::ListScenesRequest(), &listed).ok());
    ASSERT_EQ(listed.scenes_size(), 1);
    EXPECT_EQ(listed.scenes(0).version(), 3u) << "replica " << i;
    EXPECT_EQ(listed.scenes(0).updates_size(), 0) << "replica " << i;
  }
  v1::GetSceneRequest get;
  get.set_scene_id("b");
  v1::SceneInfo on1;
  const grpc::Status got = On(1).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &on1);  // replays all three
  ASSERT_TRUE(got.ok()) << got.error_code() << ": " << got.error_message();
  EXPECT_EQ(on1.version(), 3u);
  EXPECT_EQ(on1.digest(), updated.digest());
  ASSERT_EQ(on1.updates_size(), 3);

  // Deleted and loaded again through replica 1, then updated once: replica 0 replays one update onto the new load.
  v1::DeleteSceneRequest drop;
  drop.set_scene_id("b");
  v1::DeleteSceneResponse dropped;
  ASSERT_TRUE(On(1).DeleteScene(ContextWithTimeout(kCallTimeout).get(), drop, &dropped).ok());
  ASSERT_TRUE(Load(1, "b").ok());
  ASSERT_TRUE(Compile(1, "b", "m").ok());
  ASSERT_TRUE(On(1).UpdateScene(ContextWithTimeout(kCallTimeout).get(), close, &updated).ok());
  EXPECT_EQ(updated.version(), 1u);
  v1::SceneInfo on0;
  ASSERT_TRUE(On(0).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &on0).ok());
  EXPECT_EQ(on0.version(), 1u);
  EXPECT_EQ(on0.digest(), updated.digest());
  EXPECT_EQ(on0.updates_size(), 1);
  EXPECT_EQ(Plan(0, "b", "m").updates.back().scene_version(), 1u);
}

// An UpdateScene change adding object `id` at `position`.
v1::SceneChange AddObject(uint64_t id, const v1::Point& position) {
  v1::SceneChange change;
  change.mutable_add_object()->set_object_id(id);
  change.mutable_add_object()->set_name("parcel");
  *change.mutable_add_object()->mutable_position() = position;
  return change;
}

TEST_F(SharedRegistryTest, ObjectsMovedAddedAndRemovedReplayToTheSameDigestAndOptimumOnAnotherReplica) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(0, "b", "m").ok());
  const PlanRun before = Plan(0, "b", "m");
  ASSERT_TRUE(before.status.ok());
  const v1::PlanUpdate& path = before.updates.back();
  ASSERT_GT(path.path_size(), 10);
  v1::UpdateSceneRequest add;
  add.set_scene_id("b");
  *add.add_changes() = AddObject(990001, path.path(path.path_size() / 3).position());
  *add.add_changes() = AddObject(990002, path.path(path.path_size() / 2).position());
  v1::UpdateSceneRequest change;
  change.set_scene_id("b");
  v1::ObjectMove* move = change.add_changes()->mutable_move_object();
  move->set_object_id(990001);
  *move->mutable_position() = path.path(path.path_size() - 2).position();
  change.add_changes()->set_remove_object(990002);
  v1::SceneInfo updated;
  ASSERT_TRUE(On(0).UpdateScene(ContextWithTimeout(kCallTimeout).get(), add, &updated).ok());
  ASSERT_TRUE(On(0).UpdateScene(ContextWithTimeout(kCallTimeout).get(), change, &updated).ok());
  EXPECT_EQ(updated.version(), 2u);

  v1::GetSceneRequest get;
  get.set_scene_id("b");
  v1::SceneInfo on1;
  const grpc::Status got = On(1).GetScene(ContextWithTimeout(kCallTimeout).get(), get, &on1);  // replays both
  ASSERT_TRUE(got.ok()) << got.error_code() << ": " << got.error_message();
  EXPECT_EQ(on1.digest(), updated.digest());
  EXPECT_EQ(on1.num_objects(), updated.num_objects());
  double optimum[2] = {-1, -1};
  for (int i = 0; i < 2; ++i) {
    v1::CompileMissionRequest compile;
    compile.set_scene_id("b");
    compile.set_mission_id("parcel");
    compile.set_formula("F reach(object_990001)");
    v1::Mission mission;
    ASSERT_TRUE(On(i).CompileMission(ContextWithTimeout(kCallTimeout).get(), compile, &mission).ok());
    optimum[i] = OptimumOn(i, "b", "parcel");
    compile.set_formula("F reach(object_990002)");
    const grpc::Status removed = On(i).CompileMission(ContextWithTimeout(kCallTimeout).get(), compile, &mission);
    EXPECT_EQ(removed.error_code(), grpc::StatusCode::NOT_FOUND) << "replica " << i << ": " << removed.error_message();
  }
  EXPECT_GT(optimum[0], 0);
  EXPECT_EQ(optimum[1], optimum[0]);
}

// Occurrences of `needle` in `text`.
int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST_F(SharedRegistryTest, ConcurrentCallsOnAColdReplicaRebuildOnce) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_TRUE(Compile(0, "b", "m").ok());
  const double optimum = OptimumOn(0, "b", "m");
  std::vector<std::thread> calls;
  std::vector<double> optima(4, -1);
  for (int i = 0; i < 4; ++i) {
    calls.emplace_back([this, i, &optima] {
      const PlanRun run = Plan(1, "b", "m");
      if (run.status.ok() && !run.updates.empty()) optima[i] = run.updates.back().cost();
    });
  }
  for (std::thread& call : calls) call.join();
  for (double cost : optima) EXPECT_EQ(cost, optimum);
  const std::string& log = replicas_[1].process->output();
  EXPECT_EQ(Count(log, "kind=scene scene=b"), 1) << log;
  EXPECT_EQ(Count(log, "kind=mission scene=b mission=m"), 1) << log;
}

TEST_F(SharedRegistryTest, InlineSceneIsRecordedForEveryReplica) {
  v1::LoadSceneRequest request;
  request.set_scene_id("inline");
  *request.mutable_scene() = testing::DemoSceneMessage();
  v1::SceneInfo info;
  ASSERT_TRUE(On(0).LoadScene(ContextWithTimeout(kCallTimeout).get(), request, &info).ok());
  v1::CompileMissionRequest compile;
  compile.set_scene_id("inline");
  compile.set_mission_id("m");
  compile.set_formula("F enter(room_20)");
  v1::Mission mission;
  const grpc::Status compiled = On(1).CompileMission(ContextWithTimeout(kCallTimeout).get(), compile, &mission);
  ASSERT_TRUE(compiled.ok()) << compiled.error_message();
  EXPECT_GT(OptimumOn(0, "inline", "m"), 0);
}

TEST_F(SharedRegistryTest, SceneFileChangedSinceItWasLoadedIsRefusedNotPlanned) {
  ASSERT_TRUE(Load(0, "b").ok());
  ASSERT_NO_FATAL_FAILURE(WriteScene(/*seed=*/6));  // another building under the same name
  ASSERT_TRUE(Compile(0, "b", "m").ok());           // replica 0 plans on the copy it loaded
  const grpc::Status refused = Compile(1, "b", "m");
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << refused.error_message();
  EXPECT_THAT(refused.error_message(), HasSubstr("digest"));
  EXPECT_THAT(refused.error_message(), HasSubstr("LoadScene it again"));
}

}  // namespace
}  // namespace sgplan
