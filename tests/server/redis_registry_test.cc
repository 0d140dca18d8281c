// RedisRegistry against a private redis-server: records round-trip; a mission recorded again loses its guide;
// deleting a scene removes its missions and guides; an append-only Redis keeps every record across a restart;
// a connection that Redis dropped is reopened for the next call; a corrupt record is DATA_LOSS naming its key;
// an unreachable Redis or a malformed URL refuses to open.
#include "server/redis_registry.h"

#include <hiredis/hiredis.h>

#include <gtest/gtest.h>

#include "tests/llm/redis_server_process.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::llm::testing::RedisServerProcess;

v1::SceneRecord SceneRecordFor(const std::string& id, const std::string& digest) {
  v1::SceneRecord record;
  record.set_scene_id(id);
  record.mutable_info()->set_scene_id(id);
  record.mutable_info()->set_digest(digest);
  record.set_generation(NewRecordGeneration());
  return record;
}

v1::MissionRecord MissionRecordFor(const std::string& id, const std::string& formula) {
  v1::MissionRecord record;
  record.set_mission_id(id);
  record.set_generation(NewRecordGeneration());
  record.set_formula_infix(formula);
  record.mutable_reply()->set_formula_infix(formula);
  return record;
}

class RedisRegistryTest : public ::testing::Test {
 protected:
  void Open(bool append_only = false) {
    redis_ = std::make_unique<RedisServerProcess>(append_only);
    std::string error;
    ASSERT_TRUE(redis_->Start(&error)) << error;
    absl::StatusOr<std::unique_ptr<WorkflowRegistry>> registry = OpenWorkflowRegistry(redis_->url(3));
    ASSERT_TRUE(registry.ok()) << registry.status();
    ASSERT_NE(*registry, nullptr);
    registry_ = *std::move(registry);
  }

  std::unique_ptr<RedisServerProcess> redis_;
  std::unique_ptr<WorkflowRegistry> registry_;
};

TEST_F(RedisRegistryTest, RecordsRoundTripAndFindReadsSceneMissionAndGuideGeneration) {
  Open();
  v1::LoadSceneRequest request;
  request.set_scene_id("s1");
  request.set_path("scenes/demo.pb");
  const v1::SceneRecord scene = SceneRecordFor("s1", "abc");
  ASSERT_TRUE(registry_->PutScene(scene, request).ok());
  const v1::MissionRecord mission = MissionRecordFor("m1", "F enter(room_2)");
  ASSERT_TRUE(registry_->PutMission("s1", mission).ok());

  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find("s1", "m1");
  ASSERT_TRUE(found.ok()) << found.status();
  ASSERT_TRUE(found->scene.has_value());
  EXPECT_EQ(found->scene->generation(), scene.generation());
  EXPECT_EQ(found->scene->info().digest(), "abc");
  ASSERT_TRUE(found->mission.has_value());
  EXPECT_EQ(found->mission->formula_infix(), "F enter(room_2)");
  EXPECT_EQ(found->guide_generation, "");
  absl::StatusOr<std::optional<v1::LoadSceneRequest>> stored = registry_->FindSceneRequest("s1");
  ASSERT_TRUE(stored.ok() && stored->has_value());
  EXPECT_EQ((*stored)->path(), "scenes/demo.pb");

  v1::GuideRecord guide;
  guide.set_generation("g1");
  guide.set_guide_yaml("0: {}\n");
  ASSERT_TRUE(registry_->PutGuide("s1", "m1", guide).ok());
  EXPECT_EQ(registry_->Find("s1", "m1")->guide_generation, "g1");
  EXPECT_EQ((*registry_->FindGuide("s1", "m1"))->guide_yaml(), "0: {}\n");

  // Compiled again under the same id: the guide was for the old automaton.
  ASSERT_TRUE(registry_->PutMission("s1", MissionRecordFor("m1", "F enter(room_3)")).ok());
  EXPECT_EQ(registry_->Find("s1", "m1")->guide_generation, "");
  EXPECT_FALSE(registry_->FindGuide("s1", "m1")->has_value());
  EXPECT_EQ(registry_->Find("s1", "m1")->mission->formula_infix(), "F enter(room_3)");

  EXPECT_FALSE(registry_->Find("s1", "other")->mission.has_value());
  EXPECT_FALSE(registry_->Find("other", "")->scene.has_value());
}

