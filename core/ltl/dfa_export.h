// Human- and tool-readable renderings of a Dfa: Graphviz dot and JSON (states, acceptance, sinks and transitions
// with their labels as cube covers).
#ifndef SGPLAN_CORE_LTL_DFA_EXPORT_H_
#define SGPLAN_CORE_LTL_DFA_EXPORT_H_

#include <string>
#include <vector>

#include "core/ltl/dfa.h"

namespace sgplan::ltl {

// The letters of `from` leading to `to`, as a boolean expression over proposition names (`a & !b | c`), "true"
// when all letters do and "false" when none.
std::string TransitionLabel(const Dfa& dfa, uint32_t from, uint32_t to, bool use_indices);

// Distinct successors of a state, in increasing order.
std::vector<uint32_t> Successors(const Dfa& dfa, uint32_t state);

std::string ToDot(const Dfa& dfa);
std::string ToJson(const Dfa& dfa);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_DFA_EXPORT_H_
