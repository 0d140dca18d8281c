// Parse + rename + classify + translate in one call.
#include "core/ltl/mission.h"

#include "core/ltl/classify.h"
#include "core/ltl/ltlf_to_dfa.h"

namespace sgplan::ltl {

absl::StatusOr<CompiledMission> CompileMission(FormulaStore& store, Syntax syntax, absl::string_view text,
                                               const AtomAliases& aliases, std::vector<std::string> propositions,
                                               const DfaBuildOptions& options) {
  auto parsed = ParseFormula(syntax, text, store);
  if (!parsed.ok()) return parsed.status();
  auto renamed = RenameAtoms(store, *parsed, aliases, /*require_all=*/false);
  if (!renamed.ok()) return renamed.status();
  CompiledMission mission;
  mission.formula = *renamed;
  mission.propositions = propositions.empty() ? store.Atoms(*renamed) : std::move(propositions);
  mission.co_safe = IsSyntacticallyCoSafe(store, *renamed);
  auto dfa = BuildDfa(store, *renamed, mission.propositions, DfaAlphabet::Full(), options);
  if (!dfa.ok()) return dfa.status();
  mission.dfa = *std::move(dfa);
  return mission;
}

}  // namespace sgplan::ltl
