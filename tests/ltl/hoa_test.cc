// HOA import (Spot's shape, missing transitions -> explicit sink, errors with line numbers) and export round trips.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/ltl/dfa_equivalence.h"
#include "core/ltl/dfa_export.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using ::testing::HasSubstr;

constexpr char kAvoid[] = R"(HOA: v1
States: 2
Start: 1
AP: 2 "goal" "lava"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc
--BODY--
State: 0 {0}
[!1] 0
State: 1 /* waiting */
[0&!1] 0
[!0&!1] 1
--END--
)";

TEST(LtlHoa, ImportsSpotShapeWithMissingTransitionsAsSink) {
  auto dfa = ParseHoa(kAvoid, "avoid.hoa");
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  EXPECT_EQ(dfa->propositions(), (std::vector<std::string>{"goal", "lava"}));
  EXPECT_EQ(dfa->num_states(), 3u);  // the sink is appended; numbering of the file is kept
  EXPECT_EQ(dfa->initial_state(), 1u);
  EXPECT_TRUE(dfa->is_accepting(0));
  EXPECT_FALSE(dfa->is_accepting(1));
  EXPECT_TRUE(dfa->is_sink(2));
  EXPECT_EQ(dfa->Next(1, 0b10), 2u);  // lava: missing transition rejects
  EXPECT_TRUE(dfa->Accepts({0b00, 0b01}));
  EXPECT_FALSE(dfa->Accepts({0b01, 0b10}));
  EXPECT_FALSE(dfa->Accepts({0b00}));
  // Same language as the LTLf formula F goal & G !lava.
  FormulaStore store;
  auto ours = BuildDfa(store, *ParseInfix("F goal & G !lava", store), {"goal", "lava"});
  ASSERT_TRUE(ours.ok());
  auto difference = FindDistinguishingWord(*ours, *dfa);
  ASSERT_TRUE(difference.ok());
  EXPECT_FALSE(difference->has_value());
}

TEST(LtlHoa, ExportIsDeterministicCompleteAndRoundTrips) {
  FormulaStore store;
  for (const char* text : {"a U (b & X c)", "G (a -> F b)", "F a & F b & F c", "!X true", "true"}) {
    const FormulaId f = *ParseInfix(text, store);
    auto dfa = BuildDfa(store, f, store.Atoms(f));
    ASSERT_TRUE(dfa.ok()) << dfa.status();
    auto hoa = WriteHoa(*dfa, text);
    ASSERT_TRUE(hoa.ok());
    EXPECT_THAT(*hoa, HasSubstr("properties: trans-labels explicit-labels state-acc deterministic complete"));
    EXPECT_THAT(*hoa, HasSubstr("Acceptance: 1 Inf(0)"));
    auto back = ParseHoa(*hoa, "exported");
    ASSERT_TRUE(back.ok()) << back.status() << "\n" << *hoa;
    EXPECT_EQ(back->num_states(), dfa->num_states());
    auto difference = FindDistinguishingWord(*dfa, *back);
    ASSERT_TRUE(difference.ok());
    EXPECT_FALSE(difference->has_value()) << *hoa;
  }
}

TEST(LtlHoa, ExportOfListedAlphabetSendsOtherMasksToTheSink) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F a", store), {"a", "b"}, DfaAlphabet::Listed({0b00, 0b01}));
  ASSERT_TRUE(dfa.ok());
  auto back = ParseHoa(*WriteHoa(*dfa, "listed"), "listed");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_TRUE(back->Accepts({0b00, 0b01}));
  EXPECT_FALSE(back->Accepts({0b10, 0b01}));  // b never occurs in this alphabet
}

struct BadHoa {
  const char* text;
  const char* message;
};

class LtlHoaErrors : public ::testing::TestWithParam<BadHoa> {};

TEST_P(LtlHoaErrors, NameLineAndProblem) {
  auto dfa = ParseHoa(GetParam().text, "bad.hoa");
  ASSERT_FALSE(dfa.ok());
  EXPECT_THAT(dfa.status().message(), HasSubstr("bad.hoa:"));
  EXPECT_THAT(dfa.status().message(), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    All, LtlHoaErrors,
    ::testing::Values(
        BadHoa{"States: 1", "expected 'HOA: v1'"},
        BadHoa{"HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0] 0\n[t] 0\n",
               "--END--"},
        BadHoa{"HOA: v1\nStates: 2\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0] 0\n[t] "
               "1\nState: 1\n--END--\n",
               "not deterministic"},
        BadHoa{"HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[3] 0\n--END--",
               "AP 3"},
        BadHoa{"HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 2 Fin(0)&Inf(1)\n--BODY--\n--END--",
               "not supported"},
        BadHoa{
            "HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0] 0 {0}\n--END--",
            "transition-based"},
        BadHoa{"HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n0\n--END--",
               "explicit label"},
        BadHoa{"HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0] 5\n--END--",
               "does not exist"},
        BadHoa{"HOA: v1\nStates: 1\nAP: 0\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] 0\n--END--", "Start"}));

TEST(LtlHoa, ErrorLineNumbersPointAtTheProblem) {
  auto dfa = ParseHoa("HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[0 & ] 0\n",
                      "x.hoa");
  ASSERT_FALSE(dfa.ok());
  EXPECT_THAT(dfa.status().message(), HasSubstr("x.hoa:8:"));
}

// Propositions reach the export as they are (an imported automaton's AP names need not be formula atoms): the
// JSON stays valid whatever characters they hold.
TEST(LtlExport, JsonIsValidForPropositionsWithTabsQuotesAndControlCharacters) {
  FormulaStore store;
  const std::string odd = "a\tb\"c\\d\x01e";
  const FormulaId formula = store.Unary(Op::kFinally, store.Atom(odd));
  auto dfa = BuildDfa(store, formula, {odd});
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  const nlohmann::json parsed = nlohmann::json::parse(ToJson(*dfa));  // throws on invalid JSON
  EXPECT_EQ(parsed["propositions"][0].get<std::string>(), odd);
}

TEST(LtlExport, DotAndJsonDescribeEveryState) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F a & G !b", store), {"a", "b"});
  ASSERT_TRUE(dfa.ok());
  const std::string dot = ToDot(*dfa);
  const std::string json = ToJson(*dfa);
  EXPECT_THAT(dot, HasSubstr("doublecircle"));
  EXPECT_THAT(dot, HasSubstr("style=dashed"));  // the sink
  const nlohmann::json parsed = nlohmann::json::parse(json);
  EXPECT_EQ(parsed["propositions"], nlohmann::json::array({"a", "b"}));
  EXPECT_EQ(parsed["initial"], dfa->initial_state());
  ASSERT_EQ(parsed["states"].size(), dfa->num_states());
  bool sink_listed = false;
  for (const auto& state : parsed["states"]) sink_listed = sink_listed || state["sink"].get<bool>();
  EXPECT_TRUE(sink_listed);
  // The sink is entered exactly by the letters with b.
  for (uint32_t q = 0; q < dfa->num_states(); ++q) {
    if (dfa->is_sink(q)) continue;
    for (uint32_t t = 0; t < dfa->num_states(); ++t) {
      if (dfa->is_sink(t)) {
        EXPECT_EQ(TransitionLabel(*dfa, q, t, false), "b");
      }
    }
  }
}

}  // namespace
}  // namespace sgplan::ltl
