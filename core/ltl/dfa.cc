// The Dfa value type: validation, letter lookup, sink analysis, restriction to occurring masks, re-indexing.
#include "core/ltl/dfa.h"

#include <algorithm>
#include <deque>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sgplan::ltl {
namespace {

uint64_t ValidBits(size_t num_propositions) {
  return num_propositions >= 64 ? ~uint64_t{0} : (uint64_t{1} << num_propositions) - 1;
}

// At most kMaxPropositions, no name twice, and few enough for a full alphabet to be tabulated.
absl::Status CheckPropositions(const std::vector<std::string>& propositions, const DfaAlphabet& alphabet) {
  if (propositions.size() > kMaxPropositions) {
    return absl::InvalidArgumentError(absl::StrCat("automaton has ", propositions.size(), " propositions; at most ",
                                                   kMaxPropositions, " are supported"));
  }
  absl::flat_hash_set<std::string> names;
  for (const std::string& p : propositions) {
    if (!names.insert(p).second) return absl::InvalidArgumentError(absl::StrCat("proposition '", p, "' is repeated"));
  }
  if (alphabet.full && propositions.size() > kMaxFullAlphabetPropositions) {
    return absl::InvalidArgumentError(absl::StrCat("full alphabet over ", propositions.size(),
                                                   " propositions is too large (at most ", kMaxFullAlphabetPropositions,
                                                   "); list the occurring labels"));
  }
  return absl::OkStatus();
}

// A listed alphabet's masks: distinct, and only bits of the propositions (`valid`).
absl::Status CheckListedMasks(const std::vector<uint64_t>& listed, size_t num_propositions, uint64_t valid) {
  absl::flat_hash_set<uint64_t> seen;
  for (size_t i = 0; i < listed.size(); ++i) {
    const uint64_t m = listed[i];
    if ((m & ~valid) != 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("letter ", i, ": mask ", m, " has bits beyond the ", num_propositions, " propositions"));
    }
    if (!seen.insert(m).second) {
      return absl::InvalidArgumentError(absl::StrCat("letter ", i, ": mask ", m, " is listed twice"));
    }
  }
  return absl::OkStatus();
}

// The table's shape, its initial state and every target.
absl::Status CheckTransitions(size_t num_states, size_t num_letters, uint32_t initial,
                              const std::vector<uint32_t>& next) {
  if (num_states == 0) return absl::InvalidArgumentError("automaton has no states");
  if (next.size() != num_states * num_letters) {
    return absl::InvalidArgumentError(absl::StrCat("transition table has ", next.size(), " entries; expected ",
                                                   num_states, " states x ", num_letters, " letters"));
  }
  if (initial >= num_states) {
    return absl::InvalidArgumentError(
        absl::StrCat("initial state ", initial, " does not exist (", num_states, " states)"));
  }
  for (size_t i = 0; i < next.size(); ++i) {
    if (next[i] >= num_states) {
      return absl::InvalidArgumentError(absl::StrCat("state ", i / num_letters, ", letter ", i % num_letters,
                                                     ": target ", next[i], " does not exist"));
    }
  }
  return absl::OkStatus();
}

// Per state: the states with a transition into it.
std::vector<std::vector<uint32_t>> ReverseTransitions(const std::vector<uint32_t>& next, size_t num_states,
                                                      size_t num_letters) {
  std::vector<std::vector<uint32_t>> reverse(num_states);
  for (size_t q = 0; q < num_states; ++q) {
    for (size_t a = 0; a < num_letters; ++a) reverse[next[q * num_letters + a]].push_back(static_cast<uint32_t>(q));
  }
  return reverse;
}

// The states from which some word reaches an accepting state (`from_accepting`) or a rejecting one (else).
std::vector<bool> BackwardReachable(const std::vector<std::vector<uint32_t>>& reverse,
                                    const std::vector<bool>& accepting, bool from_accepting) {
  const size_t num_states = accepting.size();
  std::vector<bool> reached(num_states, false);
  std::deque<uint32_t> queue;
  for (uint32_t q = 0; q < num_states; ++q) {
    if (accepting[q] == from_accepting) reached[q] = true, queue.push_back(q);
  }
  while (!queue.empty()) {
    const uint32_t q = queue.front();
    queue.pop_front();
    for (uint32_t p : reverse[q]) {
      if (!reached[p]) reached[p] = true, queue.push_back(p);
    }
  }
  return reached;
}

}  // namespace

Dfa::Dfa() : num_letters_(1), next_{0}, accepting_{false}, sink_{true}, accepting_sink_{false} {}

size_t Dfa::NumLetters(const DfaAlphabet& alphabet, size_t num_propositions) {
  if (alphabet.full) return size_t{1} << std::min(num_propositions, kMaxFullAlphabetPropositions);
  return alphabet.listed.size() + 1;
}

