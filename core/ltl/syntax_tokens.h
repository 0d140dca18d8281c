// Internal to the syntax files: lexical rules shared by the parsers and printers (what a bare atom looks like,
// which words are keywords, how errors quote tokens).
#ifndef SGPLAN_CORE_LTL_SYNTAX_TOKENS_H_
#define SGPLAN_CORE_LTL_SYNTAX_TOKENS_H_

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace sgplan::ltl::internal {

// Formulas nested deeper than this are rejected by the parsers (keeps every recursive algorithm stack-safe).
inline constexpr size_t kMaxFormulaDepth = 1000;

// `name` or `name(args)`: identifier [A-Za-z_][A-Za-z0-9_.]*, optionally one balanced parenthesised group of
// [A-Za-z0-9_., -] characters. Returns the length of the longest such prefix of text (0 if none).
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
