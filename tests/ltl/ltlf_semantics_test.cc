// Finite-trace semantics of every operator, checked on hand-written words against the DFA (and the reference
// evaluator, so both are pinned to the definitions): X at the last position, U/R/W/M edge cases, G on a
// one-letter word, constants and the empty alphabet.
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "core/ltl/word.h"
#include "tests/ltl/ltlf_reference.h"

namespace sgplan::ltl {
namespace {

struct Case {
  const char* formula;
  const char* word;  // over propositions a, b
  bool accepted;
};

class LtlfSemantics : public ::testing::TestWithParam<Case> {};

TEST_P(LtlfSemantics, DfaAndReferenceAgreeWithTheDefinition) {
  const Case& c = GetParam();
  FormulaStore store;
  auto f = ParseInfix(c.formula, store);
  ASSERT_TRUE(f.ok()) << f.status();
  const std::vector<std::string> props = {"a", "b"};
  DfaBuildOptions options;
  options.allow_unsatisfiable = true;
  auto dfa = BuildDfa(store, *f, props, DfaAlphabet::Full(), options);
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  auto word = ParseWord(c.word, props);
  ASSERT_TRUE(word.ok()) << word.status();
  ASSERT_FALSE(word->empty());
  EXPECT_EQ(dfa->Accepts(*word), c.accepted) << c.formula << " on " << c.word;
  EXPECT_EQ(testing::EvaluateLtlf(store, *f, props, *word), c.accepted) << c.formula << " on " << c.word;
}

INSTANTIATE_TEST_SUITE_P(
    Operators, LtlfSemantics,
    ::testing::Values(
        // atoms and constants: only the first letter counts
        Case{"a", "a;", true}, Case{"a", ";a;", false}, Case{"true", ";", true}, Case{"false", "a,b;", false},
        Case{"!a", "b;", true},
        // strong next: false at the last position
        Case{"X a", "a;", false}, Case{"X a", ";a;", true}, Case{"X true", ";", false}, Case{"X true", ";;", true},
        Case{"!X !a", "b;", true},  // weak next holds at the last position
        Case{"!X !a", "b;b;", false}, Case{"X X a", ";;a;", true}, Case{"X X a", ";a;", false},
        // weak next written as its own operator, and Spot's X[!] (strong, as X); glued as Spot writes them
        Case{"N a", "b;", true}, Case{"N a", "b;b;", false}, Case{"N a", "b;a;", true}, Case{"X[!]a", "a;", false},
        Case{"XXa", ";;a;", true}, Case{"GFa", ";a;;", false}, Case{"GFa", ";a;;a;", true},
        // eventually / always
        Case{"F a", ";;a;", true}, Case{"F a", ";;;", false}, Case{"G a", "a;", true}, Case{"G a", "a,b;", true},
        Case{"G a", "a;a;b;", false}, Case{"G a", "b;", false}, Case{"G X true", "a;a;", false},  // X fails at end
        Case{"G F a", "a;;a;", true}, Case{"G F a", "a;a;;", false}, Case{"F G a", ";b;a;", true},
        Case{"F G a", "a;;", false},
        // until: b must happen; a until then
        Case{"a U b", "b;", true}, Case{"a U b", "a;a;b;", true}, Case{"a U b", "a;a;a;", false},
        Case{"a U b", "a;;b;", false}, Case{"a U b", ";b;", false},
        // release: b holds up to and including the first a, or for ever
        Case{"a R b", "b;", true}, Case{"a R b", "b;b;b;", true}, Case{"a R b", "a,b;a;", true},
        Case{"a R b", "a;", false}, Case{"a R b", "b;;", false}, Case{"a R b", "b;a,b;;", true},
        // weak until: a U b, or a throughout
        Case{"a W b", "a;a;", true}, Case{"a W b", "a;;", false}, Case{"a W b", "b;", true},
        Case{"a W b", "a;b;", true},
        // strong release: a R b, and a must happen
        Case{"a M b", "a,b;", true}, Case{"a M b", "b;b;", false}, Case{"a M b", "b;a,b;;", true},
        Case{"a M b", "b;a;", false},
        // boolean connectives
        Case{"a -> X b", "b;", true}, Case{"a -> X b", "a;", false}, Case{"a <-> F b", ";", true},
        Case{"a <-> F b", "a;", false}, Case{"a xor b", "a,b;", false}, Case{"a xor b", "b;", true},
        // the paper's avoidance shape
        Case{"F a & G !b", ";;a;", true}, Case{"F a & G !b", "b;a;", false}, Case{"F a & G !b", "a;b;", false}));

TEST(LtlfDfa, EmptyAlphabetCornerCases) {
  FormulaStore store;
  // No propositions: one letter (the empty mask). `true` accepts every non-empty word; `X true` needs length 2.
  auto t = BuildDfa(store, store.True(), {});
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->num_letters(), 1u);
  EXPECT_FALSE(t->Accepts({}));  // the empty word is never accepted
  EXPECT_TRUE(t->Accepts({0}));
  EXPECT_TRUE(t->Accepts({0, 0, 0}));
  auto x = BuildDfa(store, *ParseInfix("X true", store), {});
  ASSERT_TRUE(x.ok());
  EXPECT_FALSE(x->Accepts({0}));
  EXPECT_TRUE(x->Accepts({0, 0}));
  auto last = BuildDfa(store, *ParseInfix("!X true", store), {});  // "this is the last position"
  ASSERT_TRUE(last.ok());
  EXPECT_TRUE(last->Accepts({0}));
  EXPECT_FALSE(last->Accepts({0, 0}));
  // Listed alphabet with no letters: only the "other" letter, which rejects.
  DfaBuildOptions options;
  options.allow_unsatisfiable = true;
  auto none = BuildDfa(store, store.True(), {}, DfaAlphabet::Listed({}), options);
  ASSERT_TRUE(none.ok()) << none.status();
  EXPECT_FALSE(none->Accepts({0}));
}

TEST(LtlfDfa, UnsatisfiableFormulasAreAClearError) {
  FormulaStore store;
  for (const char* text : {"false", "a & !a", "X false", "G a & F !a", "!X true & X true", "a U false"}) {
    auto dfa = BuildDfa(store, *ParseInfix(text, store), {"a"});
    ASSERT_FALSE(dfa.ok()) << text;
    EXPECT_NE(dfa.status().message().find("unsatisfiable"), std::string::npos) << dfa.status();
  }
  // Satisfiable only over some letters: unsatisfiable over a listed alphabet without them.
  auto f = ParseInfix("F (a & b)", store);
  EXPECT_FALSE(BuildDfa(store, *f, {"a", "b"}, DfaAlphabet::Listed({0b01, 0b10})).ok());
  EXPECT_TRUE(BuildDfa(store, *f, {"a", "b"}, DfaAlphabet::Listed({0b01, 0b11})).ok());
}

TEST(LtlfDfa, UnknownAtomOrTooManyPropositionsIsAnError) {
  FormulaStore store;
  auto missing = BuildDfa(store, *ParseInfix("F c", store), {"a", "b"});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("'c'"), std::string::npos);
  std::vector<std::string> many;
  for (int i = 0; i < 17; ++i) many.push_back(absl::StrCat("p", i));
  EXPECT_FALSE(BuildDfa(store, *ParseInfix("F p0", store), many).ok());  // full alphabet too large
  EXPECT_TRUE(BuildDfa(store, *ParseInfix("F p0", store), many, DfaAlphabet::Listed({0, 1})).ok());
  for (int i = 17; i < 65; ++i) many.push_back(absl::StrCat("p", i));
  EXPECT_FALSE(BuildDfa(store, *ParseInfix("F p0", store), many, DfaAlphabet::Listed({0, 1})).ok());
}

TEST(LtlfDfa, VisitingRoomsInAnyOrderHasTwoToTheNStates) {
  FormulaStore store;
  std::vector<std::string> props;
  FormulaId f = store.True();
  std::vector<uint64_t> letters = {0};
  for (int i = 0; i < 6; ++i) {
    props.push_back(absl::StrCat("enter(room_", i, ")"));
    const FormulaId visit = store.Unary(Op::kFinally, store.Atom(props.back()));
    f = i == 0 ? visit : store.And(f, visit);
    letters.push_back(uint64_t{1} << i);
  }
  auto dfa = BuildDfa(store, f, props, DfaAlphabet::Listed(letters));
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  // One state per subset of visited rooms (the initial state is the empty subset, the full one accepts), plus
  // the sink that letters outside the list lead to.
  EXPECT_EQ(dfa->num_states(), 64u + 1u);
  auto full = BuildDfa(store, f, props);
  ASSERT_TRUE(full.ok());
  EXPECT_EQ(full->num_states(), 64u);  // every letter is meaningful: no sink
}

}  // namespace
}  // namespace sgplan::ltl
