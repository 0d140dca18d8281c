// The infix syntax reads formulas the way Spot's lexer cuts them: glued operator letters (`GFa`, `Fp2`), the
// F/G/X-digit atoms (`X1`), quoted atoms for names that would read otherwise (`"Fp2"`), binary letters after an
// operand (`(a)Ub`), Spot's constants and X[!]. The expected readings are written out with blanks and
// parentheses, where no lexing rule is involved; they are what Spot's documentation (doc/tl/tl.tex, "Atomic
// Propositions") and its lexer (spot/parsetl/scantl.ll) give. Printing follows Spot's layout and reads back.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

#include "core/ltl/classify.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

struct Reading {
  const char* glued;    // as Spot writes it
  const char* spelled;  // the same formula, every operator separated and every operand parenthesised
  std::vector<std::string> atoms;
};

class SpotGluedForms : public ::testing::TestWithParam<Reading> {};

TEST_P(SpotGluedForms, ReadAsSpotReadsThem) {
  FormulaStore s;
  auto glued = ParseInfix(GetParam().glued, s);
  ASSERT_TRUE(glued.ok()) << GetParam().glued << ": " << glued.status();
  auto spelled = ParseInfix(GetParam().spelled, s);
  ASSERT_TRUE(spelled.ok()) << GetParam().spelled << ": " << spelled.status();
  EXPECT_EQ(*glued, *spelled) << GetParam().glued << " read as " << ToInfix(s, *glued);
  EXPECT_THAT(s.Atoms(*glued), ElementsAreArray(GetParam().atoms)) << GetParam().glued;
}

INSTANTIATE_TEST_SUITE_P(
    Table, SpotGluedForms,
    ::testing::Values(
        Reading{"GFa", "G (F (a))", {"a"}}, Reading{"FGp1", "F (G (p1))", {"p1"}}, Reading{"XXb", "X (X (b))", {"b"}},
        Reading{"F!a", "F (! a)", {"a"}}, Reading{"G(a->Fb)", "G (a -> (F (b)))", {"a", "b"}},
        Reading{"Fp2", "F (p2)", {"p2"}}, Reading{"F p2", "F (p2)", {"p2"}}, Reading{"\"Fp2\"", "\"Fp2\"", {"Fp2"}},
        Reading{"F\"Fp2\"", "F (\"Fp2\")", {"Fp2"}},
        // The formula of the report: Spot reads F(p2) and X(p1), not atoms Fp2 and Xp1.
        Reading{"F!(Fp2 -> !(p2 xor Xp1))", "F (! ((F (p2)) -> (! (p2 xor (X (p1))))))", {"p1", "p2"}},
        Reading{"Fa_b", "F (a_b)", {"a_b"}}, Reading{"Xfoo", "X (foo)", {"foo"}},
        // F/G/X followed by a digit starts an atom: FGX1 is F G applied to the atom X1.
        Reading{"FGX1", "F (G (\"X1\"))", {"X1"}}, Reading{"X1", "\"X1\"", {"X1"}},
        Reading{"F100ZX", "\"F100ZX\"", {"F100ZX"}}, Reading{"FX100", "F (\"X100\")", {"X100"}},
        // Uppercase after the operator letters: FINISHED is F(INISHED), GXa is G X a, GaX one atom under G.
        Reading{"FINISHED", "F (INISHED)", {"INISHED"}}, Reading{"GXa", "G (X (a))", {"a"}},
        Reading{"GaX", "G (aX)", {"aX"}},
        // U R W M V are operators alone; in operand position a longer word starting with them is an atom.
        Reading{"Ua", "\"Ua\"", {"Ua"}}, Reading{"aUb", "\"aUb\"", {"aUb"}},
        Reading{"Mb U Wc", "\"Mb\" U \"Wc\"", {"Mb", "Wc"}},
        // Where a binary operator is expected (after an atom or ')'), the letter splits off: (a)Ub is a U b.
        Reading{"(a)Ub", "a U b", {"a", "b"}}, Reading{"a Ub", "a U b", {"a", "b"}},
        Reading{"\"a\"Rb", "a R b", {"a", "b"}}, Reading{"(a)UFXb", "a U (F (X (b)))", {"a", "b"}},
        Reading{"(a)Wb", "a W b", {"a", "b"}}, Reading{"(a)Mb", "a M b", {"a", "b"}},
        Reading{"a V b", "a R b", {"a", "b"}},
        // Constants: 1 0 and true / false in any letter case; longer words are atoms, F before alse... is not F.
        Reading{"X true", "X (true)", {}}, Reading{"Xfalse", "X (false)", {}}, Reading{"G TRUE", "G (true)", {}},
        Reading{"False | 1", "false | true", {}}, Reading{"Ftruex", "F (truex)", {"truex"}},
        Reading{"falsey", "\"falsey\"", {"falsey"}}, Reading{"X(1)", "X (true)", {}},
        // xor is the operator only as a whole word.
        Reading{"a xor b", "a xor b", {"a", "b"}}, Reading{"xorb", "\"xorb\"", {"xorb"}},
        // Spot's strong next, and its other spellings of the Boolean operators.
        Reading{"X[!]a", "X (a)", {"a"}}, Reading{"X [!] a", "X (a)", {"a"}},
        Reading{"a --> b <--> c", "a -> (b <-> c)", {"a", "b", "c"}},
        Reading{"a /\\ b \\/ c", "(a & b) | c", {"a", "b", "c"}}, Reading{"a + b", "a | b", {"a", "b"}},
        // name(args) atoms (not Spot's) keep working, glued or not.
        Reading{"F enter(room_2)", "F (enter(room_2))", {"enter(room_2)"}},
        Reading{"Fenter(room_2)", "F (enter(room_2))", {"enter(room_2)"}},
        Reading{"GF reach(object_5)", "G (F (reach(object_5)))", {"reach(object_5)"}},
        Reading{"!enter(room_2)Ureach(object_5)",
                "(! enter(room_2)) U reach(object_5)",
                {"enter(room_2)", "reach(object_5)"}},
        // Weak next is N, a word of its own; Np is an atom as in Spot.
        Reading{"N p", "N (p)", {"p"}}, Reading{"N!p", "N (! p)", {"p"}}, Reading{"Np", "\"Np\"", {"Np"}},
        // Spot's quoted atoms take a backslash as an escape.
        Reading{"\"a\\\\b\"", "\"a\\\\b\"", {"a\\b"}}),
    [](const ::testing::TestParamInfo<Reading>& info) {
      // The case's index and its glued text, letters and digits only, name it in test listings.
      std::string name = absl::StrCat(info.index, "_");
      for (const char c : std::string(info.param.glued)) name += absl::ascii_isalnum(c) ? c : '_';
      return name;
    });

