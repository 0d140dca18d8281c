// The three parsers agree on the same formulas, print -> parse round-trips, and every malformed input is an
// error that names the token and what was expected.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using ::testing::HasSubstr;

FormulaId MustParse(Syntax syntax, absl::string_view text, FormulaStore& store) {
  auto f = ParseFormula(syntax, text, store);
  EXPECT_TRUE(f.ok()) << text << ": " << f.status();
  return f.ok() ? *f : store.False();
}

TEST(LtlSyntax, ThreeSyntaxesGiveTheSameFormula) {
  FormulaStore s;
  const FormulaId infix = MustParse(Syntax::kInfix, "F (enter(room_2) & F \"reach(object_5)\") & G !p1", s);
  const FormulaId spot = MustParse(Syntax::kSpotPrefix, "& F & enter(room_2) F reach(object_5) G ! p1", s);
  const FormulaId words = MustParse(
      Syntax::kWordPrefix,
      "['AND', 'EVENTUALLY', 'AND', 'enter(room_2)', 'EVENTUALLY', 'reach(object_5)', 'ALWAYS', 'NEGATION', 'p1']", s);
  const FormulaId bare = MustParse(Syntax::kWordPrefix,
                                   "AND EVENTUALLY AND enter(room_2) EVENTUALLY reach(object_5) ALWAYS NEGATION p1", s);
  EXPECT_EQ(infix, spot);
  EXPECT_EQ(infix, words);
  EXPECT_EQ(infix, bare);
}

TEST(LtlSyntax, InfixPrecedenceFollowsSpot) {
  FormulaStore s;
  // Spot's grammar (parsetl.yy), loosest first: -> and <-> (one right-associative level), |, xor, &, U R W M
  // (right-associative), unary.
  EXPECT_EQ(MustParse(Syntax::kInfix, "a <-> b -> c | d xor e & f U g", s),
            MustParse(Syntax::kInfix, "a <-> (b -> (c | (d xor (e & (f U g)))))", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a -> b <-> c", s), MustParse(Syntax::kInfix, "a -> (b <-> c)", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a xor b | c", s), MustParse(Syntax::kInfix, "(a xor b) | c", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a <-> b <-> c", s), MustParse(Syntax::kInfix, "a <-> (b <-> c)", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a -> b -> c", s), MustParse(Syntax::kInfix, "a -> (b -> c)", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a U b U c", s), MustParse(Syntax::kInfix, "a U (b U c)", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a & b & c", s), MustParse(Syntax::kInfix, "(a & b) & c", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "!a U X b", s), MustParse(Syntax::kInfix, "(!a) U (X b)", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "F(a)", s), MustParse(Syntax::kInfix, "F a", s));
  EXPECT_EQ(MustParse(Syntax::kInfix, "a && b || c => d <=> 1 ^ 0", s),
            MustParse(Syntax::kInfix, "((a & b) | c) -> (d <-> (true xor false))", s));
  EXPECT_EQ(s.op(MustParse(Syntax::kInfix, "a R b W c M d", s)), Op::kRelease);
}

TEST(LtlSyntax, SpotPrefixImpliesAndEquivalence) {
  FormulaStore s;
  EXPECT_EQ(MustParse(Syntax::kSpotPrefix, "i p1 e p2 ^ t f", s),
            MustParse(Syntax::kInfix, "p1 -> (p2 <-> (true xor false))", s));
  EXPECT_EQ(MustParse(Syntax::kSpotPrefix, "U X p1 R p2 W p3 M p4 p5", s),
            MustParse(Syntax::kInfix, "X p1 U (p2 R (p3 W (p4 M p5)))", s));
}

TEST(LtlSyntax, WordListOperatorsAndCase) {
  FormulaStore s;
  EXPECT_EQ(MustParse(Syntax::kWordPrefix, "['IMPLY', 'a', 'EQUAL', 'b', 'UNTIL', 'NEXT', 'c', 'OR', 'd', 'e']", s),
            MustParse(Syntax::kInfix, "a -> (b <-> (X c U (d | e)))", s));
  EXPECT_EQ(MustParse(Syntax::kWordPrefix, "[\"and\", \"eventually\", a, b]", s),
            MustParse(Syntax::kInfix, "F a & b", s));
}

TEST(LtlSyntax, PrintersRoundTrip) {
  FormulaStore s;
  for (const char* text :
       {"F (enter(room_2) & F reach(object_5)) & G !p1", "a U (b R (c W (d M e)))", "!(a <-> b) xor (X X c -> true)",
        "\"two words\" & \"F\" & \"t\" | false", "G F a", "!!a", "X(a & b)"}) {
    const FormulaId f = MustParse(Syntax::kInfix, text, s);
    for (Syntax syntax : {Syntax::kInfix, Syntax::kSpotPrefix, Syntax::kWordPrefix}) {
      const std::string printed = Print(syntax, s, f);
      auto back = ParseFormula(syntax, printed, s);
      ASSERT_TRUE(back.ok()) << SyntaxName(syntax) << " " << printed << ": " << back.status();
      EXPECT_EQ(*back, f) << SyntaxName(syntax) << ": " << text << " printed as " << printed;
    }
  }
  EXPECT_EQ(ToInfix(s, MustParse(Syntax::kInfix, "F(a&b)|!c", s)), "F(a & b) | !c");
  EXPECT_EQ(ToSpotPrefix(s, MustParse(Syntax::kInfix, "(a -> b) <-> c", s)), "e i a b c");
  EXPECT_EQ(ToWordPrefix(s, MustParse(Syntax::kInfix, "F enter(room_2)", s)), "['EVENTUALLY', 'enter(room_2)']");
}

