// Convenience entry point: a mission formula text in any syntax, with optional aliases, to its parsed formula,
// classification and automaton over its atoms in one call — for the benchmarks and the planner's tests. The
// service compiles against a scene instead (server/mission_rpcs.cc, CompileMissionForScene).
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

// Parses `text`, renames through `aliases` (may be empty), and builds the minimal DFA over the full alphabet of the
// formula's atoms — or over `propositions` when given (in that order). Unsatisfiable formulas are an error;
// `options` carries the construction's limits and stop condition.
absl::StatusOr<CompiledMission> CompileMission(FormulaStore& store, Syntax syntax, absl::string_view text,
                                               const AtomAliases& aliases = {},
                                               std::vector<std::string> propositions = {},
                                               const DfaBuildOptions& options = {});

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_MISSION_H_