TEST(SpotLexing, WeakNextIsItsOwnOperator) {
  FormulaStore s;
  auto n = ParseInfix("N p", s);
  ASSERT_TRUE(n.ok()) << n.status();
  EXPECT_EQ(s.op(*n), Op::kWeakNext);
  // The NNF of !X!p1 is weak next of !p1, printed as its own operator and read back as the same node.
  auto f = ParseInfix("!X!!p1", s);
  ASSERT_TRUE(f.ok()) << f.status();
  const FormulaId nnf = ToNnf(s, *f);
  ASSERT_EQ(s.op(nnf), Op::kWeakNext);
  EXPECT_EQ(ToInfix(s, nnf), "N!p1");
  EXPECT_EQ(ToSpotPrefix(s, nnf), "N ! p1");
  EXPECT_EQ(ToWordPrefix(s, nnf), "['WEAK_NEXT', 'NEGATION', 'p1']");
  for (Syntax syntax : {Syntax::kInfix, Syntax::kSpotPrefix, Syntax::kWordPrefix}) {
    auto back = ParseFormula(syntax, Print(syntax, s, nnf), s);
    ASSERT_TRUE(back.ok()) << SyntaxName(syntax) << ": " << back.status();
    EXPECT_EQ(*back, nnf) << SyntaxName(syntax);
  }
}

