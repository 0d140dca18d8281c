// Remaining missions: the cheapest letter sequence to acceptance per state, with the default unit cost and with
// a label-to-label cost, and its text.
#include <gtest/gtest.h>

#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/remaining_mission.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

const std::vector<std::string> kProps = {"enter(room_13)", "reach(object_43)", "enter(room_2)"};

TEST(LtlRemainingMission, SequenceIsShortestAndReadsNaturally) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F (enter(room_13) & F reach(object_43))", store), kProps);
  ASSERT_TRUE(dfa.ok());
  const std::vector<uint64_t> letters = {0b000, 0b001, 0b010, 0b100};  // one proposition at a time
  auto missions = ComputeRemainingMissions(*dfa, letters);
  ASSERT_TRUE(missions.ok()) << missions.status();
  const RemainingMission& start = (*missions)[dfa->initial_state()];
  EXPECT_TRUE(start.reachable);
  EXPECT_EQ(start.cost, 2);
  EXPECT_EQ(start.text, "enter room_13, then reach object_43");
  EXPECT_TRUE(dfa->Accepts(start.masks));
  const uint32_t in_room = dfa->Next(dfa->initial_state(), 0b001);
  EXPECT_EQ((*missions)[in_room].text, "reach object_43");
  const uint32_t done = dfa->Next(in_room, 0b010);
  EXPECT_EQ((*missions)[done].text, "done");
  EXPECT_EQ((*missions)[done].cost, 0);
}

TEST(LtlRemainingMission, SinksAreImpossible) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F enter(room_13) & G !enter(room_2)", store), kProps);
  ASSERT_TRUE(dfa.ok());
  auto missions = ComputeRemainingMissions(*dfa, std::vector<uint64_t>{0, 1, 4});
  ASSERT_TRUE(missions.ok());
  int impossible = 0;
  for (uint32_t q = 0; q < dfa->num_states(); ++q) {
    EXPECT_EQ((*missions)[q].reachable, !dfa->is_sink(q));
    if (!(*missions)[q].reachable) {
      EXPECT_EQ((*missions)[q].text, "impossible");
      ++impossible;
    }
  }
  EXPECT_EQ(impossible, 1);
}

TEST(LtlRemainingMission, LabelToLabelCostsChooseTheCheaperOrder) {
  FormulaStore store;
  // Visit room_13 and room_2 in any order; going 13 -> 2 is expensive, 2 -> 13 cheap.
  auto dfa = BuildDfa(store, *ParseInfix("F enter(room_13) & F enter(room_2)", store), kProps);
  ASSERT_TRUE(dfa.ok());
  const std::vector<uint64_t> letters = {0b001, 0b100};
  auto cost = [](uint32_t from, uint32_t to) {
    if (from == kNoLetter) return 1.0;
    if (from == 0 && to == 1) return 10.0;  // room_13 -> room_2
    if (from == 1 && to == 0) return 2.0;   // room_2 -> room_13
    return 0.5;
  };
  auto missions = ComputeRemainingMissions(*dfa, letters, cost);
  ASSERT_TRUE(missions.ok());
  const RemainingMission& start = (*missions)[dfa->initial_state()];
  EXPECT_EQ(start.cost, 3.0);
  EXPECT_EQ(start.text, "enter room_2, then enter room_13");
  auto unit = ComputeRemainingMissions(*dfa, letters);
  ASSERT_TRUE(unit.ok());
  EXPECT_EQ((*unit)[dfa->initial_state()].cost, 2.0);
}

TEST(LtlRemainingMission, RejectsBadInput) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F enter(room_2)", store), kProps);
  ASSERT_TRUE(dfa.ok());
  EXPECT_FALSE(ComputeRemainingMissions(*dfa, {}).ok());
  EXPECT_FALSE(ComputeRemainingMissions(*dfa, std::vector<uint64_t>{4}, [](uint32_t, uint32_t) { return -1.0; }).ok());
}

TEST(LtlRemainingMission, DescribesLetters) {
  EXPECT_EQ(DescribeLetter(kProps, 0), "move on");
  EXPECT_EQ(DescribeLetter(kProps, 0b011), "enter room_13 and reach object_43");
  EXPECT_EQ(DescribeLetter({"p1"}, 1), "p1");
}

}  // namespace
}  // namespace sgplan::ltl
