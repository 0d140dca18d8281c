// Guidance generation through the mock: answers given as XML reproduce the reference guide table of a paper
// mission; prompts carry the hierarchy, functions, example, current room and remaining mission; several
// requests are in flight at once but never more than the bound; failures leave guides unanswered.
#include <set>

#include "absl/strings/str_cat.h"
#include "core/guide/guide_yaml.h"
#include "gtest/gtest.h"
#include "llm_client/curl_transport.h"
#include "llm_client/guidance_generator.h"
#include "tests/llm/llm_test_config.h"
#include "tests/llm/mock_llm_server.h"
#include "tests/support/paper_llm_inputs.h"

namespace sgplan::llm {
namespace {

using guide::Guide;
using guide::GuideCall;
using guide::GuideTable;
using testing::MockConfig;
using testing::MockLlmServer;
using testing::MockReply;

std::string RemainingText(int32_t state) { return absl::StrCat("finish the tasks of state ", state, "."); }

std::string AsXml(const Guide& guide) {
  std::string xml = "Here is the plan.\n```xml\n<plan>\n";
  for (const GuideCall& c : guide.calls) {
    if (c.kind == GuideCall::Kind::kMove) {
      absl::StrAppend(&xml, "  <move from=\"room_", c.first, "\" to=\"room_", c.second, "\"/>\n");
    } else {
      absl::StrAppend(&xml, "  <reach room=\"room_", c.first, "\" object=\"object_", c.second, "\"/>\n");
    }
  }
  return xml + "</plan>\n```";
}

SceneContext SmallScene() {
  SceneContext scene;
  scene.hierarchy_yaml = "floor_0:\n  room_1: {connects: [room_2]}\n  room_2: {objects: [object_5]}\n";
  scene.room_ids = {1, 2};
  scene.object_ids = {5};
  scene.room_names = {{1, "hall"}, {2, "kitchen"}};
  return scene;
}

class GuidanceGenerationTest : public ::testing::Test {
 protected:
  GuidanceGenerationTest() : client_(MockConfig(server_.base_url()), &transport_, nullptr) {
    prompts_ = *PromptLibrary::Builtin();
  }
  MockLlmServer server_;
  CurlTransport transport_;
  ChatClient client_;
  PromptLibrary prompts_;
};

TEST_F(GuidanceGenerationTest, ReproducesTheReferenceGuideTableOfAPaperMission) {
  std::optional<SceneContext> scene = testing::LoadPaperSceneContext("Benevolence");
  if (!scene) GTEST_SKIP() << "paper scenes not found under " << SGPLAN_SHARED_DIR;
  absl::StatusOr<GuideTable> reference =
      guide::ReadGuideTableFile(testing::PaperScenesDir() + "/Benevolence/missions/1/llm_heuristic.yaml");
  ASSERT_TRUE(reference.ok()) << reference.status();

  GuidanceJob job;
  job.scene = &*scene;
  job.mission = "Visit room_2 and avoid object_27, then go to room_13 and sit on object_43.";
  std::set<int32_t> states;
  std::set<int64_t> rooms;
  int unanswered = 0;
  for (const auto& [key, guide] : reference->entries()) {
    if (!guide.answered) ++unanswered;
    rooms.insert(key.room);
    states.insert(key.state);
    const std::string label = absl::StrCat("room_", key.room, " (", scene->room_names[key.room], ")");
    const std::string when =
        absl::StrCat("The robot is in ", label, ".\nRemaining mission: ", RemainingText(key.state));
    // A reference guide without an answer is scripted as an endpoint refusal.
    MockReply reply = guide.answered ? MockReply::Answer(AsXml(guide)) : MockReply::Error(400, "refused");
    // Long enough that requests overlap even on a loaded machine (the bound is what is checked).
    reply.delay = absl::Milliseconds(30);
    server_.AddRule(when, {reply});
  }
  job.rooms.assign(rooms.begin(), rooms.end());
  for (int32_t q : states) job.states.push_back({q, RemainingText(q)});
  ASSERT_EQ(job.rooms.size() * job.states.size(), reference->size()) << "the reference covers every (room, state)";

  GuidanceGenerator generator(&client_, &prompts_, 4);
  absl::StatusOr<GuidanceResult> result = generator.Generate(job);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->table, *reference);
  EXPECT_EQ(guide::GuideTableToYaml(result->table), guide::GuideTableToYaml(*reference));
  EXPECT_EQ(result->stats.requests, static_cast<int>(reference->size()));
  EXPECT_EQ(result->stats.calls_dropped_invalid + result->stats.calls_dropped_unknown, 0);
  EXPECT_EQ(result->stats.failed, unanswered);  // the reference's unanswered guides, scripted as refusals
  EXPECT_GT(server_.max_in_flight(), 1);
  EXPECT_LE(server_.max_in_flight(), 4);
}

TEST_F(GuidanceGenerationTest, PromptCarriesHierarchyFunctionsExampleRoomAndRemainingMission) {
  server_.AddRule("", {MockReply::Answer("<plan><move from=\"room_1\" to=\"room_2\"/></plan>")});
  SceneContext scene = SmallScene();
  GuidanceJob job{&scene, "Go to room_2 and reach object_5.", {1}, {{3, "visit room_2 and reach object_5"}}};
  absl::StatusOr<GuidanceResult> result = GuidanceGenerator(&client_, &prompts_, 2).Generate(job);
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(server_.request_count(), 1);
  const std::string text = server_.requests()[0].messages_text;
  EXPECT_NE(text.find("room_1: {connects: [room_2]}"), std::string::npos);
  EXPECT_NE(text.find("move(room_a, room_b)"), std::string::npos);
  EXPECT_NE(text.find("reach(room, object)"), std::string::npos);
  EXPECT_NE(text.find("Example."), std::string::npos);
  EXPECT_NE(text.find("The robot is in room_1 (hall)."), std::string::npos);
  EXPECT_NE(text.find("Remaining mission: visit room_2 and reach object_5"), std::string::npos);
  EXPECT_EQ(result->table.Find(1, 3)->calls, (std::vector<GuideCall>{GuideCall::Move(1, 2)}));
}

TEST_F(GuidanceGenerationTest, KeepsSeveralRequestsInFlightWithinTheBound) {
  MockReply slow = MockReply::Answer("<plan></plan>");
  slow.delay = absl::Milliseconds(150);
  server_.AddRule("", {slow});
  SceneContext scene = SmallScene();
  GuidanceJob job{&scene, "m", {1, 2}, {{0, "a"}, {1, "b"}, {2, "c"}, {4, "d"}}};
  absl::StatusOr<GuidanceResult> result = GuidanceGenerator(&client_, &prompts_, 3).Generate(job);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->table.size(), 8u);
  EXPECT_EQ(server_.request_count(), 8);
  EXPECT_GE(server_.max_in_flight(), 2);
  EXPECT_LE(server_.max_in_flight(), 3);
}