TEST(SpotLexing, PrintsAsSpotWritesAndQuotesWhatWouldReadOtherwise) {
  FormulaStore s;
  auto print = [&](absl::string_view spelled) {
    auto f = ParseInfix(spelled, s);
    EXPECT_TRUE(f.ok()) << spelled << ": " << f.status();
    return f.ok() ? ToInfix(s, *f) : "";
  };
  EXPECT_EQ(print("G (F (a))"), "GFa");
  EXPECT_EQ(print("F (! a) & X (X b)"), "F!a & XXb");
  EXPECT_EQ(print("G (a -> F b)"), "G(a -> Fb)");
  EXPECT_EQ(print("F \"Fp2\" | \"GFa\""), "F\"Fp2\" | \"GFa\"");
  EXPECT_EQ(print("\"X1\" & F \"X1\""), "X1 & FX1");  // X1 reads as an atom, alone and after F
  EXPECT_EQ(print("\"Ua\" U \"U\""), "Ua U \"U\"");
  EXPECT_EQ(print("\"N\" | \"S\" | \"V\" | \"Fa\""), "\"N\" | \"S\" | \"V\" | \"Fa\"");
  EXPECT_EQ(print("X true"), "X(true)");
  EXPECT_EQ(print("F alse"), "F alse");  // glued, it would read as the constant False
  EXPECT_EQ(print("N F a"), "N Fa");
  EXPECT_EQ(print("F (enter(room_2) & F reach(object_5))"), "F(enter(room_2) & F reach(object_5))");
  EXPECT_EQ(print("\"a\\\\b\""), "\"a\\\\b\"");
}

TEST(SpotLexing, UnsupportedSpotFormsAreErrorsThatSayWhy) {
  FormulaStore s;
  auto since = ParseInfix("a S b", s);
  ASSERT_FALSE(since.ok());
  EXPECT_THAT(since.status().message(), HasSubstr("since"));
  auto repetition = ParseInfix("X[2] a", s);
  ASSERT_FALSE(repetition.ok());
  EXPECT_THAT(repetition.status().message(), HasSubstr("X[!]"));
  auto lone_until = ParseInfix("U", s);
  ASSERT_FALSE(lone_until.ok());
  EXPECT_THAT(lone_until.status().message(), HasSubstr("missing its left operand"));
  // After an operand, F is an operator letter, so `a Fb` is an operator where a binary one is expected.
  EXPECT_FALSE(ParseInfix("a Fb", s).ok());
}

// A flat n-ary chain is one level of nesting: it parses, builds its automaton and prints back in every syntax;
// operators truly nested 1001 deep are still refused, naming the bound.
TEST(SpotLexing, FlatChainOfThreeThousandTermsParsesAndDeepNestingIsRefused) {
  FormulaStore s;
  std::string chain = "F a";
  for (int i = 1; i < 3000; ++i) chain += " | F a";
  auto f = ParseInfix(chain, s);
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(s.depth(*f), 3001u);  // 2999 | above F a
  EXPECT_EQ(s.nesting(*f), 3u);   // the chain, F, a
  auto dfa = BuildDfa(s, *f, {"a"});
  ASSERT_TRUE(dfa.ok()) << dfa.status();
  EXPECT_EQ(dfa->num_states(), 2u);
  for (Syntax syntax : {Syntax::kInfix, Syntax::kSpotPrefix, Syntax::kWordPrefix}) {
    auto back = ParseFormula(syntax, Print(syntax, s, *f), s);
    ASSERT_TRUE(back.ok()) << SyntaxName(syntax) << ": " << back.status();
    EXPECT_EQ(*back, *f) << SyntaxName(syntax);
  }

  // Beyond a tree of 5000 levels (long chains included) a formula is refused, so that the algorithms that descend
  // it stay within their stack.
  std::string too_long = chain;
  for (int i = 3000; i < 5000; ++i) too_long += " | F a";
  auto refused = ParseInfix(too_long, s);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.status().message(), HasSubstr("chains of more than 5000 operators"));

  std::string nested = "a";
  for (int i = 0; i < 1001; ++i) nested = "X(" + nested + ")";
  auto deep = ParseInfix(nested, s);
  ASSERT_FALSE(deep.ok());
  EXPECT_THAT(deep.status().message(), HasSubstr("nested deeper than 1000 levels"));
  std::string just_deep_enough = "a";
  for (int i = 0; i < 998; ++i) just_deep_enough = "X(" + just_deep_enough + ")";
  EXPECT_TRUE(ParseInfix(just_deep_enough, s).ok());
  std::string prefix;
  for (int i = 0; i < 1001; ++i) prefix += "X ";
  auto deep_prefix = ParseSpotPrefix(prefix + "a", s);
  ASSERT_FALSE(deep_prefix.ok());
  EXPECT_THAT(deep_prefix.status().message(), HasSubstr("nested deeper than 1000 levels"));
}

}  // namespace
}  // namespace sgplan::ltl
