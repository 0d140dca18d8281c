// The LTLf (finite-trace LTL, strong next) to DFA translation: formula progression over canonical
// obligation sets (a monotone DNF of next-position obligations), then minimisation. On a finite word, `X f` is
// false at the last position and `G f` holds there iff f does.
#ifndef SGPLAN_CORE_LTL_LTLF_TO_DFA_H_
#define SGPLAN_CORE_LTL_LTLF_TO_DFA_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/ltl/dfa.h"
#include "core/ltl/formula.h"

namespace sgplan::ltl {

struct DfaBuildOptions {
  bool minimize = true;
  // By default an unsatisfiable formula (no accepted word over the alphabet) is an error.
  bool allow_unsatisfiable = false;
};

// Every atom of f must be one of `propositions` (ordered; bit i = propositions[i]). A full alphabet needs
// |propositions| <= kMaxFullAlphabetPropositions; a listed one builds only over the listed masks, so its cost is
// in the number of distinct labels, not 2^|AP|.
absl::StatusOr<Dfa> BuildDfa(FormulaStore& store, FormulaId f, std::vector<std::string> propositions,
                             DfaAlphabet alphabet = DfaAlphabet::Full(), DfaBuildOptions options = {});

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_LTLF_TO_DFA_H_
