// `sgplan ltl check|dfa|accepts`: mission formulas offline — syntax and classification, the minimal DFA as
// HOA / dot / JSON, and whether a finite word is accepted. Needs no server.
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "cli/cli_command.h"
#include "core/ltl/atom_binding.h"
#include "core/ltl/classify.h"
#include "core/ltl/dfa_export.h"
#include "core/ltl/hoa.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/mission.h"
#include "core/ltl/remaining_mission.h"
#include "core/ltl/syntax.h"
#include "core/ltl/word.h"

namespace sgplan::cli {
namespace {

struct LtlArgs {
  ltl::Syntax syntax = ltl::Syntax::kInfix;
  std::string format = "hoa";
  std::string ap_dict;
  std::optional<std::string> word;
  std::string formula;
};

// Parses [--syntax S] [--format F] [--ap-dict PATH] [--word W] FORMULA (options in any position).
std::optional<LtlArgs> ParseArgs(const char* command, const std::vector<std::string>& args, bool allow_format,
                                 bool allow_word) {
  LtlArgs out;
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* name) -> std::optional<std::string> {
      if (a == name) {
        if (i + 1 >= args.size()) {
          std::fprintf(stderr, "sgplan %s: %s needs a value\n", command, name);
          return std::nullopt;
        }
        return args[++i];
      }
      const std::string prefix = std::string(name) + "=";
      if (a.rfind(prefix, 0) == 0) return a.substr(prefix.size());
      return std::nullopt;
    };
    if (a.rfind("--syntax", 0) == 0) {
      auto v = value("--syntax");
      if (!v) return std::nullopt;
      auto syntax = ltl::ParseSyntaxName(*v);
      if (!syntax.ok()) {
        std::fprintf(stderr, "sgplan %s: %s\n", command, std::string(syntax.status().message()).c_str());
        return std::nullopt;
      }
      out.syntax = *syntax;
    } else if (allow_format && a.rfind("--format", 0) == 0) {
      auto v = value("--format");
      if (!v) return std::nullopt;
      if (*v != "hoa" && *v != "dot" && *v != "json") {
        std::fprintf(stderr, "sgplan %s: unknown format '%s'; expected hoa, dot or json\n", command, v->c_str());
        return std::nullopt;
      }
      out.format = *v;
    } else if (a.rfind("--ap-dict", 0) == 0) {
      auto v = value("--ap-dict");
      if (!v) return std::nullopt;
      out.ap_dict = *v;
    } else if (allow_word && a.rfind("--word", 0) == 0) {
      auto v = value("--word");
      if (!v) return std::nullopt;
      out.word = *v;
    } else if (a.rfind("--", 0) == 0 && a.size() > 2) {
      std::fprintf(stderr, "sgplan %s: unknown option '%s'\n", command, a.c_str());
      return std::nullopt;
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 1) {
    std::fprintf(stderr, "sgplan %s: expected exactly one FORMULA argument (quote it), got %zu\n", command,
                 positional.size());
    return std::nullopt;
  }
  if (allow_word && !out.word) {
    std::fprintf(stderr, "sgplan %s: --word is required (e.g. --word 'p1;p1,p2;')\n", command);
    return std::nullopt;
  }
  out.formula = positional[0];
  return out;
}

// Parses the formula and applies --ap-dict; prints the error and returns nullopt on failure.
std::optional<ltl::FormulaId> LoadFormula(const char* command, const LtlArgs& args, ltl::FormulaStore& store) {
  auto fail = [command](const absl::Status& status) {
    std::fprintf(stderr, "sgplan %s: %s\n", command, std::string(status.message()).c_str());
    return std::nullopt;
  };
  ltl::AtomAliases aliases;
  if (!args.ap_dict.empty()) {
    std::ifstream in(args.ap_dict);
    if (!in) return fail(absl::NotFoundError(absl::StrCat("cannot read ", args.ap_dict)));
    std::stringstream text;
    text << in.rdbuf();
    absl::StatusOr<ltl::AtomAliases> parsed = ltl::ParseApDict(text.str(), args.ap_dict);
    if (!parsed.ok()) return fail(parsed.status());
    aliases = *std::move(parsed);
  }
  absl::StatusOr<ltl::FormulaId> formula = ltl::ParseMission(store, args.syntax, args.formula, aliases);
  if (!formula.ok()) return fail(formula.status());
  return *formula;
}

int RunCheck(const GlobalOptions&, const std::vector<std::string>& raw) {
  auto args = ParseArgs("ltl check", raw, false, false);
  if (!args) return kExitUsage;
  ltl::FormulaStore store;
  auto f = LoadFormula("ltl check", *args, store);
  if (!f) return kExitFailure;
  const std::vector<std::string> atoms = store.Atoms(*f);
  std::printf("syntax: ok (%s)\n", std::string(ltl::SyntaxName(args->syntax)).c_str());
  std::printf("formula: %s\n", ltl::ToInfix(store, *f).c_str());
  std::printf("nnf: %s\n", ltl::ToInfix(store, ltl::ToNnf(store, *f)).c_str());
  std::printf("co-safe: %s\n", ltl::IsSyntacticallyCoSafe(store, *f) ? "yes" : "no");
  std::printf("atoms: %zu [%s]\n", atoms.size(), absl::StrJoin(atoms, ", ").c_str());
  auto sat = ltl::IsSatisfiable(store, *f);
  if (!sat.ok()) {
    std::printf("satisfiable: unknown (%s)\n", std::string(sat.status().message()).c_str());
    return kExitOk;
  }
  std::printf("satisfiable: %s\n", *sat ? "yes" : "no");
  if (!*sat) return kExitFailure;
  auto dfa = ltl::BuildDfa(store, *f, atoms);
  if (dfa.ok()) {
    std::printf("dfa states: %u\n", dfa->num_states());
    std::vector<uint64_t> letters;
    for (uint64_t m = 0; m < (uint64_t{1} << atoms.size()); ++m) letters.push_back(m);
    auto remaining = ltl::ComputeRemainingMissions(*dfa, letters);
    if (remaining.ok()) std::printf("shortest plan: %s\n", (*remaining)[dfa->initial_state()].text.c_str());
  }
  return kExitOk;
}

int RunDfa(const GlobalOptions&, const std::vector<std::string>& raw) {
  auto args = ParseArgs("ltl dfa", raw, true, false);
  if (!args) return kExitUsage;
  ltl::FormulaStore store;
  auto f = LoadFormula("ltl dfa", *args, store);
  if (!f) return kExitFailure;
  // An automaton tool prints the automaton of the empty language for an unsatisfiable formula; only the note on
  // stderr says so (`ltl check` and CompileMission refuse such a mission).
  ltl::DfaBuildOptions options;
  options.allow_unsatisfiable = true;
  auto dfa = ltl::BuildDfa(store, *f, store.Atoms(*f), ltl::DfaAlphabet::Full(), options);
  if (!dfa.ok()) {
    std::fprintf(stderr, "sgplan ltl dfa: %s\n", std::string(dfa.status().message()).c_str());
    return kExitFailure;
  }
  if (dfa->is_sink(dfa->initial_state())) {
    std::fprintf(stderr, "sgplan ltl dfa: note: %s is unsatisfiable on finite traces; the automaton accepts no word\n",
                 ltl::ToInfix(store, *f).c_str());
  }
  if (args->format == "dot") {
    std::fputs(ltl::ToDot(*dfa).c_str(), stdout);
  } else if (args->format == "json") {
    std::fputs(ltl::ToJson(*dfa).c_str(), stdout);
  } else {
    auto hoa = ltl::WriteHoa(*dfa, ltl::ToInfix(store, *f));
    if (!hoa.ok()) {
      std::fprintf(stderr, "sgplan ltl dfa: %s\n", std::string(hoa.status().message()).c_str());
      return kExitFailure;
    }
    std::fputs(hoa->c_str(), stdout);
  }
  return kExitOk;
}

int RunAccepts(const GlobalOptions&, const std::vector<std::string>& raw) {
  auto args = ParseArgs("ltl accepts", raw, false, true);
  if (!args) return kExitUsage;
  ltl::FormulaStore store;
  auto f = LoadFormula("ltl accepts", *args, store);
  if (!f) return kExitFailure;
  const std::vector<std::string> atoms = store.Atoms(*f);
  auto word = ltl::ParseWord(*args->word, atoms);
  if (!word.ok()) {
    std::fprintf(stderr, "sgplan ltl accepts: %s\n", std::string(word.status().message()).c_str());
    return kExitUsage;
  }
  if (word->empty()) {
    std::fprintf(stderr, "sgplan ltl accepts: the word is empty; a path has at least one letter\n");
    return kExitUsage;
  }
  ltl::DfaBuildOptions options;
  options.allow_unsatisfiable = true;
  auto dfa = ltl::BuildDfa(store, *f, atoms, ltl::DfaAlphabet::Full(), options);
  if (!dfa.ok()) {
    std::fprintf(stderr, "sgplan ltl accepts: %s\n", std::string(dfa.status().message()).c_str());
    return kExitFailure;
  }
  const bool accepted = dfa->Accepts(*word);
  std::printf("%s\n", accepted ? "accepted" : "rejected");
  return accepted ? kExitOk : kExitFailure;
}

}  // namespace

std::vector<CliCommand> LtlCommands() {
  return {
      {{"ltl", "check"},
       "[--syntax S] [--ap-dict F] FORMULA",
       "parse a mission; report co-safety, satisfiability, atoms",
       RunCheck},
      {{"ltl", "dfa"}, "[--syntax S] [--format hoa|dot|json] FORMULA", "print the minimal LTLf automaton", RunDfa},
      {{"ltl", "accepts"},
       "[--syntax S] FORMULA --word 'p1;p1,p2;'",
       "exit 0 if the finite word satisfies the formula",
       RunAccepts},
  };
}

}  // namespace sgplan::cli
