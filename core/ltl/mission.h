// A mission's text to what the planner needs, the one path every caller takes: ParseMission (parse in any syntax,
// rename the atoms through aliases, check them against a scene's ids) and CompileMission (that, then the
// classification and the minimal automaton over the atoms in one call, for the CLI, the benchmarks and the
// tests). The service labels the scene between the two (server/mission_rpcs.cc, CompileMissionForScene).
#ifndef SGPLAN_CORE_LTL_MISSION_H_
#define SGPLAN_CORE_LTL_MISSION_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/ltl/atom_binding.h"
#include "core/ltl/dfa.h"
#include "core/ltl/formula.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {

struct CompiledMission {
  FormulaId formula = 0;                  // after alias renaming, in the caller's store
  std::vector<std::string> propositions;  // sorted atoms of the formula (or the caller's order)
  bool co_safe = false;
  Dfa dfa;
};

// Parses `text` in `syntax` and renames its atoms through `aliases` (may be empty; atoms without one stay). With
// `scene` (may be null), every atom must name one of its rooms, objects or floors: an unknown id is an error
// listing the closest ones.
absl::StatusOr<FormulaId> ParseMission(FormulaStore& store, Syntax syntax, absl::string_view text,
                                       const AtomAliases& aliases = {}, const SceneIds* scene = nullptr);

// Parses `text`, renames through `aliases` (may be empty), and builds the minimal DFA over the full alphabet of the
// formula's atoms — or over `propositions` when given (in that order). Unsatisfiable formulas are an error;
// `options` carries the construction's limits and stop condition.
absl::StatusOr<CompiledMission> CompileMission(FormulaStore& store, Syntax syntax, absl::string_view text,
                                               const AtomAliases& aliases = {},
                                               std::vector<std::string> propositions = {},
                                               const DfaBuildOptions& options = {});

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_MISSION_H_
