// Syntactic classification of formulas: negation normal form, syntactic co-safety (paper §III: only X, F, U and
// boolean connectives in NNF), and finite-trace satisfiability.
#ifndef SGPLAN_CORE_LTL_CLASSIFY_H_
#define SGPLAN_CORE_LTL_CLASSIFY_H_

#include "absl/status/statusor.h"
#include "core/ltl/formula.h"

namespace sgplan::ltl {

// Negation normal form over {true, false, atom, !atom, &, |, X, N (weak next), F, G, U, R, W, M}: ->, <->, xor are
// expanded, negations pushed to atoms with LTLf dualities (!X a = N !a, !(a U b) = !a R !b, ...), and boolean
// constants folded.
FormulaId ToNnf(FormulaStore& store, FormulaId f);

// True when the NNF of f uses only atoms, negated atoms, &, |, X, F, U (and true/false).
bool IsSyntacticallyCoSafe(FormulaStore& store, FormulaId f);

// Whether some non-empty finite word satisfies f (LTLf). Errors when f has more than
// kMaxFullAlphabetPropositions atoms.
absl::StatusOr<bool> IsSatisfiable(FormulaStore& store, FormulaId f);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_CLASSIFY_H_
