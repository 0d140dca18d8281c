// libFuzzer entry point; SGPLAN_FUZZ_TARGET selects the input kind: 0 infix, 1 Spot prefix, 2 word list, 3 HOA.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "tests/ltl/fuzz/fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::string_view input(reinterpret_cast<const char*>(data), size);
  std::string violation;
#if SGPLAN_FUZZ_TARGET == 3
  violation = sgplan::ltl::fuzz::CheckHoaInput(input);
#else
  constexpr sgplan::ltl::Syntax kSyntax[] = {sgplan::ltl::Syntax::kInfix, sgplan::ltl::Syntax::kSpotPrefix,
                                             sgplan::ltl::Syntax::kWordPrefix};
  violation = sgplan::ltl::fuzz::CheckFormulaInput(kSyntax[SGPLAN_FUZZ_TARGET], input);
#endif
  if (!violation.empty()) {
    std::fprintf(stderr, "property violated: %s\n", violation.c_str());
    std::abort();
  }
  return 0;
}
