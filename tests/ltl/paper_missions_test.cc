// Every paper mission in ../shared: the GPT word list and the Spot prefix formula parse to the same formula (via
// ap_dict.txt), our DFA accepts exactly the finite words the shipped Spot automaton accepts (exhaustive product
// search over all 2^AP letters), and Spot's automaton, re-exported by us as HOA, imports back equivalent.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/ltl/atom_binding.h"
#include "core/ltl/classify.h"
#include "core/ltl/dfa_equivalence.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/remaining_mission.h"
#include "core/ltl/syntax.h"
#include "core/ltl/word.h"

namespace sgplan::ltl {
namespace {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<fs::path> MissionDirs() {
  std::vector<fs::path> dirs;
  const fs::path root = fs::path(SGPLAN_SHARED_DIR) / "data" / "paper-scenes";
  if (!fs::exists(root)) return dirs;
  for (const auto& scene : fs::directory_iterator(root)) {
    if (!fs::exists(scene.path() / "missions")) continue;
    for (const auto& mission : fs::directory_iterator(scene.path() / "missions")) dirs.push_back(mission.path());
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

class PaperMissions : public ::testing::Test {
 protected:
  void SetUp() override {
    dirs_ = MissionDirs();
    if (dirs_.empty()) GTEST_SKIP() << "paper scenes not found under " << SGPLAN_SHARED_DIR << "/data/paper-scenes";
  }
  std::vector<fs::path> dirs_;
};

TEST_F(PaperMissions, AllTenArePresent) { EXPECT_EQ(dirs_.size(), 10u); }

TEST_F(PaperMissions, GptWordListAndSpotPrefixAreTheSameFormula) {
  for (const fs::path& dir : dirs_) {
    SCOPED_TRACE(dir.string());
    FormulaStore store;
    auto gpt = ParseWordPrefix(ReadFile(dir / "GPT_LTL_formula.txt"), store);
    ASSERT_TRUE(gpt.ok()) << gpt.status();
    auto spot = ParseSpotPrefix(ReadFile(dir / "Spot_LTL_formula.txt"), store);
    ASSERT_TRUE(spot.ok()) << spot.status();
    auto aliases = ParseApDict(ReadFile(dir / "ap_dict.txt"), (dir / "ap_dict.txt").string());
    ASSERT_TRUE(aliases.ok()) << aliases.status();
    auto renamed = RenameAtoms(store, *spot, *aliases, /*require_all=*/true);
    ASSERT_TRUE(renamed.ok()) << renamed.status();
    EXPECT_EQ(*renamed, *gpt) << ToInfix(store, *renamed) << " vs " << ToInfix(store, *gpt);
  }
}

TEST_F(PaperMissions, OurDfaAcceptsExactlyTheWordsOfSpotsAutomaton) {
  for (const fs::path& dir : dirs_) {
    SCOPED_TRACE(dir.string());
    auto spot_dfa = ParseHoa(ReadFile(dir / "automaton.aut"), (dir / "automaton.aut").string());
    ASSERT_TRUE(spot_dfa.ok()) << spot_dfa.status();
    FormulaStore store;
    auto formula = ParseSpotPrefix(ReadFile(dir / "Spot_LTL_formula.txt"), store);
    ASSERT_TRUE(formula.ok());
    // Same proposition order as the HOA file's AP: line, then atoms Spot simplified away (Allensville 3: p3 is
    // irrelevant because p2 must hold at the first position anyway).
    std::vector<std::string> props = spot_dfa->propositions();
    for (const std::string& atom : store.Atoms(*formula)) {
      if (std::find(props.begin(), props.end(), atom) == props.end()) props.push_back(atom);
    }
    auto ours = BuildDfa(store, *formula, props);
    ASSERT_TRUE(ours.ok()) << ours.status();
    auto difference = FindDistinguishingWord(*ours, *spot_dfa);
    ASSERT_TRUE(difference.ok()) << difference.status();
    EXPECT_FALSE(difference->has_value())
        << ToInfix(store, *formula) << ": differs on " << FormatWord(**difference, ours->propositions());
    // Minimal: never more states than Spot's (plus the explicit sink import adds for missing transitions).
    EXPECT_LE(ours->num_states(), spot_dfa->num_states() + 1);
    // And the remaining mission from our start state is a real plan: reading it reaches acceptance.
    std::vector<uint64_t> letters;
    for (uint64_t m = 0; m < (uint64_t{1} << ours->propositions().size()); ++m) letters.push_back(m);
    auto remaining = ComputeRemainingMissions(*ours, letters);
    ASSERT_TRUE(remaining.ok());
    const RemainingMission& start = (*remaining)[ours->initial_state()];
    ASSERT_TRUE(start.reachable);
    EXPECT_TRUE(ours->Accepts(start.masks)) << start.text;
  }
}

TEST_F(PaperMissions, HoaExportOfBothAutomataImportsBackEquivalent) {
  for (const fs::path& dir : dirs_) {
    SCOPED_TRACE(dir.string());
    auto spot_dfa = ParseHoa(ReadFile(dir / "automaton.aut"), "automaton.aut");
    ASSERT_TRUE(spot_dfa.ok());
    auto text = WriteHoa(*spot_dfa, dir.string());
    ASSERT_TRUE(text.ok());
    auto back = ParseHoa(*text, "exported");
    ASSERT_TRUE(back.ok()) << back.status() << "\n" << *text;
    auto difference = FindDistinguishingWord(*spot_dfa, *back);
    ASSERT_TRUE(difference.ok());
    EXPECT_FALSE(difference->has_value());
    EXPECT_EQ(back->num_states(), spot_dfa->num_states());  // complete now: no sink added
  }
}

TEST_F(PaperMissions, CoSafetyMatchesTheMissionShapes) {
  int co_safe = 0;
  for (const fs::path& dir : dirs_) {
    FormulaStore store;
    auto formula = ParseSpotPrefix(ReadFile(dir / "Spot_LTL_formula.txt"), store);
    ASSERT_TRUE(formula.ok());
    // G (avoidance), and an equivalence whose negative side negates F (Allensville 3), leave co-safety.
    const std::string text = ReadFile(dir / "Spot_LTL_formula.txt");
    const bool expected = text.find('G') == std::string::npos && text.find('e') == std::string::npos;
    EXPECT_EQ(IsSyntacticallyCoSafe(store, *formula), expected) << dir;
    co_safe += expected;
  }
  EXPECT_GT(co_safe, 0);
}

}  // namespace
}  // namespace sgplan::ltl
