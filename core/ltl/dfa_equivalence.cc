// Breadth-first search of the reachable product of two automata for a pair whose acceptance differs.
#include "core/ltl/dfa_equivalence.h"

#include <algorithm>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace sgplan::ltl {

absl::StatusOr<std::optional<std::vector<uint64_t>>> FindDistinguishingWord(const Dfa& a, const Dfa& b,
                                                                            absl::Span<const uint64_t> letters) {
  const auto& pa = a.propositions();
  // b's bit j is a's bit source[j].
  std::vector<size_t> source(b.propositions().size());
  for (size_t j = 0; j < b.propositions().size(); ++j) {
    auto it = std::find(pa.begin(), pa.end(), b.propositions()[j]);
    if (it == pa.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("proposition '", b.propositions()[j], "' of the second automaton is not one of the first's"));
    }
    source[j] = static_cast<size_t>(it - pa.begin());
  }
  std::vector<uint64_t> alphabet(letters.begin(), letters.end());
  if (alphabet.empty()) {
    if (pa.size() > kMaxFullAlphabetPropositions) {
      return absl::InvalidArgumentError("too many propositions to compare over every mask; list the letters");
    }
    for (uint64_t m = 0; m < (uint64_t{1} << pa.size()); ++m) alphabet.push_back(m);
  }
  std::vector<uint64_t> b_mask(alphabet.size(), 0);
  for (size_t l = 0; l < alphabet.size(); ++l) {
    for (size_t j = 0; j < source.size(); ++j) {
      if ((alphabet[l] >> source[j]) & 1) b_mask[l] |= uint64_t{1} << j;
    }
  }
  struct Node {
    uint32_t qa, qb;
    int64_t parent;
    uint32_t letter;
  };
  std::vector<Node> nodes = {{a.initial_state(), b.initial_state(), -1, 0}};
  absl::flat_hash_map<std::pair<uint32_t, uint32_t>, size_t> seen;
  // The initial pair stands for the empty word, which is never compared; its successors are.
  for (size_t i = 0; i < nodes.size(); ++i) {
    for (size_t l = 0; l < alphabet.size(); ++l) {
      const uint32_t qa = a.Next(nodes[i].qa, alphabet[l]);
      const uint32_t qb = b.Next(nodes[i].qb, b_mask[l]);
      if (!seen.try_emplace(std::make_pair(qa, qb), nodes.size()).second) continue;
      nodes.push_back({qa, qb, static_cast<int64_t>(i), static_cast<uint32_t>(l)});
      if (a.is_accepting(qa) != b.is_accepting(qb)) {
        std::vector<uint64_t> word;
        for (int64_t k = static_cast<int64_t>(nodes.size()) - 1; k > 0; k = nodes[k].parent) {
          word.push_back(alphabet[nodes[k].letter]);
        }
        std::reverse(word.begin(), word.end());
        return std::optional<std::vector<uint64_t>>(std::move(word));
      }
    }
  }
  return std::optional<std::vector<uint64_t>>();
}

}  // namespace sgplan::ltl
