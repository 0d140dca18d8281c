#include "llm_client/ltl_formula_checker.h"

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/ltl/classify.h"
#include "core/ltl/dfa.h"
#include "core/ltl/syntax.h"

namespace sgplan::llm {

LtlFormulaChecker LtlFormulaChecker::ForScene(const SceneContext& scene) {
  ltl::SceneIds ids;
  ids.rooms.assign(scene.room_ids.begin(), scene.room_ids.end());
  ids.objects.assign(scene.object_ids.begin(), scene.object_ids.end());
  ids.floors.assign(scene.floor_ids.begin(), scene.floor_ids.end());
  return LtlFormulaChecker(std::move(ids));
}

absl::StatusOr<CheckedFormula> LtlFormulaChecker::Check(absl::string_view candidate) const {
  ltl::FormulaStore store;
  absl::StatusOr<ltl::FormulaId> formula = ltl::ParseWordPrefix(candidate, store);
  if (!formula.ok()) return absl::InvalidArgumentError(formula.status().message());
  if (absl::Status s = ltl::CheckAtomsAgainstScene(store, *formula, ids_); !s.ok()) {
    return absl::InvalidArgumentError(s.message());
  }
  CheckedFormula checked;
  checked.propositions = store.Atoms(*formula);
  // Satisfiability is decided over the full alphabet; beyond its limit the compile step judges the formula.
  if (checked.propositions.size() <= ltl::kMaxFullAlphabetPropositions) {
    SGPLAN_ASSIGN_OR_RETURN(const bool satisfiable, ltl::IsSatisfiable(store, *formula));
    if (!satisfiable) {
      return absl::InvalidArgumentError(
          "the formula is unsatisfiable: no finite path of the robot can satisfy it (check for contradictory "
          "requirements, e.g. a room that must both be entered and always avoided)");
    }
  }
  checked.co_safe = ltl::IsSyntacticallyCoSafe(store, *formula);
  checked.formula = ltl::ToInfix(store, *formula);
  return checked;
}

}  // namespace sgplan::llm
