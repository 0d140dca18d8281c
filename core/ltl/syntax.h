// The three textual syntaxes of a mission formula: parsers and printers for Spot's infix syntax, Spot's prefix
// token stream (`& F p1 ! p2`, `i` implies, `e` equivalence) and the paper's word lists
// (`['AND', 'EVENTUALLY', 'enter(room_2)']`). Parse errors name the token index and what was expected, so that a
// language model can repair its output from the message alone.
#ifndef SGPLAN_CORE_LTL_SYNTAX_H_
#define SGPLAN_CORE_LTL_SYNTAX_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/ltl/formula.h"

namespace sgplan::ltl {

enum class Syntax { kInfix, kSpotPrefix, kWordPrefix };

// "infix", "spot-prefix", "word-prefix".
absl::StatusOr<Syntax> ParseSyntaxName(absl::string_view name);
absl::string_view SyntaxName(Syntax syntax);

// Infix, Spot's syntax and lexing: ! & | -> <-> xor X F G U R W M true false, parentheses, atoms `p1`,
// `"quoted"`, `enter(room_2)`. Also && || => <=> ^ 1 0 (and Spot's other spellings), X[!] for X, V for R, and N
// (weak next). Operator letters glue as in Spot: `GFa` is G F a, `Fp2` is F p2, `"Fp2"` the atom (the rules
// are in internal::ReadSpotWord). Precedence as Spot's (loosest first): -> and <-> (right-associative), |, xor,
// &, U R W M (right-associative), unary.
absl::StatusOr<FormulaId> ParseInfix(absl::string_view text, FormulaStore& store);
// Spot prefix tokens separated by blanks: & | ! F G X N U R V W M i e ^ t f true false, atoms bare or quoted.
absl::StatusOr<FormulaId> ParseSpotPrefix(absl::string_view text, FormulaStore& store);
// Word list, bracketed/quoted or bare: NEGATION AND OR IMPLY EQUAL UNTIL ALWAYS EVENTUALLY NEXT (plus RELEASE,
// WEAK_UNTIL, STRONG_RELEASE, WEAK_NEXT, XOR, TRUE, FALSE); operator words are case-insensitive.
absl::StatusOr<FormulaId> ParseWordPrefix(absl::string_view text, FormulaStore& store);
absl::StatusOr<FormulaId> ParseFormula(Syntax syntax, absl::string_view text, FormulaStore& store);

// Printers. Each output parses back (with the same syntax) to the same FormulaId. Infix is laid out as Spot
// prints (`GFa`, `F!a`, `a U b`), with atoms Spot's lexing would read otherwise quoted (`"Fp2"`); weak next (from
// NNF) prints as its own operator (N, WEAK_NEXT).
std::string ToInfix(const FormulaStore& store, FormulaId f);
std::string ToSpotPrefix(const FormulaStore& store, FormulaId f);
std::string ToWordPrefix(const FormulaStore& store, FormulaId f);  // `['AND', 'EVENTUALLY', 'p1', ...]`
std::string Print(Syntax syntax, const FormulaStore& store, FormulaId f);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_SYNTAX_H_
