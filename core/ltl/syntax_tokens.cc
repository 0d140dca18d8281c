// Lexical rules shared by the LTL parsers and printers.
#include "core/ltl/syntax_tokens.h"

#include <algorithm>
#include <cctype>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_format.h"

namespace sgplan::ltl::internal {
namespace {

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }
bool IsArgChar(char c) { return IsIdentChar(c) || c == ',' || c == ' ' || c == '-'; }

}  // namespace

size_t BareAtomLength(absl::string_view text) {
  if (text.empty() || !IsIdentStart(text[0])) return 0;
  size_t i = 1;
  while (i < text.size() && IsIdentChar(text[i])) ++i;
  if (i < text.size() && text[i] == '(') {
    size_t j = i + 1;
    while (j < text.size() && IsArgChar(text[j])) ++j;
    if (j < text.size() && text[j] == ')') return j + 1;
  }
  return i;
}

bool IsBareAtom(absl::string_view text) { return !text.empty() && BareAtomLength(text) == text.size(); }

bool IsKeywordOfAnySyntax(absl::string_view word) {
  static constexpr absl::string_view kExact[] = {"true", "false", "xor", "X", "F", "G", "U", "R",
                                                 "W",    "M",     "i",   "e", "t", "f", "N"};
  for (absl::string_view k : kExact) {
    if (word == k) return true;
  }
  return !WordOperatorSpelledBy(word).empty();
}

absl::string_view WordOperatorSpelledBy(absl::string_view word) {
  static constexpr absl::string_view kWords[] = {
      "NEGATION", "NOT",     "AND",  "OR",   "IMPLY", "IMPLIES",    "EQUAL",   "EQUIV", "UNTIL",      "ALWAYS",
      "GLOBALLY", "FINALLY", "NEXT", "TRUE", "FALSE", "EVENTUALLY", "RELEASE", "XOR",   "WEAK_UNTIL", "STRONG_RELEASE"};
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
