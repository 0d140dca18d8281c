// Properties checked on fuzz inputs.
#include "tests/ltl/fuzz/fuzz_checks.h"

#include "absl/strings/str_cat.h"
#include "core/ltl/classify.h"
#include "core/ltl/dfa_equivalence.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"

namespace sgplan::ltl::fuzz {

std::string CheckFormulaInput(Syntax syntax, absl::string_view input) {
  FormulaStore store;
  auto f = ParseFormula(syntax, input, store);
  if (!f.ok()) return f.status().message().empty() ? "error without a message" : "";
  for (Syntax out : {Syntax::kInfix, Syntax::kSpotPrefix, Syntax::kWordPrefix}) {
    const std::string printed = Print(out, store, *f);
    auto back = ParseFormula(out, printed, store);
    // Word lists cannot carry atoms spelled like operator words; every other output must round-trip.
    if (out == Syntax::kWordPrefix && !back.ok()) continue;
    if (!back.ok())
      return absl::StrCat(SyntaxName(out), " output does not parse: ", printed, ": ", back.status().message());
    if (*back != *f) return absl::StrCat(SyntaxName(out), " output parses to another formula: ", printed);
  }
  // Translation is exponential in the worst case: only small formulas.
  const std::vector<std::string> atoms = store.Atoms(*f);
  if (atoms.size() <= 4 && store.TreeSize(*f) <= 24) {
    DfaBuildOptions options;
    options.allow_unsatisfiable = true;
    auto dfa = BuildDfa(store, *f, atoms, DfaAlphabet::Full(), options);
    if (!dfa.ok()) return absl::StrCat("translation failed: ", dfa.status().message());
    ToNnf(store, *f);
  }
  return "";
}

std::string CheckHoaInput(absl::string_view input) {
  auto dfa = ParseHoa(input, "fuzz");
  if (!dfa.ok()) return "";
  if (dfa->propositions().size() > 10 || dfa->num_states() > 2000) return "";  // keep each run fast
  auto text = WriteHoa(*dfa, "fuzz");
  if (!text.ok()) return absl::StrCat("export failed: ", text.status().message());
  auto back = ParseHoa(*text, "exported");
  if (!back.ok()) return absl::StrCat("exported HOA does not import: ", back.status().message(), "\n", *text);
  auto difference = FindDistinguishingWord(*dfa, *back);
  if (!difference.ok()) return absl::StrCat("comparison failed: ", difference.status().message());
  if (difference->has_value()) return "exported HOA accepts a different language";
  return "";
}

}  // namespace sgplan::ltl::fuzz
