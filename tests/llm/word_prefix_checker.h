// tests/llm: a FormulaChecker for tests — parses the paper's prefix word lists (['AND', 'EVENTUALLY',
// 'enter(room_2)', …]) with arity checks and token-position errors, normalises to Spot's prefix tokens over
// the proposition names, and reports syntactic co-safety. A stand-in for the LTL module's checker.
#ifndef SGPLAN_TESTS_LLM_WORD_PREFIX_CHECKER_H_
#define SGPLAN_TESTS_LLM_WORD_PREFIX_CHECKER_H_

#include "llm_client/formula_checker.h"

namespace sgplan::llm::testing {

class WordPrefixChecker : public FormulaChecker {
 public:
  absl::StatusOr<CheckedFormula> Check(absl::string_view candidate) const override;
};

// Replaces proposition names by p1, p2, … in order of first appearance (the ap_dict.txt numbering).
std::string RenameToNumberedPropositions(const CheckedFormula& formula);

}  // namespace sgplan::llm::testing

#endif  // SGPLAN_TESTS_LLM_WORD_PREFIX_CHECKER_H_