TEST_F(GuidanceGenerationTest, MessyAnswersAreParsedAndDropsCounted) {
  server_.AddRule(
      "", {MockReply::Answer("Okay!\n<plan>\n <move from='room_1' to='room_2'/>\n <move from='room_2' to='room_99'/>\n"
                             " <reach room='room_2'/>\n <reach room='room_2' object='object_5'/>\n</plan>")});
  SceneContext scene = SmallScene();
  GuidanceJob job{&scene, "m", {1}, {{1, "x"}}};
  absl::StatusOr<GuidanceResult> result = GuidanceGenerator(&client_, &prompts_, 1).Generate(job);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->table.Find(1, 1)->calls, (std::vector<GuideCall>{GuideCall::Move(1, 2), GuideCall::Reach(2, 5)}));
  EXPECT_EQ(result->stats.calls_kept, 2);
  EXPECT_EQ(result->stats.calls_dropped_unknown, 1);
  EXPECT_EQ(result->stats.calls_dropped_invalid, 1);
}

TEST_F(GuidanceGenerationTest, FailedRequestsLeaveGuidesUnansweredAndAllFailedIsAnError) {
  server_.AddRule("The robot is in room_2", {MockReply::Error(500, "down")});
  server_.AddRule("", {MockReply::Answer("<plan></plan>")});
  SceneContext scene = SmallScene();
  GuidanceJob job{&scene, "m", {1, 2}, {{1, "x"}}};
  absl::StatusOr<GuidanceResult> result = GuidanceGenerator(&client_, &prompts_, 2).Generate(job);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_TRUE(result->table.Find(1, 1)->answered);
  EXPECT_FALSE(result->table.Find(2, 1)->answered);
  EXPECT_EQ(result->stats.failed, 1);
  EXPECT_NE(result->stats.first_error.find("down"), std::string::npos);

  GuidanceJob only_failing{&scene, "m", {2}, {{1, "x"}}};
  absl::StatusOr<GuidanceResult> failed = GuidanceGenerator(&client_, &prompts_, 2).Generate(only_failing);
  EXPECT_EQ(failed.status().code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(failed.status().message().find("all 1 requests failed"), std::string::npos);
}

TEST_F(GuidanceGenerationTest, RejectsRoomsOutsideTheSceneAndHonoursCancellation) {
  SceneContext scene = SmallScene();
  GuidanceJob job{&scene, "m", {1, 42}, {{1, "x"}}};
  absl::StatusOr<GuidanceResult> bad = GuidanceGenerator(&client_, &prompts_, 2).Generate(job);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("room_42"), std::string::npos);

  CancellationToken cancel;
  cancel.Cancel();
  GuidanceJob ok_job{&scene, "m", {1, 2}, {{1, "x"}}};
  EXPECT_EQ(GuidanceGenerator(&client_, &prompts_, 2).Generate(ok_job, &cancel).status().code(),
            absl::StatusCode::kCancelled);
  EXPECT_EQ(server_.request_count(), 0);
}

}  // namespace
}  // namespace sgplan::llm
