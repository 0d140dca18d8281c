#include "tests/llm/word_prefix_checker.h"

#include <regex>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace sgplan::llm::testing {
namespace {

struct Operator {
  const char* spot;
  int arity;
  bool temporal;
};

const absl::flat_hash_map<std::string, Operator>& Operators() {
  static const auto* ops = new absl::flat_hash_map<std::string, Operator>{
      {"NEGATION", {"!", 1, false}}, {"AND", {"&", 2, false}},   {"OR", {"|", 2, false}},
      {"IMPLY", {"i", 2, false}},    {"EQUAL", {"e", 2, false}}, {"EVENTUALLY", {"F", 1, true}},
      {"ALWAYS", {"G", 1, true}},    {"NEXT", {"X", 1, true}},   {"UNTIL", {"U", 2, true}}};
  return *ops;
}

struct Parser {
  std::vector<std::string> words;
  size_t pos = 0;
  std::vector<std::string> out;
  std::vector<std::string> propositions;
  bool co_safe = true;

  // polarity: +1 positive, -1 under an odd number of negations, 0 both (inside EQUAL / IMPLY's left side of
  // an EQUAL) — a G in positive position, or F/U in negative position, is not co-safe.
  absl::Status Parse(int polarity) {
    static const std::regex kProposition(R"((enter\((room|floor)_\d+\)|reach\(object_\d+\)))");
    if (pos >= words.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat("syntax error at token ", pos + 1, ": an operand is missing (the formula ends too early)"));
    }
    const std::string word = words[pos++];
    auto op = Operators().find(word);
    if (op == Operators().end()) {
      if (!std::regex_match(word, kProposition)) {
        return absl::InvalidArgumentError(absl::StrCat("syntax error at token ", pos, " '", word,
                                                       "': not an operator or an enter(room_<id>)/"
                                                       "reach(object_<id>)/enter(floor_<id>) proposition"));
      }
      out.push_back(word);
      if (std::find(propositions.begin(), propositions.end(), word) == propositions.end()) {
        propositions.push_back(word);
      }
      return absl::OkStatus();
    }
    out.push_back(op->second.spot);
    if ((word == "ALWAYS" && polarity >= 0) || ((word == "EVENTUALLY" || word == "UNTIL") && polarity <= 0)) {
      co_safe = false;
    }
    if (word == "NEGATION") return Parse(-polarity);
    if (word == "IMPLY") {
      if (absl::Status s = Parse(-polarity); !s.ok()) return s;
      return Parse(polarity);
    }
    if (word == "EQUAL") {
      if (absl::Status s = Parse(0); !s.ok()) return s;
      return Parse(0);
    }
    for (int i = 0; i < op->second.arity; ++i) {
      if (absl::Status s = Parse(polarity); !s.ok()) return s;
    }
    return absl::OkStatus();
  }
};

}  // namespace

absl::StatusOr<CheckedFormula> WordPrefixChecker::Check(absl::string_view candidate) const {
  absl::string_view text = absl::StripAsciiWhitespace(candidate);
  if (!absl::ConsumePrefix(&text, "[") || !absl::ConsumeSuffix(&text, "]")) {
    return absl::InvalidArgumentError("syntax error: expected a list of words like ['AND', 'a', 'b']");
  }
  Parser parser;
  for (absl::string_view word : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    word = absl::StripAsciiWhitespace(word);
    if (word.size() >= 2 && (word.front() == '\'' || word.front() == '"') && word.back() == word.front()) {
      word = word.substr(1, word.size() - 2);
    }
    parser.words.push_back(std::string(word));
  }
  if (parser.words.empty()) return absl::InvalidArgumentError("syntax error: the formula is empty");
  if (absl::Status s = parser.Parse(1); !s.ok()) return s;
  if (parser.pos != parser.words.size()) {
    return absl::InvalidArgumentError(absl::StrCat("syntax error at token ", parser.pos + 1, " '",
                                                   parser.words[parser.pos], "': left over after a complete formula"));
  }
  return CheckedFormula{absl::StrJoin(parser.out, " "), parser.propositions, parser.co_safe};
}

std::string RenameToNumberedPropositions(const CheckedFormula& formula) {
  absl::flat_hash_map<std::string, std::string> names;
  for (size_t i = 0; i < formula.propositions.size(); ++i) names[formula.propositions[i]] = absl::StrCat("p", i + 1);
  std::vector<std::string> tokens = absl::StrSplit(formula.formula, ' ');
  for (std::string& t : tokens) {
    if (auto it = names.find(t); it != names.end()) t = it->second;
  }
  return absl::StrJoin(tokens, " ");
}

}  // namespace sgplan::llm::testing
