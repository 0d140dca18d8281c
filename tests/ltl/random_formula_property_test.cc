// Property tests over thousands of random formulas (size <= 12, 3-4 atoms): the DFA accepts exactly the words the
// reference evaluator says satisfy the formula (all words up to length 4 over 3 atoms, plus random longer ones),
// the DFA is minimal (all states reachable, no two equivalent — by an independent pairwise product search), the
// listed-alphabet DFA agrees with the full one, and print -> parse round-trips in every syntax, also written
// without blanks the way Spot users glue formulas (GFa, (a)U(b)) and over atoms Spot's lexing reads specially.
#include <deque>
#include <random>

#include <gtest/gtest.h>
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"

#include "core/ltl/classify.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "tests/ltl/ltlf_reference.h"

namespace sgplan::ltl {
namespace {

const std::vector<std::string> kThree = {"a", "b", "c"};
const std::vector<std::string> kFour = {"a", "b", "c", "enter(room_2)"};

Dfa MustBuild(FormulaStore& store, FormulaId f, const std::vector<std::string>& props, DfaAlphabet alphabet) {
  DfaBuildOptions options;
  options.allow_unsatisfiable = true;
  auto dfa = BuildDfa(store, f, props, std::move(alphabet), options);
  EXPECT_TRUE(dfa.ok()) << dfa.status();
  return dfa.ok() ? *std::move(dfa) : Dfa();
}

// Whether states p and q of the same DFA accept different suffixes (including the empty one).
bool Distinguishable(const Dfa& dfa, uint32_t p, uint32_t q) {
  absl::flat_hash_set<std::pair<uint32_t, uint32_t>> seen = {{p, q}};
  std::deque<std::pair<uint32_t, uint32_t>> queue = {{p, q}};
  while (!queue.empty()) {
    auto [x, y] = queue.front();
    queue.pop_front();
    if (dfa.is_accepting(x) != dfa.is_accepting(y)) return true;
    for (uint32_t a = 0; a < dfa.num_letters(); ++a) {
      auto next = std::make_pair(dfa.NextByLetter(x, a), dfa.NextByLetter(y, a));
      if (seen.insert(next).second) queue.push_back(next);
    }
  }
  return false;
}

void ExpectMinimal(const Dfa& dfa, const std::string& context) {
  std::vector<bool> reached(dfa.num_states(), false);
  std::deque<uint32_t> queue = {dfa.initial_state()};
  reached[dfa.initial_state()] = true;
  while (!queue.empty()) {
    const uint32_t q = queue.front();
    queue.pop_front();
    for (uint32_t a = 0; a < dfa.num_letters(); ++a) {
      const uint32_t t = dfa.NextByLetter(q, a);
      if (!reached[t]) reached[t] = true, queue.push_back(t);
    }
  }
  for (uint32_t q = 0; q < dfa.num_states(); ++q) EXPECT_TRUE(reached[q]) << context << ": state " << q;
  for (uint32_t p = 0; p < dfa.num_states(); ++p) {
    for (uint32_t q = p + 1; q < dfa.num_states(); ++q) {
      EXPECT_TRUE(Distinguishable(dfa, p, q)) << context << ": states " << p << " and " << q << " are equivalent";
    }
  }
}

// Every word of length 1..max_length over 2^|props| letters.
void ForAllWords(size_t num_props, size_t max_length, const std::function<void(const std::vector<uint64_t>&)>& fn) {
  const uint64_t letters = uint64_t{1} << num_props;
  std::vector<uint64_t> word;
  std::function<void()> extend = [&] {
    if (!word.empty()) fn(word);
    if (word.size() == max_length) return;
    for (uint64_t m = 0; m < letters; ++m) {
      word.push_back(m);
      extend();
      word.pop_back();
    }
  };
  extend();
}

TEST(LtlRandomFormulas, DfaMatchesReferenceOnAllShortWordsAndIsMinimal) {
  std::mt19937 rng(20240512);
  int satisfiable = 0, checked = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    FormulaStore store;
    const FormulaId f = testing::RandomFormula(store, kThree, 12, rng);
    const std::string text = ToInfix(store, f);
    const Dfa dfa = MustBuild(store, f, kThree, DfaAlphabet::Full());
    bool any = false;
    ForAllWords(3, 4, [&](const std::vector<uint64_t>& word) {
      const bool expected = testing::EvaluateLtlf(store, f, kThree, word);
      any = any || expected;
      ASSERT_EQ(dfa.Accepts(word), expected) << text << " on a word of length " << word.size();
      ++checked;
    });
    ExpectMinimal(dfa, text);
    auto sat = IsSatisfiable(store, f);
    ASSERT_TRUE(sat.ok());
    if (any) {
      EXPECT_TRUE(*sat) << text;  // a witness exists
    }
    satisfiable += *sat;
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(satisfiable, 500);  // the generator is not degenerate
  EXPECT_GT(checked, 1000000);
}

TEST(LtlRandomFormulas, DfaMatchesReferenceOnRandomLongWordsOverFourAtoms) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 1500; ++trial) {
    FormulaStore store;
    const FormulaId f = testing::RandomFormula(store, kFour, 12, rng);
    const std::string text = ToInfix(store, f);
    const Dfa dfa = MustBuild(store, f, kFour, DfaAlphabet::Full());
    for (int w = 0; w < 40; ++w) {
      std::vector<uint64_t> word(1 + rng() % 12);
      for (auto& m : word) m = rng() % 16;
      ASSERT_EQ(dfa.Accepts(word), testing::EvaluateLtlf(store, f, kFour, word)) << text;
    }
    if (trial % 10 == 0) ExpectMinimal(dfa, text);
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(LtlRandomFormulas, ListedAlphabetAgreesWithFullAlphabetAndIsMinimal) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 1000; ++trial) {
    FormulaStore store;
    const FormulaId f = testing::RandomFormula(store, kThree, 12, rng);
    const Dfa full = MustBuild(store, f, kThree, DfaAlphabet::Full());
    std::vector<uint64_t> listed;
    for (uint64_t m = 0; m < 8; ++m) {
      if (rng() % 2) listed.push_back(m);
    }
    const Dfa part = MustBuild(store, f, kThree, DfaAlphabet::Listed(listed));
    ExpectMinimal(part, ToInfix(store, f));
    for (int w = 0; w < 30; ++w) {
      std::vector<uint64_t> word(1 + rng() % 6);
      bool inside = true;
      for (auto& m : word) {
        m = rng() % 8;
        inside = inside && std::find(listed.begin(), listed.end(), m) != listed.end();
      }
      ASSERT_EQ(part.Accepts(word), inside && full.Accepts(word)) << ToInfix(store, f);
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(LtlRandomFormulas, PrintParseRoundTripsInEverySyntax) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3000; ++trial) {
    FormulaStore store;
    const FormulaId f = testing::RandomFormula(store, kFour, 12, rng);
    for (Syntax syntax : {Syntax::kInfix, Syntax::kSpotPrefix, Syntax::kWordPrefix}) {
      const std::string printed = Print(syntax, store, f);
      auto back = ParseFormula(syntax, printed, store);
      ASSERT_TRUE(back.ok()) << printed << ": " << back.status();
      ASSERT_EQ(*back, f) << SyntaxName(syntax) << ": " << printed;
    }
  }
}

// Atoms whose bare spelling Spot reads as something else (Fp2 is F p2, N is weak next here, V release), or
// reads as an atom although it starts like an operator (X1, Ua, aUb), and how a formula written without blanks
// spells each.
const std::vector<std::pair<std::string, std::string>> kTrickyAtoms = {
    {"a", "a"},     {"p1", "p1"},       {"Fp2", "\"Fp2\""}, {"X1", "X1"},   {"Ua", "Ua"},
    {"aUb", "aUb"}, {"GFa", "\"GFa\""}, {"N", "\"N\""},     {"V", "\"V\""}, {"enter(room_2)", "enter(room_2)"}};

// Some strong nexts of f turned weak, so that printed NNF-like formulas are covered too.
FormulaId WithSomeWeakNexts(FormulaStore& store, FormulaId f, std::mt19937& rng) {
  const FormulaNode n = store.node(f);
  if (IsUnary(n.op)) {
    const FormulaId operand = WithSomeWeakNexts(store, n.lhs, rng);
    const Op op = n.op == Op::kNext && rng() % 2 ? Op::kWeakNext : n.op;
    return store.Unary(op, operand);
  }
  if (IsBinary(n.op)) {
    const FormulaId lhs = WithSomeWeakNexts(store, n.lhs, rng);
    return store.Binary(n.op, lhs, WithSomeWeakNexts(store, n.rhs, rng));
  }
  return f;
}

// f with no blank at all: unary operators glued to their operand, letter binary operators and xor between
// parenthesised operands (`(a)U(b)`), symbol operators between bare ones (`a&Fb`). Written here, apart from the
// printer under test.
std::string WithoutBlanks(const FormulaStore& store, FormulaId f) {
  const FormulaNode& n = store.node(f);
  auto wrapped = [&](FormulaId g) { return absl::StrCat("(", WithoutBlanks(store, g), ")"); };
  auto operand = [&](FormulaId g) { return IsBinary(store.op(g)) ? wrapped(g) : WithoutBlanks(store, g); };
  switch (n.op) {
    case Op::kTrue:
      return "true";
    case Op::kFalse:
      return "false";
    case Op::kAtom:
      for (const auto& [name, spelled] : kTrickyAtoms) {
        if (name == store.atom_name(n.atom)) return spelled;
      }
      return "?";
    case Op::kNot:
      return absl::StrCat("!", operand(n.lhs));
    case Op::kNext:
      return absl::StrCat("X", operand(n.lhs));
    case Op::kWeakNext:
      return absl::StrCat("N", wrapped(n.lhs));
    case Op::kFinally:
      return absl::StrCat("F", operand(n.lhs));
    case Op::kGlobally:
      return absl::StrCat("G", operand(n.lhs));
    case Op::kAnd:
      return absl::StrCat(operand(n.lhs), "&", operand(n.rhs));
    case Op::kOr:
      return absl::StrCat(operand(n.lhs), "|", operand(n.rhs));
    case Op::kImplies:
      return absl::StrCat(operand(n.lhs), "->", operand(n.rhs));
    case Op::kEquiv:
      return absl::StrCat(operand(n.lhs), "<->", operand(n.rhs));
    case Op::kXor:
      return absl::StrCat(wrapped(n.lhs), "xor", wrapped(n.rhs));
    case Op::kUntil:
      return absl::StrCat(wrapped(n.lhs), "U", wrapped(n.rhs));
    case Op::kRelease:
      return absl::StrCat(wrapped(n.lhs), "R", wrapped(n.rhs));
    case Op::kWeakUntil:
      return absl::StrCat(wrapped(n.lhs), "W", wrapped(n.rhs));
    case Op::kStrongRelease:
      return absl::StrCat(wrapped(n.lhs), "M", wrapped(n.rhs));
  }
  return "?";
}

TEST(LtlRandomFormulas, WrittenWithoutBlanksAndPrintedTheyReadBackOverTrickyAtoms) {
  std::vector<std::string> atoms;
  for (const auto& [name, spelled] : kTrickyAtoms) atoms.push_back(name);
  std::mt19937 rng(19);
  for (int trial = 0; trial < 3000; ++trial) {
    FormulaStore store;
    const FormulaId f = WithSomeWeakNexts(store, testing::RandomFormula(store, atoms, 12, rng), rng);
    const std::string glued = WithoutBlanks(store, f);
    ASSERT_EQ(glued.find(' '), std::string::npos) << glued;
    auto read = ParseInfix(glued, store);
    ASSERT_TRUE(read.ok()) << glued << ": " << read.status();
    ASSERT_EQ(*read, f) << glued << " read as " << ToInfix(store, *read) << ", expected " << ToInfix(store, f);
    for (Syntax syntax : {Syntax::kInfix, Syntax::kSpotPrefix, Syntax::kWordPrefix}) {
      const std::string printed = Print(syntax, store, f);
      auto back = ParseFormula(syntax, printed, store);
      ASSERT_TRUE(back.ok()) << printed << ": " << back.status();
      ASSERT_EQ(*back, f) << SyntaxName(syntax) << ": " << printed;
    }
  }
}

TEST(LtlRandomFormulas, NnfPreservesSemantics) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    FormulaStore store;
    const FormulaId f = testing::RandomFormula(store, kThree, 12, rng);
    const FormulaId nnf = ToNnf(store, f);
    for (int w = 0; w < 30; ++w) {
      std::vector<uint64_t> word(1 + rng() % 6);
      for (auto& m : word) m = rng() % 8;
      ASSERT_EQ(testing::EvaluateLtlf(store, nnf, kThree, word), testing::EvaluateLtlf(store, f, kThree, word))
          << ToInfix(store, f) << " vs NNF " << ToInfix(store, nnf);
    }
  }
}

}  // namespace
}  // namespace sgplan::ltl