TEST_F(RedisRegistryTest, DeletingASceneRemovesItsMissionsAndGuidesAndItsListing) {
  Open();
  ASSERT_TRUE(registry_->PutScene(SceneRecordFor("a", "d1"), v1::LoadSceneRequest()).ok());
  ASSERT_TRUE(registry_->PutScene(SceneRecordFor("b", "d2"), v1::LoadSceneRequest()).ok());
  ASSERT_TRUE(registry_->PutMission("a", MissionRecordFor("m", "F x")).ok());
  v1::GuideRecord guide;
  guide.set_generation("g");
  ASSERT_TRUE(registry_->PutGuide("a", "m", guide).ok());
  absl::StatusOr<std::vector<v1::SceneRecord>> listed = registry_->ListScenes();
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(listed->size(), 2u);

  ASSERT_TRUE(registry_->DeleteScene("a").ok());
  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find("a", "m");
  ASSERT_TRUE(found.ok());
  EXPECT_FALSE(found->scene.has_value());
  EXPECT_FALSE(found->mission.has_value());
  EXPECT_EQ(found->guide_generation, "");
  EXPECT_FALSE(registry_->FindSceneRequest("a")->has_value());
  listed = registry_->ListScenes();
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ(listed->front().scene_id(), "b");
}

TEST_F(RedisRegistryTest, AppendOnlyRedisKeepsTheRecordsAcrossARestart) {
  Open(/*append_only=*/true);
  const v1::SceneRecord scene = SceneRecordFor("s", "d");
  ASSERT_TRUE(registry_->PutScene(scene, v1::LoadSceneRequest()).ok());
  ASSERT_TRUE(registry_->PutMission("s", MissionRecordFor("m", "F y")).ok());
  std::string error;
  ASSERT_TRUE(redis_->Restart(&error)) << error;
  // The first call after the restart reconnects by itself: no error reaches the caller.
  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find("s", "m");
  ASSERT_TRUE(found.ok()) << found.status();
  ASSERT_TRUE(found->scene.has_value());
  EXPECT_EQ(found->scene->generation(), scene.generation());
  ASSERT_TRUE(found->mission.has_value());
  EXPECT_EQ(found->mission->formula_infix(), "F y");
}

TEST_F(RedisRegistryTest, CorruptRecordIsDataLossNamingItsKey) {
  Open();
  redisContext* raw = redisConnect("127.0.0.1", redis_->port());
  ASSERT_TRUE(raw != nullptr && raw->err == 0);
  freeReplyObject(redisCommand(raw, "SELECT 3"));
  freeReplyObject(redisCommand(raw, "SET sgplan:registry:v1:scene:bad %b", "\xff\xff\xff", size_t{3}));
  redisFree(raw);
  absl::StatusOr<WorkflowRegistry::Found> found = registry_->Find("bad", "");
  EXPECT_TRUE(absl::IsDataLoss(found.status())) << found.status();
  EXPECT_NE(found.status().message().find("sgplan:registry:v1:scene:bad"), absl::string_view::npos) << found.status();
}

TEST(RedisRegistryOpen, UnreachableOrMalformedUrlsRefuseToOpen) {
  EXPECT_EQ(*OpenWorkflowRegistry(""), nullptr);
  EXPECT_EQ(*OpenWorkflowRegistry("none"), nullptr);
  EXPECT_TRUE(absl::IsInvalidArgument(OpenWorkflowRegistry("http://127.0.0.1:1").status()));
  EXPECT_TRUE(absl::IsInvalidArgument(OpenWorkflowRegistry("redis://127.0.0.1:99999").status()));
  absl::StatusOr<std::unique_ptr<WorkflowRegistry>> closed = OpenWorkflowRegistry("redis://127.0.0.1:1/0");
  EXPECT_TRUE(absl::IsUnavailable(closed.status())) << closed.status();
}

}  // namespace
}  // namespace sgplan::server
