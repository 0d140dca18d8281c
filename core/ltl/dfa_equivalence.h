// Language equivalence of two Dfas by an exhaustive product-automaton search: either a shortest non-empty word on
// which they disagree, or proof (the whole reachable product explored) that they accept the same words.
#ifndef SGPLAN_CORE_LTL_DFA_EQUIVALENCE_H_
#define SGPLAN_CORE_LTL_DFA_EQUIVALENCE_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/ltl/dfa.h"

namespace sgplan::ltl {

// Masks in the words are over `a`'s propositions; `b`'s propositions are matched to them by name (b may lack
// some of a's; such propositions are irrelevant to b). The letters compared are `letters` (masks over a's
// propositions); empty `letters` means every mask over a's propositions (at most kMaxFullAlphabetPropositions).
// Returns nullopt when equivalent, else a shortest distinguishing non-empty word.
absl::StatusOr<std::optional<std::vector<uint64_t>>> FindDistinguishingWord(const Dfa& a, const Dfa& b,
                                                                            absl::Span<const uint64_t> letters = {});

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_DFA_EQUIVALENCE_H_
