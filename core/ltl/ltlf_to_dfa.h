// The LTLf (finite-trace LTL, strong next) to DFA translation: formula progression over canonical
// obligation sets (a monotone DNF of next-position obligations), then minimisation. On a finite word, `X f` is
// false at the last position and `G f` holds there iff f does.
#ifndef SGPLAN_CORE_LTL_LTLF_TO_DFA_H_
#define SGPLAN_CORE_LTL_LTLF_TO_DFA_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/ltl/dfa.h"
#include "core/ltl/formula.h"

namespace sgplan::ltl {

// 256 MiB of transitions: beyond it a mission's automaton is refused as too large to build.
inline constexpr size_t kDefaultMaxDfaTableEntries = size_t{1} << 26;
// A single state is a DNF over obligations; one step of progression may multiply its clauses. Past this many
// (a formula like (X a1 | X b1) & ... & (X an | X bn) doubles them per conjunct) the construction is refused.
// Canonicalising n clauses compares them pairwise, so the cap also bounds that work.
inline constexpr size_t kMaxStateClauses = size_t{1} << 12;

struct DfaBuildOptions {
  bool minimize = true;
  // By default an unsatisfiable formula (no accepted word over the alphabet) is an error.
  bool allow_unsatisfiable = false;
  // Limits checked while states are created, before their rows are allocated (0 = none): states explored
  // (before minimisation) and transition-table entries (states x letters).
  uint32_t max_states = 0;
  size_t max_table_entries = kDefaultMaxDfaTableEntries;
  // Cancellation and deadline (may be null), polled through exploration and minimisation.
  const common::Interrupt* stop = nullptr;
};

// Every atom of f must be one of `propositions` (ordered; bit i = propositions[i]). A full alphabet needs
// |propositions| <= kMaxFullAlphabetPropositions; a listed one builds only over the listed masks, so its cost is
// in the number of distinct labels, not 2^|AP|. Over a limit: ResourceExhaustedError; stopped: the Interrupt's
// CancelledError / DeadlineExceededError.
absl::StatusOr<Dfa> BuildDfa(FormulaStore& store, FormulaId f, std::vector<std::string> propositions,
                             DfaAlphabet alphabet = DfaAlphabet::Full(), DfaBuildOptions options = {});

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_LTLF_TO_DFA_H_
