// Mission translation through the mock: the paper's missions, answered with the recorded GPT-4 outputs,
// give formulas identical to Spot_LTL_formula.txt (so equivalent); the checker's exact message is fed back
// and the second attempt succeeds; unknown ids are fed back; a clear give-up after N attempts.
#include <cstdio>

#include "absl/strings/str_join.h"
#include "gtest/gtest.h"
#include "llm_client/curl_transport.h"
#include "llm_client/mission_translator.h"
#include "llm_client/sqlite_response_cache.h"
#include "tests/llm/llm_test_config.h"
#include "tests/llm/mock_llm_server.h"
#include "tests/llm/word_prefix_checker.h"
#include "tests/support/paper_llm_inputs.h"

namespace sgplan::llm {
namespace {

using testing::MockConfig;
using testing::MockLlmServer;
using testing::MockReply;
using testing::WordPrefixChecker;

constexpr char kMission[] = "Go to the kitchen and then grab the mug.";
constexpr char kGrounded[] = "Go to room_3 and then reach object_7.";
constexpr char kGoodFormula[] = "['EVENTUALLY', 'AND', 'enter(room_3)', 'EVENTUALLY', 'reach(object_7)']";
constexpr char kBrokenFormula[] = "['EVENTUALLY', 'AND', 'enter(room_3)', 'EVENTUALLY']";

SceneContext SmallScene() {
  SceneContext scene;
  scene.hierarchy_yaml = "floor_0:\n  kitchen (room_3):\n    objects: [mug (object_7)]\n";
  scene.floor_ids = {0};
  scene.room_ids = {3};
  scene.object_ids = {7};
  scene.object_room = {{7, 3}};
  return scene;
}

class MissionTranslationTest : public ::testing::Test {
 protected:
  MissionTranslationTest() : client_(MockConfig(server_.base_url()), &transport_, nullptr) {
    absl::StatusOr<PromptLibrary> prompts = PromptLibrary::Builtin();
    EXPECT_TRUE(prompts.ok()) << prompts.status();
    prompts_ = *std::move(prompts);
  }
  MissionTranslator Translator(int attempts = 3, ChatClient* client = nullptr) {
    return MissionTranslator(client ? client : &client_, &prompts_, &checker_, attempts);
  }
  std::vector<testing::RecordedRequest> TranslationRequests() {
    std::vector<testing::RecordedRequest> out;
    for (auto& r : server_.requests()) {
      if (r.messages_text.find("prefix notation") != std::string::npos) out.push_back(r);
    }
    return out;
  }

