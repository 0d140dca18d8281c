// llm_client: the FormulaChecker over core/ltl that mission translation uses in the service. A candidate in
// the paper's word-prefix list syntax (['AND', 'EVENTUALLY', 'enter(room_2)', …]) is parsed (errors name
// the token), its atoms are bound to the scene's ids (an unknown id lists the closest ones), and it must be
// satisfiable on some finite path; the accepted formula is returned in Spot infix with co-safety reported.
#ifndef SGPLAN_LLM_CLIENT_LTL_FORMULA_CHECKER_H_
#define SGPLAN_LLM_CLIENT_LTL_FORMULA_CHECKER_H_

#include "core/ltl/atom_binding.h"
#include "llm_client/formula_checker.h"
#include "llm_client/scene_context.h"

namespace sgplan::llm {

class LtlFormulaChecker : public FormulaChecker {
 public:
  explicit LtlFormulaChecker(ltl::SceneIds ids) : ids_(std::move(ids)) {}
  // The ids of a SceneContext.
  static LtlFormulaChecker ForScene(const SceneContext& scene);

  absl::StatusOr<CheckedFormula> Check(absl::string_view candidate) const override;

 private:
  ltl::SceneIds ids_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_LTL_FORMULA_CHECKER_H_
