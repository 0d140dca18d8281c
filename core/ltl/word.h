// Finite words as text: letters separated (or terminated) by `;`, the true propositions of a letter separated by
// `,` — e.g. "p1;p1,p2;" is the two-letter word {p1} {p1,p2}; ";" is one letter with nothing true.
#ifndef SGPLAN_CORE_LTL_WORD_H_
#define SGPLAN_CORE_LTL_WORD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace sgplan::ltl {

// Errors name the letter and the unknown proposition (listing the known ones).
absl::StatusOr<std::vector<uint64_t>> ParseWord(absl::string_view text, const std::vector<std::string>& propositions);
std::string FormatWord(absl::Span<const uint64_t> word, const std::vector<std::string>& propositions);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_WORD_H_
