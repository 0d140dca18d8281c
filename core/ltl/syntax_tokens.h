// Internal to the syntax files: lexical rules shared by the parsers and printers (what a bare atom looks like,
// which words are keywords, how errors quote tokens).
#ifndef SGPLAN_CORE_LTL_SYNTAX_TOKENS_H_
#define SGPLAN_CORE_LTL_SYNTAX_TOKENS_H_

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "core/ltl/formula.h"

namespace sgplan::ltl::internal {

// Formulas nested deeper than this (FormulaStore::nesting: a chain `a & b & c` is one level) are rejected by the
// parsers.
inline constexpr size_t kMaxFormulaDepth = 1000;
// Bound on the height of the tree (long chains included), which the recursive algorithms descend: a chain this
// long parses, compiles and prints within 512 KiB of stack in a Release build, a sixteenth of a thread's 8 MiB.
inline constexpr size_t kMaxFormulaTreeDepth = 5000;

// The parsers' depth checks on a finished formula: OK, or an error (prefixed with `what`) naming the bound.
absl::Status CheckFormulaDepth(const FormulaStore& store, FormulaId f, absl::string_view what);

// How Spot's infix lexer reads the word at the start of `text` (the longest match; on equal length constants
// first, then xor, then operator letters, then atoms):
//  - `true` / `false` in any letter case, `1`, `0`: constants; `xor`: the operator;
//  - the letters F G X (unary), U R V W M (binary), S (Spot's since) alone are operators; N alone is weak next;
//  - an atom is [A-Za-z_][A-Za-z0-9_.]* that does not start with F, G or X, or F/G/X followed by a digit
//    (`X1`, `F100ZX`); so `GFa` reads G, then F, then the atom a;
//  - where a binary operator is expected (after an atom or ')'), no atom starts with F G M R U V W X either:
//    `(a)Ub` is a U b, while `aUb` is one atom.
// Not Spot's: an atom is followed immediately by one balanced group of [A-Za-z0-9_., -] characters in
// parentheses, which belongs to it (`enter(room_2)`, `Fenter(room_2)` = F enter(room_2)).
struct SpotWord {
  enum Kind { kNone, kAtom, kTrue, kFalse, kOperator, kSince } kind = kNone;  // S: past time, not supported
  Op op = Op::kTrue;                                                          // for kOperator
  size_t length = 0;
};
SpotWord ReadSpotWord(absl::string_view text, bool after_operand);
// Whether `atom` written bare reads back, as an operand, as exactly that atom.
bool ReadsAsBareInfixAtom(absl::string_view atom);

// `name` or `name(args)`: identifier [A-Za-z_][A-Za-z0-9_.]*, optionally one balanced parenthesised group of
// [A-Za-z0-9_., -] characters. Returns the length of the longest such prefix of text (0 if none). The prefix
// syntaxes, whose tokens are separated by blanks, read atoms this way.
size_t BareAtomLength(absl::string_view text);
bool IsBareAtom(absl::string_view text);

// Keywords of any syntax (true, F, U, i, e, t, AND, NEGATION, ...): atoms spelled like them are quoted in output.
bool IsKeywordOfAnySyntax(absl::string_view word);

// The word-list operator (NEGATION, AND, TRUE, ...) `word` spells in some letter case, "" if none. Word lists
// read operators in any case, so an atom spelled like one could not be printed back as a word list: every
// parser refuses such atoms.
absl::string_view WordOperatorSpelledBy(absl::string_view word);

// Whether `text` has a byte outside printable ASCII, or a double quote: atoms may not (no syntax could print
// them back: infix and Spot prefix quote atoms with ", word lists with ').
bool HasUnprintableAtomCharacter(absl::string_view text);

// `'text'` with control characters escaped, for error messages.
std::string QuoteForMessage(absl::string_view text);

// Levenshtein distance (for "did you mean" hints).
size_t EditDistance(absl::string_view a, absl::string_view b);

}  // namespace sgplan::ltl::internal

#endif  // SGPLAN_CORE_LTL_SYNTAX_TOKENS_H_
