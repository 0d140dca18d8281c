// Text form of finite words.
#include "core/ltl/word.h"

#include <algorithm>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace sgplan::ltl {

absl::StatusOr<std::vector<uint64_t>> ParseWord(absl::string_view text, const std::vector<std::string>& propositions) {
  std::vector<absl::string_view> letters = absl::StrSplit(text, ';');
  if (absl::EndsWith(text, ";")) letters.pop_back();
  if (text.empty()) letters.clear();
  std::vector<uint64_t> word;
  for (size_t k = 0; k < letters.size(); ++k) {
    uint64_t mask = 0;
    for (absl::string_view name : absl::StrSplit(letters[k], ',', absl::SkipWhitespace())) {
      name = absl::StripAsciiWhitespace(name);
      auto it = std::find(propositions.begin(), propositions.end(), name);
      if (it == propositions.end()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "word, letter ", k + 1, ": '", name, "' is not a proposition; known: ", absl::StrJoin(propositions, ", ")));
      }
      mask |= uint64_t{1} << (it - propositions.begin());
    }
    word.push_back(mask);
  }
  return word;
}

std::string FormatWord(absl::Span<const uint64_t> word, const std::vector<std::string>& propositions) {
  std::string out;
  for (uint64_t mask : word) {
    std::vector<std::string> names;
    for (size_t i = 0; i < propositions.size(); ++i) {
      if ((mask >> i) & 1) names.push_back(propositions[i]);
    }
    absl::StrAppend(&out, absl::StrJoin(names, ","), ";");
  }
  return out;
}

}  // namespace sgplan::ltl
