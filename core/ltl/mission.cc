#include "core/ltl/mission.h"

#include "core/common/status_macros.h"
#include "core/ltl/classify.h"
#include "core/ltl/ltlf_to_dfa.h"

namespace sgplan::ltl {

absl::StatusOr<FormulaId> ParseMission(FormulaStore& store, Syntax syntax, absl::string_view text,
                                       const AtomAliases& aliases, const SceneIds* scene) {
  SGPLAN_ASSIGN_OR_RETURN(const FormulaId parsed, ParseFormula(syntax, text, store));
  SGPLAN_ASSIGN_OR_RETURN(const FormulaId renamed, RenameAtoms(store, parsed, aliases, /*require_all=*/false));
  if (scene != nullptr) SGPLAN_RETURN_IF_ERROR(CheckAtomsAgainstScene(store, renamed, *scene));
  return renamed;
}

absl::StatusOr<CompiledMission> CompileMission(FormulaStore& store, Syntax syntax, absl::string_view text,
                                               const AtomAliases& aliases, std::vector<std::string> propositions,
                                               const DfaBuildOptions& options) {
  SGPLAN_ASSIGN_OR_RETURN(const FormulaId renamed, ParseMission(store, syntax, text, aliases));
  CompiledMission mission;
  mission.formula = renamed;
  mission.propositions = propositions.empty() ? store.Atoms(renamed) : std::move(propositions);
  mission.co_safe = IsSyntacticallyCoSafe(store, renamed);
  SGPLAN_ASSIGN_OR_RETURN(mission.dfa, BuildDfa(store, renamed, mission.propositions, DfaAlphabet::Full(), options));
  return mission;
}

}  // namespace sgplan::ltl
