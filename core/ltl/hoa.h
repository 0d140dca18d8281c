// HOA v1 (Hanoi Omega-Automata format) import and export of mission automata, read and written as finite-word
// automata: a word is accepted when its run ends in an accepting state. Import takes Spot's deterministic output
// (explicit labels, state-based acceptance marks, e.g. the paper's automaton.aut); a missing transition goes to an
// explicit rejecting sink. Export writes the full 2^AP alphabet with state-based acceptance.
#ifndef SGPLAN_CORE_LTL_HOA_H_
#define SGPLAN_CORE_LTL_HOA_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/ltl/dfa.h"

namespace sgplan::ltl {

// `source` names the input (e.g. a file path) in errors, which also give the line. The propositions are the
// `AP:` names in order; states accepting when they carry any acceptance mark. Non-deterministic input, more than
// kMaxFullAlphabetPropositions APs, transition-based marks or implicit labels are errors, and so are labels whose
// expansion would cost more than about a second (too many operators in one label or over all edges), found before
// they are expanded. `stop` (may be null) is polled while the labels are expanded: its CancelledError /
// DeadlineExceededError once it fires.
absl::StatusOr<Dfa> ParseHoa(absl::string_view text, absl::string_view source, const common::Interrupt* stop = nullptr);

// `properties: deterministic complete`, `Acceptance: 1 Inf(0)`, state-based `{0}` marks; labels are compact
// cube covers over the AP indices. Errors for more than kMaxFullAlphabetPropositions propositions; `stop` (may be
// null) is checked before each state.
absl::StatusOr<std::string> WriteHoa(const Dfa& dfa, absl::string_view name, const common::Interrupt* stop = nullptr);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_HOA_H_
