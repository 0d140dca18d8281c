// Lexical rules shared by the LTL parsers and printers.
#include "core/ltl/syntax_tokens.h"

#include <algorithm>
#include <cctype>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace sgplan::ltl::internal {
namespace {

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }
bool IsArgChar(char c) { return IsIdentChar(c) || c == ',' || c == ' ' || c == '-'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Length of the `(args)` group at the start of text, 0 if there is none.
size_t ArgumentGroupLength(absl::string_view text) {
  if (text.empty() || text[0] != '(') return 0;
  size_t j = 1;
  while (j < text.size() && IsArgChar(text[j])) ++j;
  return j < text.size() && text[j] == ')' ? j + 1 : 0;
}

size_t IdentifierTailLength(absl::string_view text, size_t from) {
  size_t i = from;
  while (i < text.size() && IsIdentChar(text[i])) ++i;
  return i;
}

// Length of the atom Spot's lexer reads at the start of text, 0 if none may start there.
size_t SpotAtomLength(absl::string_view text, bool after_operand) {
  if (text.empty() || !IsIdentStart(text[0])) return 0;
  const absl::string_view operator_letters = after_operand ? "FGMRUVWX" : "FGX";
  if (operator_letters.find(text[0]) == absl::string_view::npos) return IdentifierTailLength(text, 1);
  // F, G or X followed by a digit is an atom (X0, X1, ...), but only where an operand is expected.
  if (!after_operand && text.size() > 1 && IsDigit(text[1])) return IdentifierTailLength(text, 2);
  return 0;
}

bool StartsWithIgnoringCase(absl::string_view text, absl::string_view prefix) {
  return text.size() >= prefix.size() && absl::EqualsIgnoreCase(text.substr(0, prefix.size()), prefix);
}

}  // namespace

absl::Status CheckFormulaDepth(const FormulaStore& store, FormulaId f, absl::string_view what) {
  if (store.nesting(f) > kMaxFormulaDepth) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": formula nested deeper than ", kMaxFormulaDepth,
                                                   " levels (operators inside one another; a chain such as "
                                                   "a & b & c counts as one level)"));
  }
  if (store.depth(f) > kMaxFormulaTreeDepth) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": formula has chains of more than ", kMaxFormulaTreeDepth,
                                                   " operators one after another; split the mission"));
  }
  return absl::OkStatus();
}

SpotWord ReadSpotWord(absl::string_view text, bool after_operand) {
  SpotWord best;
  auto consider = [&best](SpotWord::Kind kind, Op op, size_t length) {
    if (length > best.length) best = {kind, op, length};  // strictly longer: earlier rules win ties
  };
  if (!text.empty() && (text[0] == '1' || text[0] == '0')) {
    consider(text[0] == '1' ? SpotWord::kTrue : SpotWord::kFalse, Op::kTrue, 1);
  }
  if (StartsWithIgnoringCase(text, "true")) consider(SpotWord::kTrue, Op::kTrue, 4);
  if (StartsWithIgnoringCase(text, "false")) consider(SpotWord::kFalse, Op::kFalse, 5);
  if (absl::StartsWith(text, "xor")) consider(SpotWord::kOperator, Op::kXor, 3);
  if (!text.empty()) {
    static constexpr struct {
      char letter;
      Op op;
    } kLetters[] = {{'F', Op::kFinally}, {'G', Op::kGlobally}, {'X', Op::kNext},      {'U', Op::kUntil},
                    {'R', Op::kRelease}, {'V', Op::kRelease},  {'W', Op::kWeakUntil}, {'M', Op::kStrongRelease}};
    for (const auto& l : kLetters) {
      if (text[0] == l.letter) consider(SpotWord::kOperator, l.op, 1);
    }
    if (text[0] == 'S') consider(SpotWord::kSince, Op::kTrue, 1);
    // N (weak next) is not Spot's: Spot reads N as an atom, so only a lone N is the operator.
    if (text[0] == 'N' && IdentifierTailLength(text, 1) == 1) consider(SpotWord::kOperator, Op::kWeakNext, 1);
  }
  const size_t atom = SpotAtomLength(text, after_operand);
  if (atom > best.length) best = {SpotWord::kAtom, Op::kAtom, atom + ArgumentGroupLength(text.substr(atom))};
  return best;
}

bool ReadsAsBareInfixAtom(absl::string_view atom) {
  const SpotWord word = ReadSpotWord(atom, /*after_operand=*/false);
  return word.kind == SpotWord::kAtom && word.length == atom.size();
}

size_t BareAtomLength(absl::string_view text) {
  if (text.empty() || !IsIdentStart(text[0])) return 0;
  const size_t i = IdentifierTailLength(text, 1);
  return i + ArgumentGroupLength(text.substr(i));
}

bool IsBareAtom(absl::string_view text) { return !text.empty() && BareAtomLength(text) == text.size(); }

bool IsKeywordOfAnySyntax(absl::string_view word) {
  static constexpr absl::string_view kExact[] = {"true", "false", "xor", "X", "F", "G", "U", "R", "V",
                                                 "W",    "M",     "S",   "i", "e", "t", "f", "N"};
  for (absl::string_view k : kExact) {
    if (word == k) return true;
  }
  return !WordOperatorSpelledBy(word).empty();
}

absl::string_view WordOperatorSpelledBy(absl::string_view word) {
  static constexpr absl::string_view kWords[] = {
      "NEGATION", "NOT",        "AND",     "OR",       "IMPLY",      "IMPLIES",        "EQUAL",
      "EQUIV",    "UNTIL",      "ALWAYS",  "GLOBALLY", "FINALLY",    "NEXT",           "TRUE",
      "FALSE",    "EVENTUALLY", "RELEASE", "XOR",      "WEAK_UNTIL", "STRONG_RELEASE", "WEAK_NEXT"};
  const std::string upper = absl::AsciiStrToUpper(word);
  for (absl::string_view k : kWords) {
    if (upper == k) return k;
  }
  return "";
}

bool HasUnprintableAtomCharacter(absl::string_view text) {
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f || c == '"') return true;
  }
  return false;
}

std::string QuoteForMessage(absl::string_view text) {
  std::string out = "'";
  for (char c : text.substr(0, 60)) {
    if (std::isprint(static_cast<unsigned char>(c))) {
      out += c;
    } else {
      out += absl::StrFormat("\\x%02x", static_cast<unsigned char>(c));
    }
  }
  if (text.size() > 60) out += "...";
  return out + "'";
}

size_t EditDistance(absl::string_view a, absl::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace sgplan::ltl::internal
