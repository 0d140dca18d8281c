// Test support: the properties the fuzz targets check on each input (parsers never crash; what parses prints and
// re-parses to the same formula; small formulas translate; HOA that imports exports and re-imports equivalent).
// Shared by the libFuzzer entry points and by the regression test that replays saved inputs in normal builds.
#ifndef SGPLAN_TESTS_LTL_FUZZ_FUZZ_CHECKS_H_
#define SGPLAN_TESTS_LTL_FUZZ_FUZZ_CHECKS_H_

#include <string>

#include "absl/strings/string_view.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl::fuzz {

// Returns an empty string when every property holds, else a description of the violation.
std::string CheckFormulaInput(Syntax syntax, absl::string_view input);
std::string CheckHoaInput(absl::string_view input);

}  // namespace sgplan::ltl::fuzz

#endif  // SGPLAN_TESTS_LTL_FUZZ_FUZZ_CHECKS_H_