struct BadInput {
  Syntax syntax;
  const char* text;
  std::vector<const char*> message_parts;
};

class LtlSyntaxErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(LtlSyntaxErrors, NameTokenAndExpectation) {
  FormulaStore s;
  auto f = ParseFormula(GetParam().syntax, GetParam().text, s);
  ASSERT_FALSE(f.ok()) << GetParam().text;
  EXPECT_EQ(f.status().code(), absl::StatusCode::kInvalidArgument);
  for (const char* part : GetParam().message_parts) EXPECT_THAT(f.status().message(), HasSubstr(part));
}

INSTANTIATE_TEST_SUITE_P(
    All, LtlSyntaxErrors,
    ::testing::Values(
        BadInput{Syntax::kWordPrefix,
                 "['AND', 'EVENTUALLY', 'enter(room_2)']",
                 {"token 1 of 3", "'AND'", "takes 2 operands", "only 1"}},
        BadInput{Syntax::kWordPrefix, "['EVENTUALLY', 'a', 'b']", {"leftover", "token 3 of 3", "'b'"}},
        BadInput{Syntax::kWordPrefix, "['EVENTUAL', 'a']", {"token 1 of 2", "not a known operator", "EVENTUALLY"}},
        BadInput{Syntax::kWordPrefix, "['AND', 'a', 'b'", {"unbalanced bracket"}},
        BadInput{Syntax::kWordPrefix, "'AND', 'a', 'b']", {"unbalanced bracket"}},
        BadInput{Syntax::kWordPrefix, "['AND', ['a'], 'b']", {"unbalanced bracket"}},
        BadInput{Syntax::kWordPrefix, "[]", {"empty"}}, BadInput{Syntax::kWordPrefix, "['a''b']", {"expected ','"}},
        BadInput{Syntax::kSpotPrefix, "& F p1", {"token 1 of 3", "'&'", "takes 2 operands"}},
        BadInput{Syntax::kSpotPrefix, "F p1 p2", {"leftover", "token 3 of 3"}},
        BadInput{Syntax::kSpotPrefix, "-> p1 p2", {"token 1 of 3", "neither an operator"}},
        BadInput{Syntax::kSpotPrefix, "", {"empty"}},
        BadInput{Syntax::kInfix, "a &", {"token 3", "end of the formula", "expected an operand"}},
        BadInput{Syntax::kInfix, "(a | b", {"unbalanced '('", "expected ')'"}},
        BadInput{Syntax::kInfix, "a | b)", {"token 4", "unbalanced ')'"}},
        BadInput{Syntax::kInfix, "a b", {"token 2", "leftover"}},
        BadInput{Syntax::kInfix, "& a", {"token 1", "missing its left operand"}},
        BadInput{Syntax::kInfix, "a $ b", {"character 3", "unexpected character"}},
        BadInput{Syntax::kInfix, "\"open", {"unterminated"}}, BadInput{Syntax::kInfix, "  ", {"empty"}}));

TEST(LtlSyntax, DeepNestingIsAnErrorNotACrash) {
  FormulaStore s;
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "! ";
  deep += "a";
  EXPECT_FALSE(ParseSpotPrefix(deep, s).ok());
  EXPECT_FALSE(ParseInfix(deep, s).ok());
  // A flat chain is one level of nesting, but the tree it builds stays bounded (see spot_lexing_test.cc).
  std::string chain = "a";
  for (int i = 0; i < 10001; ++i) chain += " & a";
  EXPECT_FALSE(ParseInfix(chain, s).ok());
}

// Word lists read operators in any letter case, so an atom spelled like one could not be printed back as a word
// list; every syntax refuses it, naming the operator.
TEST(LtlSyntax, AtomsSpelledLikeWordOperatorsAreRefusedInEverySyntax) {
  FormulaStore s;
  auto spot = ParseFormula(Syntax::kSpotPrefix, "& F truE p1", s);
  ASSERT_FALSE(spot.ok());
  EXPECT_THAT(spot.status().message(), HasSubstr("operator TRUE"));
  auto infix = ParseFormula(Syntax::kInfix, "F \"Always\" & p1", s);
  ASSERT_FALSE(infix.ok());
  EXPECT_THAT(infix.status().message(), HasSubstr("operator ALWAYS"));
  auto words = ParseFormula(Syntax::kWordPrefix, "['EVENTUALLY', 'negation']", s);
  ASSERT_FALSE(words.ok());  // read as the operator, which then lacks its operand
  // Atoms that merely contain an operator's letters stay atoms.
  EXPECT_TRUE(ParseFormula(Syntax::kSpotPrefix, "& F trueish p_and", s).ok());
}

// No syntax can print an atom with control characters back, so none reads one (found by the word-list fuzzer).
TEST(LtlSyntax, AtomsWithControlCharactersAreRefused) {
  FormulaStore s;
  std::string words = "['EVENTUALLY', 'a";
  words.push_back('\0');
  words.append("b']");
  auto parsed = ParseFormula(Syntax::kWordPrefix, words, s);
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(parsed.status().message(), HasSubstr("printable ASCII"));
  auto infix = ParseFormula(Syntax::kInfix, "F \"a\tb\"", s);
  ASSERT_FALSE(infix.ok());
  EXPECT_THAT(infix.status().message(), HasSubstr("printable ASCII"));
}

}  // namespace
}  // namespace sgplan::ltl
