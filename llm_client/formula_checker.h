// llm_client: the seam to the LTL module used by mission translation. A checker takes the formula text the
// LLM produced (the paper's prefix word list, e.g. ['AND', 'EVENTUALLY', 'enter(room_2)', …]) and either
// accepts it — normalised formula, proposition list, co-safety — or rejects it with the exact message the
// LLM is re-prompted with (syntax error naming the token position, unsatisfiable formula, …).
#ifndef SGPLAN_LLM_CLIENT_FORMULA_CHECKER_H_
#define SGPLAN_LLM_CLIENT_FORMULA_CHECKER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sgplan::llm {

struct CheckedFormula {
  std::string formula;                    // normalised, in the LTL module's canonical syntax
  std::vector<std::string> propositions;  // "enter(room_10)", "reach(object_21)", "enter(floor_0)"
  bool co_safe = false;
};

class FormulaChecker {
 public:
  virtual ~FormulaChecker() = default;
  virtual absl::StatusOr<CheckedFormula> Check(absl::string_view candidate) const = 0;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_FORMULA_CHECKER_H_
