// Parsers for the two prefix syntaxes: Spot's token stream and the paper's word lists. Both evaluate the token
// list right to left on an operand stack (no recursion), so errors can say which operator lacks operands or which
// token starts a leftover one.
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/status_macros.h"
#include "core/ltl/syntax.h"
#include "core/ltl/syntax_tokens.h"

namespace sgplan::ltl {
namespace {

using internal::QuoteForMessage;

struct PrefixToken {
  std::string text;
  bool quoted = false;
};

// What one token means: an operator (with arity), a constant or an atom.
struct Meaning {
  enum Kind { kOperator, kConstant, kAtom } kind = kAtom;
  Op op = Op::kTrue;
};

struct Dialect {
  absl::string_view name;  // "Spot prefix formula" / "word-list formula"
  // Returns the meaning or an error message (without position) for tokens that are neither.
  absl::StatusOr<Meaning> (*classify)(const PrefixToken& token);
};

int Arity(Op op) { return IsBinary(op) ? 2 : 1; }

absl::StatusOr<Meaning> ClassifySpot(const PrefixToken& token) {
  if (token.quoted) return Meaning{Meaning::kAtom, Op::kAtom};
  static constexpr struct {
    absl::string_view text;
    Meaning meaning;
  } kTable[] = {
      {"!", {Meaning::kOperator, Op::kNot}},           {"X", {Meaning::kOperator, Op::kNext}},
      {"F", {Meaning::kOperator, Op::kFinally}},       {"G", {Meaning::kOperator, Op::kGlobally}},
      {"&", {Meaning::kOperator, Op::kAnd}},           {"|", {Meaning::kOperator, Op::kOr}},
      {"i", {Meaning::kOperator, Op::kImplies}},       {"e", {Meaning::kOperator, Op::kEquiv}},
      {"^", {Meaning::kOperator, Op::kXor}},           {"U", {Meaning::kOperator, Op::kUntil}},
      {"R", {Meaning::kOperator, Op::kRelease}},       {"W", {Meaning::kOperator, Op::kWeakUntil}},
      {"M", {Meaning::kOperator, Op::kStrongRelease}}, {"V", {Meaning::kOperator, Op::kRelease}},
      {"N", {Meaning::kOperator, Op::kWeakNext}},      {"t", {Meaning::kConstant, Op::kTrue}},
      {"f", {Meaning::kConstant, Op::kFalse}},         {"true", {Meaning::kConstant, Op::kTrue}},
      {"false", {Meaning::kConstant, Op::kFalse}},
  };
  for (const auto& entry : kTable) {
    if (token.text == entry.text) return entry.meaning;
  }
  if (internal::IsBareAtom(token.text)) return Meaning{Meaning::kAtom, Op::kAtom};
  return absl::InvalidArgumentError(
      "is neither an operator (! X F G N & | i e ^ U R V W M, constants t f) nor an atom such as p1, enter(room_2) or "
      "\"quoted\"");
}

struct WordOperator {
  absl::string_view word;
  Meaning meaning;
};

constexpr WordOperator kWordOperators[] = {
    {"NEGATION", {Meaning::kOperator, Op::kNot}},
    {"NOT", {Meaning::kOperator, Op::kNot}},
    {"AND", {Meaning::kOperator, Op::kAnd}},
    {"OR", {Meaning::kOperator, Op::kOr}},
    {"IMPLY", {Meaning::kOperator, Op::kImplies}},
    {"IMPLIES", {Meaning::kOperator, Op::kImplies}},
    {"EQUAL", {Meaning::kOperator, Op::kEquiv}},
    {"EQUIV", {Meaning::kOperator, Op::kEquiv}},
    {"XOR", {Meaning::kOperator, Op::kXor}},
    {"UNTIL", {Meaning::kOperator, Op::kUntil}},
    {"RELEASE", {Meaning::kOperator, Op::kRelease}},
    {"WEAK_UNTIL", {Meaning::kOperator, Op::kWeakUntil}},
    {"STRONG_RELEASE", {Meaning::kOperator, Op::kStrongRelease}},
    {"ALWAYS", {Meaning::kOperator, Op::kGlobally}},
    {"GLOBALLY", {Meaning::kOperator, Op::kGlobally}},
    {"EVENTUALLY", {Meaning::kOperator, Op::kFinally}},
    {"FINALLY", {Meaning::kOperator, Op::kFinally}},
    {"NEXT", {Meaning::kOperator, Op::kNext}},
    {"WEAK_NEXT", {Meaning::kOperator, Op::kWeakNext}},
    {"TRUE", {Meaning::kConstant, Op::kTrue}},
    {"FALSE", {Meaning::kConstant, Op::kFalse}},
};

absl::StatusOr<Meaning> ClassifyWord(const PrefixToken& token) {
  const std::string upper = absl::AsciiStrToUpper(token.text);
  for (const WordOperator& entry : kWordOperators) {
    if (upper == entry.word) return entry.meaning;
  }
  // An all-capitals word is meant as an operator; anything else must look like an atom.
  bool capitals = token.text.size() >= 2;
  for (char c : token.text) capitals = capitals && (absl::ascii_isupper(c) || c == '_');
  if (capitals || (!token.quoted && !internal::IsBareAtom(token.text)) || token.text.empty()) {
    absl::string_view best;
    size_t best_distance = 4;
    for (const WordOperator& entry : kWordOperators) {
      const size_t d = internal::EditDistance(upper, entry.word);
      if (d < best_distance) best_distance = d, best = entry.word;
    }
    std::string message = capitals ? "is not a known operator" : "is neither an operator nor an atom";
    if (!best.empty()) absl::StrAppend(&message, " (did you mean ", best, "?)");
    absl::StrAppend(
        &message,
        "; operators are NEGATION AND OR IMPLY EQUAL UNTIL ALWAYS EVENTUALLY NEXT (also RELEASE "
        "WEAK_UNTIL STRONG_RELEASE WEAK_NEXT XOR TRUE FALSE), atoms look like enter(room_2) or reach(object_5)");
    return absl::InvalidArgumentError(message);
  }
  return Meaning{Meaning::kAtom, Op::kAtom};
}

std::string Describe(const std::vector<PrefixToken>& tokens, size_t index) {
  return absl::StrCat("token ", index + 1, " of ", tokens.size(), " (", QuoteForMessage(tokens[index].text), ")");
}

absl::StatusOr<FormulaId> EvaluatePrefix(const std::vector<PrefixToken>& tokens, const Dialect& dialect,
                                         FormulaStore& store) {
  if (tokens.empty()) return absl::InvalidArgumentError(absl::StrCat(dialect.name, " is empty; expected a formula"));
  struct Operand {
    FormulaId formula;
    size_t first_token;
  };
  std::vector<Operand> stack;
  for (size_t k = tokens.size(); k-- > 0;) {
    auto meaning = dialect.classify(tokens[k]);
    if (!meaning.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(dialect.name, ", ", Describe(tokens, k), ": ", meaning.status().message()));
    }
    switch (meaning->kind) {
      case Meaning::kAtom:
        if (internal::HasUnprintableAtomCharacter(tokens[k].text)) {
          return absl::InvalidArgumentError(
              absl::StrCat(dialect.name, ", ", Describe(tokens, k),
                           ": an atom may contain only printable ASCII characters other than \""));
        }
        if (const absl::string_view op = internal::WordOperatorSpelledBy(tokens[k].text); !op.empty()) {
          return absl::InvalidArgumentError(absl::StrCat(dialect.name, ", ", Describe(tokens, k),
                                                         ": an atom may not be spelled like the operator ", op,
                                                         " in any letter case; name it like p1 or enter(room_2)"));
        }
        stack.push_back({store.Atom(tokens[k].text), k});
        break;
      case Meaning::kConstant:
        stack.push_back({meaning->op == Op::kTrue ? store.True() : store.False(), k});
        break;
      case Meaning::kOperator: {
        const int arity = Arity(meaning->op);
        if (static_cast<int>(stack.size()) < arity) {
          return absl::InvalidArgumentError(
              absl::StrCat(dialect.name, ", ", Describe(tokens, k), ": the operator takes ", arity,
                           arity == 1 ? " operand" : " operands", " but only ", stack.size(),
                           " complete operand(s) follow it; expected ", arity - stack.size(),
                           " more operand(s) (an atom or a complete sub-formula) after it, in prefix order"));
        }
        const Operand lhs = stack.back();
        stack.pop_back();
        FormulaId f;
        if (arity == 1) {
          f = store.Unary(meaning->op, lhs.formula);
        } else {
          const Operand rhs = stack.back();
          stack.pop_back();
          f = store.Binary(meaning->op, lhs.formula, rhs.formula);
        }
        if (store.nesting(f) > internal::kMaxFormulaDepth || store.depth(f) > internal::kMaxFormulaTreeDepth) {
          return internal::CheckFormulaDepth(store, f, absl::StrCat(dialect.name, ", ", Describe(tokens, k)));
        }
        stack.push_back({f, k});
        break;
      }
    }
  }
  if (stack.size() > 1) {
    // stack.back() is the formula starting at token 1; the next one down is the first leftover.
    const size_t extra = stack[stack.size() - 2].first_token;
    return absl::InvalidArgumentError(absl::StrCat(
        dialect.name, ": ", stack.size() - 1, " leftover operand(s): tokens 1..", extra, " already form a complete",
        " formula, and ", Describe(tokens, extra), " starts an operand no operator takes; expected the formula to",
        " end after token ", extra, ", or one more binary operator (such as AND / &) before token 1"));
  }
  return stack.back().formula;
}

// Splits a Spot prefix stream: blank-separated, "double quoted" atoms may contain blanks.
absl::StatusOr<std::vector<PrefixToken>> TokenizeSpot(absl::string_view text) {
  std::vector<PrefixToken> tokens;
  size_t i = 0;
  while (i < text.size()) {
    if (absl::ascii_isspace(text[i])) {
      ++i;
      continue;
    }
    if (text[i] == '"') {
      const size_t close = text.find('"', i + 1);
      if (close == absl::string_view::npos) {
        return absl::InvalidArgumentError(
            absl::StrCat("Spot prefix formula, character ", i + 1, ": unterminated quoted atom (missing closing \")"));
      }
      tokens.push_back({std::string(text.substr(i + 1, close - i - 1)), true});
      i = close + 1;
      continue;
    }
    size_t j = i;
    while (j < text.size() && !absl::ascii_isspace(text[j])) ++j;
    tokens.push_back({std::string(text.substr(i, j - i)), false});
    i = j;
  }
  return tokens;
}

// Splits a word list: optional surrounding [ ], items separated by commas and/or blanks, each 'quoted',
// "quoted" or bare.
absl::StatusOr<std::vector<PrefixToken>> TokenizeWords(absl::string_view text) {
  auto error = [](size_t offset, absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat("word-list formula, character ", offset + 1, ": ", what));
  };
  size_t begin = 0, end = text.size();
  while (begin < end && absl::ascii_isspace(text[begin])) ++begin;
  while (end > begin && absl::ascii_isspace(text[end - 1])) --end;
  const bool open = begin < end && text[begin] == '[';
  const bool close = end > begin && text[end - 1] == ']' && (end - 1 > begin || !open);
  if (open != close) {
    return error(open ? end : begin, open ? "unbalanced bracket: the list opens with '[' but does not end with ']'"
                                          : "unbalanced bracket: the list ends with ']' but does not open with '['");
  }
  if (open) ++begin, --end;
  std::vector<PrefixToken> tokens;
  size_t i = begin;
  bool need_separator = false;
  while (i < end) {
    const char c = text[i];
    if (absl::ascii_isspace(c) || c == ',') {
      need_separator = false;
      ++i;
      continue;
    }
    if (need_separator) return error(i, "expected ',' between list items");
    if (c == '[' || c == ']') return error(i, "unbalanced bracket: nested or stray '[' / ']' inside the list");
    if (c == '\'' || c == '"') {
      const size_t closing = text.find(c, i + 1);
      if (closing == absl::string_view::npos || closing >= end) {
        return error(i, absl::StrCat("unterminated quoted item (missing closing ", std::string(1, c), ")"));
      }
      tokens.push_back({std::string(text.substr(i + 1, closing - i - 1)), true});
      i = closing + 1;
      need_separator = true;
      continue;
    }
    size_t j = i;
    int depth = 0;
    while (j < end && (depth > 0 || (!absl::ascii_isspace(text[j]) && text[j] != ','))) {
      if (text[j] == '(') ++depth;
      if (text[j] == ')' && --depth < 0) return error(j, "unbalanced ')' in a list item");
      if (text[j] == '[' || text[j] == ']' || text[j] == '\'' || text[j] == '"') break;
      ++j;
    }
    if (depth > 0) return error(i, "unbalanced '(' in a list item");
    tokens.push_back({std::string(text.substr(i, j - i)), false});
    i = j;
    need_separator = true;
  }
  return tokens;
}

}  // namespace

absl::StatusOr<FormulaId> ParseSpotPrefix(absl::string_view text, FormulaStore& store) {
  SGPLAN_ASSIGN_OR_RETURN(auto tokens, TokenizeSpot(text));
  const Dialect kSpot{"Spot prefix formula", ClassifySpot};
  return EvaluatePrefix(tokens, kSpot, store);
}

absl::StatusOr<FormulaId> ParseWordPrefix(absl::string_view text, FormulaStore& store) {
  SGPLAN_ASSIGN_OR_RETURN(auto tokens, TokenizeWords(text));
  const Dialect kWords{"word-list formula", ClassifyWord};
  return EvaluatePrefix(tokens, kWords, store);
}

}  // namespace sgplan::ltl
