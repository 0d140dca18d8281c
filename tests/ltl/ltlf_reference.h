// Test support: an independent LTLf evaluator (truth of every subformula at every position, computed bottom-up
// from the textbook finite-trace definitions, with no progression and no NNF), and a random formula generator.
#ifndef SGPLAN_TESTS_LTL_LTLF_REFERENCE_H_
#define SGPLAN_TESTS_LTL_LTLF_REFERENCE_H_

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/ltl/formula.h"

namespace sgplan::ltl::testing {

// Whether the non-empty word (masks over `propositions`) satisfies f at position 0.
bool EvaluateLtlf(const FormulaStore& store, FormulaId f, const std::vector<std::string>& propositions,
                  const std::vector<uint64_t>& word);

// A random formula with at most `max_size` operator and atom occurrences over `atoms`, using every operator.
FormulaId RandomFormula(FormulaStore& store, const std::vector<std::string>& atoms, int max_size, std::mt19937& rng);

}  // namespace sgplan::ltl::testing

#endif  // SGPLAN_TESTS_LTL_LTLF_REFERENCE_H_