absl::StatusOr<Dfa> Dfa::Create(std::vector<std::string> propositions, DfaAlphabet alphabet, uint32_t initial,
                                std::vector<uint32_t> next, std::vector<bool> accepting) {
  SGPLAN_RETURN_IF_ERROR(CheckPropositions(propositions, alphabet));
  const uint64_t valid = ValidBits(propositions.size());
  if (!alphabet.full) SGPLAN_RETURN_IF_ERROR(CheckListedMasks(alphabet.listed, propositions.size(), valid));
  const size_t num_states = accepting.size();
  const size_t num_letters = NumLetters(alphabet, propositions.size());
  SGPLAN_RETURN_IF_ERROR(CheckTransitions(num_states, num_letters, initial, next));
  Dfa dfa;
  dfa.propositions_ = std::move(propositions);
  dfa.alphabet_ = std::move(alphabet);
  dfa.valid_bits_ = valid;
  dfa.num_letters_ = static_cast<uint32_t>(num_letters);
  dfa.initial_ = initial;
  dfa.next_ = std::move(next);
  dfa.accepting_ = std::move(accepting);
  if (!dfa.alphabet_.full) {
    dfa.sorted_letters_.reserve(dfa.alphabet_.listed.size());
    for (size_t i = 0; i < dfa.alphabet_.listed.size(); ++i) {
      dfa.sorted_letters_.push_back({dfa.alphabet_.listed[i], static_cast<uint32_t>(i)});
    }
    std::sort(dfa.sorted_letters_.begin(), dfa.sorted_letters_.end());
  }

  // Backward reachability over the reverse graph: from accepting states (for sinks) and from rejecting states
  // (for accepting sinks).
  const std::vector<std::vector<uint32_t>> reverse = ReverseTransitions(dfa.next_, num_states, num_letters);
  const std::vector<bool> can_accept = BackwardReachable(reverse, dfa.accepting_, true);
  const std::vector<bool> can_reject = BackwardReachable(reverse, dfa.accepting_, false);
  dfa.sink_.resize(num_states);
  dfa.accepting_sink_.resize(num_states);
  for (size_t q = 0; q < num_states; ++q) {
    dfa.sink_[q] = !can_accept[q];
    dfa.accepting_sink_[q] = !can_reject[q];
  }
  return dfa;
}

uint32_t Dfa::LetterOf(uint64_t mask) const {
  mask &= valid_bits_;
  if (alphabet_.full) return static_cast<uint32_t>(mask);
  auto it = std::lower_bound(sorted_letters_.begin(), sorted_letters_.end(), std::pair<uint64_t, uint32_t>{mask, 0});
  if (it != sorted_letters_.end() && it->first == mask) return it->second;
  return num_letters_ - 1;
}

uint64_t Dfa::LetterMask(uint32_t letter) const {
  if (alphabet_.full) return letter;
  if (letter < alphabet_.listed.size()) return alphabet_.listed[letter];
  for (uint64_t m = 0; m <= alphabet_.listed.size() && m <= valid_bits_; ++m) {
    if (LetterOf(m) == num_letters_ - 1) return m;
  }
  return valid_bits_;
}

uint32_t Dfa::Run(absl::Span<const uint64_t> word) const {
  uint32_t q = initial_;
  for (uint64_t mask : word) q = Next(q, mask);
  return q;
}

DfaTable RestrictToMasks(const Dfa& dfa, absl::Span<const uint64_t> masks) {
  DfaTable table;
  table.num_states = dfa.num_states();
  table.num_letters = static_cast<uint32_t>(masks.size());
  table.initial_state = dfa.initial_state();
  table.masks.assign(masks.begin(), masks.end());
  table.next.resize(size_t{table.num_states} * masks.size());
  table.accepting.resize(table.num_states);
  table.sink.resize(table.num_states);
  for (uint32_t q = 0; q < table.num_states; ++q) {
    table.accepting[q] = dfa.is_accepting(q);
    table.sink[q] = dfa.is_sink(q);
    for (size_t a = 0; a < masks.size(); ++a) table.next[q * masks.size() + a] = dfa.Next(q, masks[a]);
  }
  return table;
}

absl::StatusOr<Dfa> WithPropositions(const Dfa& dfa, std::vector<std::string> propositions) {
  if (!dfa.alphabet().full) return absl::InvalidArgumentError("re-indexing needs a full-alphabet automaton");
  if (propositions.size() > kMaxFullAlphabetPropositions) {
    return absl::InvalidArgumentError(
        absl::StrCat("re-indexing over ", propositions.size(), " propositions exceeds ", kMaxFullAlphabetPropositions));
  }
  // old bit i <- new bit position[i]
  std::vector<int> position(dfa.propositions().size(), -1);
  for (size_t i = 0; i < dfa.propositions().size(); ++i) {
    for (size_t j = 0; j < propositions.size(); ++j) {
      if (propositions[j] == dfa.propositions()[i]) position[i] = static_cast<int>(j);
    }
    if (position[i] < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("proposition '", dfa.propositions()[i], "' of the automaton is missing from the new order"));
    }
  }
  const size_t letters = size_t{1} << propositions.size();
  std::vector<uint32_t> next(dfa.num_states() * letters);
  std::vector<bool> accepting(dfa.num_states());
  for (uint32_t q = 0; q < dfa.num_states(); ++q) {
    accepting[q] = dfa.is_accepting(q);
    for (size_t m = 0; m < letters; ++m) {
      uint64_t old_mask = 0;
      for (size_t i = 0; i < position.size(); ++i) {
        if ((m >> position[i]) & 1) old_mask |= uint64_t{1} << i;
      }
      next[q * letters + m] = dfa.Next(q, old_mask);
    }
  }
  return Dfa::Create(std::move(propositions), DfaAlphabet::Full(), dfa.initial_state(), std::move(next),
                     std::move(accepting));
}

}  // namespace sgplan::ltl
