// The Dfa contract the planner codes against: validation, complete Next over any mask, sinks, accepting sinks,
// restriction to occurring masks, minimisation to a canonical numbering, re-indexing propositions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/dfa.h"
#include "core/ltl/dfa_equivalence.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using ::testing::HasSubstr;

TEST(LtlDfaContract, CreateValidatesItsInput) {
  EXPECT_THAT(Dfa::Create({"a"}, DfaAlphabet::Full(), 0, {0}, {false}).status().message(), HasSubstr("expected 1"));
  EXPECT_THAT(Dfa::Create({"a"}, DfaAlphabet::Full(), 2, {0, 0}, {false}).status().message(),
              HasSubstr("initial state 2"));
  EXPECT_THAT(Dfa::Create({"a"}, DfaAlphabet::Full(), 0, {0, 3}, {false}).status().message(), HasSubstr("target 3"));
  EXPECT_THAT(Dfa::Create({"a", "a"}, DfaAlphabet::Full(), 0, {0, 0, 0, 0}, {false}).status().message(),
              HasSubstr("repeated"));
  EXPECT_THAT(Dfa::Create({"a"}, DfaAlphabet::Listed({1, 1}), 0, {0, 0, 0}, {false}).status().message(),
              HasSubstr("listed twice"));
  EXPECT_THAT(Dfa::Create({"a"}, DfaAlphabet::Listed({4}), 0, {0, 0}, {false}).status().message(),
              HasSubstr("bits beyond"));
  std::vector<std::string> many(65);
  for (size_t i = 0; i < many.size(); ++i) many[i] = absl::StrCat("p", i * 7);
  EXPECT_THAT(Dfa::Create(many, DfaAlphabet::Listed({}), 0, {0}, {false}).status().message(), HasSubstr("at most 64"));
}

TEST(LtlDfaContract, DefaultIsTheEmptyLanguage) {
  const Dfa dfa;
  EXPECT_EQ(dfa.num_states(), 1u);
  EXPECT_TRUE(dfa.is_sink(0));
  EXPECT_EQ(dfa.Next(0, ~uint64_t{0}), 0u);
}

TEST(LtlDfaContract, NextIsCompleteAndSinksAreMarked) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F a & G !b", store), {"a", "b"});
  ASSERT_TRUE(dfa.ok());
  int sinks = 0, accepting_sinks = 0;
  for (uint32_t q = 0; q < dfa->num_states(); ++q) {
    for (uint64_t m = 0; m < 8; ++m) EXPECT_LT(dfa->Next(q, m | (uint64_t{1} << 40)), dfa->num_states());
    sinks += dfa->is_sink(q);
    accepting_sinks += dfa->is_accepting_sink(q);
  }
  EXPECT_EQ(sinks, 1);
  EXPECT_EQ(accepting_sinks, 0);  // reading b later still rejects
  auto done = BuildDfa(store, *ParseInfix("F a", store), {"a"});
  ASSERT_TRUE(done.ok());
  const uint32_t after = done->Next(done->initial_state(), 1);
  EXPECT_TRUE(done->is_accepting_sink(after));
  EXPECT_FALSE(done->is_sink(done->initial_state()));
}

TEST(LtlDfaContract, RestrictToMasksIsAFlatTable) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("F (a & X b)", store), {"a", "b"});
  ASSERT_TRUE(dfa.ok());
  const std::vector<uint64_t> masks = {0b00, 0b01, 0b10};
  const DfaTable table = RestrictToMasks(*dfa, masks);
  ASSERT_EQ(table.next.size(), dfa->num_states() * masks.size());
  for (uint32_t q = 0; q < table.num_states; ++q) {
    EXPECT_EQ(table.accepting[q] != 0, dfa->is_accepting(q));
    for (uint32_t l = 0; l < masks.size(); ++l) EXPECT_EQ(table.Next(q, l), dfa->Next(q, masks[l]));
  }
  // a then b is accepted through the table.
  uint32_t q = table.initial_state;
  q = table.Next(q, 1);
  q = table.Next(q, 2);
  EXPECT_TRUE(table.accepting[q]);
}

TEST(LtlDfaContract, EquivalentFormulasGiveIdenticalMinimalAutomata) {
  FormulaStore store;
  auto a = BuildDfa(store, *ParseInfix("!(G !a)", store), {"a"});
  auto b = BuildDfa(store, *ParseInfix("true U a", store), {"a"});
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->num_states(), b->num_states());
  for (uint32_t q = 0; q < a->num_states(); ++q) {
    EXPECT_EQ(a->is_accepting(q), b->is_accepting(q));
    for (uint32_t l = 0; l < a->num_letters(); ++l) EXPECT_EQ(a->NextByLetter(q, l), b->NextByLetter(q, l));
  }
  auto not_minimal = BuildDfa(store, *ParseInfix("F a", store), {"a"}, DfaAlphabet::Full(), {.minimize = false});
  ASSERT_TRUE(not_minimal.ok());
  EXPECT_GE(not_minimal->num_states(), Minimize(*not_minimal).num_states());
}

TEST(LtlDfaContract, WithPropositionsReordersMasks) {
  FormulaStore store;
  auto dfa = BuildDfa(store, *ParseInfix("a U b", store), {"a", "b"});
  ASSERT_TRUE(dfa.ok());
  auto swapped = WithPropositions(*dfa, {"b", "c", "a"});
  ASSERT_TRUE(swapped.ok()) << swapped.status();
  EXPECT_TRUE(swapped->Accepts({0b100, 0b001}));   // a, then b
  EXPECT_FALSE(swapped->Accepts({0b010, 0b001}));  // c, then b
  auto check = FindDistinguishingWord(*swapped, *dfa);
  ASSERT_TRUE(check.ok());
  EXPECT_FALSE(check->has_value());
  EXPECT_FALSE(WithPropositions(*dfa, {"a"}).ok());
}

TEST(LtlDfaContract, DistinguishingWordIsShortest) {
  FormulaStore store;
  auto a = BuildDfa(store, *ParseInfix("F a", store), {"a"});
  auto b = BuildDfa(store, *ParseInfix("X F a", store), {"a"});
  ASSERT_TRUE(a.ok() && b.ok());
  auto word = FindDistinguishingWord(*a, *b);
  ASSERT_TRUE(word.ok());
  ASSERT_TRUE(word->has_value());
  EXPECT_EQ(**word, std::vector<uint64_t>{1});
}

}  // namespace
}  // namespace sgplan::ltl