  MockLlmServer server_;
  CurlTransport transport_;
  ChatClient client_;
  PromptLibrary prompts_;
  WordPrefixChecker checker_;
};

TEST_F(MissionTranslationTest, PaperMissionsGiveTheRecordedSpotFormulas) {
  if (testing::PaperScenesDir().empty()) GTEST_SKIP() << "paper scenes not found under " << SGPLAN_SHARED_DIR;
  int translated = 0;
  for (const char* scene_name : {"Allensville", "Benevolence"}) {
    std::optional<SceneContext> scene = testing::LoadPaperSceneContext(scene_name);
    ASSERT_TRUE(scene.has_value()) << scene_name;
    for (int number = 1; number <= 5; ++number) {
      std::optional<testing::PaperMission> mission = testing::LoadPaperMission(scene_name, number);
      ASSERT_TRUE(mission.has_value());
      SCOPED_TRACE(mission->dir);
      server_.AddRule("Mission: " + mission->nl_instructions_uuid, {MockReply::Answer(mission->gpt_formula)});
      server_.AddRule("Mission: " + mission->nl_instructions, {MockReply::Answer(mission->nl_instructions_uuid)});
      absl::StatusOr<TranslationResult> result = Translator().Translate(mission->nl_instructions, *scene);
      ASSERT_TRUE(result.ok()) << result.status();
      EXPECT_EQ(result->mission_unique, mission->nl_instructions_uuid);
      EXPECT_EQ(testing::RenameToNumberedPropositions(result->formula), mission->spot_formula);
      // ap_dict.txt numbers the propositions in the same order.
      for (size_t i = 0; i < result->formula.propositions.size(); ++i) {
        EXPECT_NE(mission->ap_dict.find("'" + result->formula.propositions[i] + "': 'p" + std::to_string(i + 1) + "'"),
                  std::string::npos)
            << result->formula.propositions[i];
      }
      ASSERT_EQ(result->attempts.size(), 2u);
      EXPECT_TRUE(result->attempts[0].accepted);
      EXPECT_TRUE(result->attempts[1].accepted);
      EXPECT_EQ(result->llm_calls, 2);
      EXPECT_GT(result->usage.total_tokens, 0);
      translated++;
    }
  }
  EXPECT_EQ(translated, 10);
}

TEST_F(MissionTranslationTest, TranslationPromptCarriesGroundedMissionEntitiesAndExamples) {
  server_.AddRule("Mission: " + std::string(kGrounded),
                  {MockReply::Answer("```\n" + std::string(kGoodFormula) + "\n```")});
  server_.AddRule(kMission, {MockReply::Answer(kGrounded)});
  absl::StatusOr<TranslationResult> result = Translator().Translate(kMission, SmallScene());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->mission_entities, (std::vector<std::string>{"room_3", "object_7"}));
  EXPECT_TRUE(result->formula.co_safe);
  std::vector<testing::RecordedRequest> translation = TranslationRequests();
  ASSERT_EQ(translation.size(), 1u);
  EXPECT_NE(translation[0].messages_text.find("Entities: [room_3, object_7]"), std::string::npos);
  EXPECT_NE(translation[0].messages_text.find("['EVENTUALLY', 'AND', 'enter(room_3)'"), std::string::npos);
  // The grounding request carried the attribute hierarchy.
  EXPECT_NE(server_.requests()[0].messages_text.find("kitchen (room_3)"), std::string::npos);
}

TEST_F(MissionTranslationTest, RepromptCarriesTheCheckersExactMessageAndSucceedsOnAttemptTwo) {
  server_.AddRule("Mission: " + std::string(kGrounded),
                  {MockReply::Answer(kBrokenFormula), MockReply::Answer(kGoodFormula)});
  server_.AddRule(kMission, {MockReply::Answer(kGrounded)});
  const std::string expected_message(checker_.Check(kBrokenFormula).status().message());
  ASSERT_FALSE(expected_message.empty());

  absl::StatusOr<TranslationResult> result = Translator().Translate(kMission, SmallScene());
  ASSERT_TRUE(result.ok()) << result.status();
  ASSERT_EQ(result->attempts.size(), 3u);  // grounding, rejected translation, accepted translation
  EXPECT_FALSE(result->attempts[1].accepted);
  EXPECT_EQ(result->attempts[1].verdict, expected_message);
  EXPECT_EQ(result->attempts[1].candidate, kBrokenFormula);
  EXPECT_TRUE(result->attempts[2].accepted);
  EXPECT_EQ(result->attempts[2].number, 2);
  EXPECT_EQ(result->candidate, kGoodFormula);

  std::vector<testing::RecordedRequest> translation = TranslationRequests();
  ASSERT_EQ(translation.size(), 2u);
  EXPECT_EQ(translation[0].messages_text.find(expected_message), std::string::npos);
  EXPECT_NE(translation[1].last_user_message.find(expected_message), std::string::npos);
  EXPECT_NE(translation[1].last_user_message.find(kBrokenFormula), std::string::npos);
}

TEST_F(MissionTranslationTest, UnknownIdsInTheFormulaAreFedBack) {
  server_.AddRule("Mission: " + std::string(kGrounded),
                  {MockReply::Answer("['EVENTUALLY', 'enter(room_999)']"), MockReply::Answer(kGoodFormula)});
  server_.AddRule(kMission, {MockReply::Answer(kGrounded)});
  absl::StatusOr<TranslationResult> result = Translator().Translate(kMission, SmallScene());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_NE(result->attempts[1].verdict.find("room_999"), std::string::npos);
  EXPECT_NE(TranslationRequests()[1].last_user_message.find("unknown entity ids (not in the scene): room_999"),
            std::string::npos);
}

TEST_F(MissionTranslationTest, GroundingWithUnknownIdsIsRepromptedToo) {
  server_.AddRule("Mission: " + std::string(kGrounded), {MockReply::Answer(kGoodFormula)});
  server_.AddRule(kMission,
                  {MockReply::Answer("Go to room_3 and then reach object_4242."), MockReply::Answer(kGrounded)});
  absl::StatusOr<TranslationResult> result = Translator().Translate(kMission, SmallScene());
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_FALSE(result->attempts[0].accepted);
  EXPECT_NE(result->attempts[0].verdict.find("object_4242"), std::string::npos);
  EXPECT_EQ(result->mission_unique, kGrounded);
}

TEST_F(MissionTranslationTest, GivesUpAfterNAttemptsShowingTheLastCandidate) {
  server_.AddRule("Mission: " + std::string(kGrounded), {MockReply::Answer(kBrokenFormula)});
  server_.AddRule(kMission, {MockReply::Answer(kGrounded)});
  absl::StatusOr<TranslationResult> result = Translator(3).Translate(kMission, SmallScene());
  ASSERT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
  const std::string message(result.status().message());
  EXPECT_NE(message.find("in 3 attempts"), std::string::npos) << message;
  EXPECT_NE(message.find("rephrase"), std::string::npos);
  EXPECT_NE(message.find(kBrokenFormula), std::string::npos);
  EXPECT_NE(message.find(std::string(checker_.Check(kBrokenFormula).status().message())), std::string::npos);
  EXPECT_EQ(TranslationRequests().size(), 3u);
}

TEST_F(MissionTranslationTest, EndpointErrorsPropagateWithTheStep) {
  server_.AddRule("", {MockReply::Error(401, "invalid api key")});
  absl::StatusOr<TranslationResult> result = Translator().Translate(kMission, SmallScene());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_NE(result.status().message().find("mission grounding"), std::string::npos);
}

TEST_F(MissionTranslationTest, CancelledTranslationStops) {
  server_.AddRule("", {MockReply::Answer(kGrounded)});
  CancellationToken cancel;
  cancel.Cancel();
  EXPECT_EQ(Translator().Translate(kMission, SmallScene(), &cancel).status().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(server_.request_count(), 0);
}

TEST_F(MissionTranslationTest, RepeatedTranslationIsServedFromTheCache) {
  server_.AddRule("Mission: " + std::string(kGrounded), {MockReply::Answer(kGoodFormula)});
  server_.AddRule(kMission, {MockReply::Answer(kGrounded)});
  const std::string path = ::testing::TempDir() + "translation_cache.db";
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  absl::StatusOr<std::unique_ptr<ResponseCache>> cache = SqliteResponseCache::Open(path, {});
  ASSERT_TRUE(cache.ok()) << cache.status();
  ChatClient cached_client(MockConfig(server_.base_url()), &transport_, cache->get());
  absl::StatusOr<TranslationResult> first = Translator(3, &cached_client).Translate(kMission, SmallScene());
  ASSERT_TRUE(first.ok()) << first.status();
  const int requests_after_first = server_.request_count();
  absl::StatusOr<TranslationResult> second = Translator(3, &cached_client).Translate(kMission, SmallScene());
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_EQ(server_.request_count(), requests_after_first);
  EXPECT_EQ(second->cache_hits, 2);
  EXPECT_EQ(second->usage.total_tokens, 0);
  EXPECT_EQ(second->formula.formula, first->formula.formula);
}

TEST(FormulaCandidateTest, ExtractsTheListFromProseAndFences) {
  EXPECT_EQ(ExtractFormulaCandidate("Sure! Here it is:\n```python\n['F', 'a']\n```\nDone."), "['F', 'a']");
  EXPECT_EQ(ExtractFormulaCandidate("LTL: ['AND', 'x', 'y']"), "['AND', 'x', 'y']");
  EXPECT_EQ(ExtractFormulaCandidate("  F enter(room_1) "), "F enter(room_1)");
}

}  // namespace
}  // namespace sgplan::llm
