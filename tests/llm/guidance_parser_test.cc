// Tolerant parsing of guidance answers: prose, code fences, whitespace and case ignored; element and call-text
// forms read; invalid calls and unknown ids dropped and counted.
#include "llm_client/guidance_parser.h"
#include "gtest/gtest.h"

namespace sgplan::llm {
namespace {

using guide::GuideCall;

SceneContext Scene() {
  SceneContext scene;
  scene.room_ids = {1, 2, 9, 10};
  scene.object_ids = {41, 42};
  scene.object_room = {{41, 2}, {42, 10}};
  return scene;
}

TEST(GuidanceParserTest, ReadsElementCallsInsideProseAndFences) {
  ParsedGuidance parsed = ParseGuidanceAnswer(R"(Sure! Here is the plan:
```xml
<plan>
  <move from="room_1" to="room_9"/>
  <move from="room_9" to="room_2" />
  <reach room="room_2" object="object_41"/>
</plan>
```
Let me know if you need anything else.)",
                                              Scene());
  EXPECT_EQ(parsed.calls,
            (std::vector<GuideCall>{GuideCall::Move(1, 9), GuideCall::Move(9, 2), GuideCall::Reach(2, 41)}));
  EXPECT_EQ(parsed.dropped_invalid, 0);
  EXPECT_EQ(parsed.dropped_unknown, 0);
}

TEST(GuidanceParserTest, ReadsContentAndCallTextForms) {
  ParsedGuidance parsed = ParseGuidanceAnswer(R"(<plan>
<move>room_1, room_9</move>
<call>move(9, 10)</call>
<REACH><room>room_10</room><object>object_42</object></REACH>
  reach( room_2 ,object_41 )
</plan>)",
                                              Scene());
  EXPECT_EQ(parsed.calls, (std::vector<GuideCall>{GuideCall::Move(1, 9), GuideCall::Move(9, 10),
                                                  GuideCall::Reach(10, 42), GuideCall::Reach(2, 41)}));
}

TEST(GuidanceParserTest, DropsAndCountsInvalidCallsAndUnknownIds) {
  ParsedGuidance parsed = ParseGuidanceAnswer(R"(<plan>
<move from="room_1"/>
<move from="object_41" to="room_2"/>
<reach room="room_2" object="room_9"/>
<move from="room_2" to="room_77"/>
<reach room="room_2" object="object_4000"/>
<move from="room_2" to="room_9"/>
<fly from="room_9" to="room_10"/>
</plan>)",
                                              Scene());
  EXPECT_EQ(parsed.calls, (std::vector<GuideCall>{GuideCall::Move(2, 9)}));
  EXPECT_EQ(parsed.dropped_invalid, 3);
  EXPECT_EQ(parsed.dropped_unknown, 2);
}

TEST(GuidanceParserTest, InfersTheRoomOfAReachWithOnlyTheObject) {
  ParsedGuidance parsed = ParseGuidanceAnswer("<plan><reach object=\"object_42\"/></plan>", Scene());
  EXPECT_EQ(parsed.calls, (std::vector<GuideCall>{GuideCall::Reach(10, 42)}));
}

TEST(GuidanceParserTest, ReadsTheLastPlanAndIgnoresCallsInProseAroundIt) {
  ParsedGuidance parsed = ParseGuidanceAnswer(
      "In the example one would move(room_1, room_2), like <plan><move from=\"room_1\" to=\"room_2\"/></plan>.\n"
      "For you:\n<plan>\n<move from=\"room_9\" to=\"room_10\"/>\n</plan>\nI could also move(room_10, room_9).",
      Scene());
  EXPECT_EQ(parsed.calls, (std::vector<GuideCall>{GuideCall::Move(9, 10)}));
}

TEST(GuidanceParserTest, WithoutPlanTagsReadsTheWholeAnswer) {
  ParsedGuidance parsed =
      ParseGuidanceAnswer("1. move(room_1, room_9)\n2. move(room_9, room_2)\n3. reach(2, 41)", Scene());
  EXPECT_EQ(parsed.calls.size(), 3u);
}

TEST(GuidanceParserTest, EmptyPlanAndNonsenseGiveNoCalls) {
  EXPECT_TRUE(ParseGuidanceAnswer("<plan></plan>", Scene()).calls.empty());
  ParsedGuidance nonsense = ParseGuidanceAnswer("I am sorry, I cannot help with that.", Scene());
  EXPECT_TRUE(nonsense.calls.empty());
  EXPECT_EQ(nonsense.dropped_invalid + nonsense.dropped_unknown, 0);
  ParsedGuidance unclosed = ParseGuidanceAnswer("<plan>\n<move from=\"room_1\" to=\"room_9\"/>\n<move from=", Scene());
  EXPECT_EQ(unclosed.calls, (std::vector<GuideCall>{GuideCall::Move(1, 9)}));
}

}  // namespace
}  // namespace sgplan::llm
