// The mission automaton: a complete deterministic finite automaton over label masks, the contract between missions
// and planning. Propositions are an ordered list of atom strings; a letter is a uint64_t mask whose bit i means
// "proposition i is true" (at most 64 propositions). The automaton reads the word l(s_1)...l(s_T) of a path; the
// initial state is the one before reading anything, and a word is accepted when its run ends in an accepting
// state. Both the LTLf translation (ltlf_to_dfa.h) and HOA import (hoa.h) produce this type.
#ifndef SGPLAN_CORE_LTL_DFA_H_
#define SGPLAN_CORE_LTL_DFA_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace sgplan::common {
class Interrupt;
}  // namespace sgplan::common

namespace sgplan::ltl {

inline constexpr size_t kMaxPropositions = 64;
// The full alphabet 2^|AP| is tabulated only up to this many propositions.
inline constexpr size_t kMaxFullAlphabetPropositions = 16;

// Which letters a Dfa distinguishes. Full: every mask over the propositions (2^|AP| letters). Listed: the given
// distinct masks, plus one extra letter standing for every other mask, which always leads to a rejecting sink.
struct DfaAlphabet {
  bool full = true;
  std::vector<uint64_t> listed;  // for !full: distinct masks, each < 2^|AP|, in letter order

  static DfaAlphabet Full() { return DfaAlphabet{}; }
  static DfaAlphabet Listed(std::vector<uint64_t> masks) { return DfaAlphabet{false, std::move(masks)}; }
};

// Immutable value type. Internally a flat table state * num_letters + letter -> state.
class Dfa {
 public:
  // The one-state automaton over no propositions that accepts nothing (its state is a rejecting sink).
  Dfa();
  // Validates and builds. `next` has num_states * NumLetters(alphabet) entries; for a listed alphabet the last
  // column is the "other masks" letter. Errors name the offending state, letter or proposition.
  static absl::StatusOr<Dfa> Create(std::vector<std::string> propositions, DfaAlphabet alphabet, uint32_t initial,
                                    std::vector<uint32_t> next, std::vector<bool> accepting);
  // Number of table columns for an alphabet over n propositions.
  static size_t NumLetters(const DfaAlphabet& alphabet, size_t num_propositions);

  uint32_t num_states() const { return static_cast<uint32_t>(accepting_.size()); }
  uint32_t initial_state() const { return initial_; }
  // Complete: always a state. Bits at or above |propositions| are ignored.
  uint32_t Next(uint32_t state, uint64_t mask) const { return next_[state * num_letters_ + LetterOf(mask)]; }
  bool is_accepting(uint32_t q) const { return accepting_[q]; }
  // Rejecting, and no word leads from it to an accepting state.
  bool is_sink(uint32_t q) const { return sink_[q]; }
  // Accepting, and every word keeps it accepting (e.g. the state after a co-safe mission is done).
  bool is_accepting_sink(uint32_t q) const { return accepting_sink_[q]; }
  const std::vector<std::string>& propositions() const { return propositions_; }

  const DfaAlphabet& alphabet() const { return alphabet_; }
  uint32_t num_letters() const { return num_letters_; }
  // Column of a mask: the mask itself (full alphabet) or its index in the listed masks (else the last column).
  uint32_t LetterOf(uint64_t mask) const;
  // A representative mask of a letter (for the "other" letter of a listed alphabet: a mask not listed, or the
  // all-true mask if every mask is listed).
  uint64_t LetterMask(uint32_t letter) const;
  uint32_t NextByLetter(uint32_t state, uint32_t letter) const { return next_[state * num_letters_ + letter]; }

  // Runs the automaton from the initial state over the masks.
  uint32_t Run(absl::Span<const uint64_t> word) const;
  bool Accepts(absl::Span<const uint64_t> word) const { return !word.empty() && is_accepting(Run(word)); }

 private:
  std::vector<std::string> propositions_;
  DfaAlphabet alphabet_;
  uint64_t valid_bits_ = 0;
  uint32_t num_letters_ = 0;
  uint32_t initial_ = 0;
  std::vector<uint32_t> next_;
  std::vector<bool> accepting_;
  std::vector<bool> sink_;
  std::vector<bool> accepting_sink_;
  std::vector<std::pair<uint64_t, uint32_t>> sorted_letters_;  // listed alphabet: (mask, letter), by mask
};

// A Dfa restricted to the label masks that occur (e.g. in a scene): next[q * num_letters + letter] where letter is
// an index into `masks`. Flat, for the planner's hot loop.
struct DfaTable {
  uint32_t num_states = 0;
  uint32_t num_letters = 0;
  uint32_t initial_state = 0;
  std::vector<uint64_t> masks;  // letter -> mask
  std::vector<uint32_t> next;
  std::vector<uint8_t> accepting;
  std::vector<uint8_t> sink;

  uint32_t Next(uint32_t q, uint32_t letter) const { return next[q * num_letters + letter]; }
};

DfaTable RestrictToMasks(const Dfa& dfa, absl::Span<const uint64_t> masks);

// Moore partition refinement: the minimal complete DFA for the same language over the same alphabet, keeping
// only states reachable from the initial one. Minimal DFAs of the same language are isomorphic.
Dfa Minimize(const Dfa& dfa);
// The same, polling `stop` (may be null) as it refines: its CancelledError / DeadlineExceededError once it fires.
absl::StatusOr<Dfa> Minimize(const Dfa& dfa, const common::Interrupt* stop);

// Re-indexes a Dfa over another proposition order (a permutation or superset of its propositions; new ones are
// ignored by the automaton). Full alphabets only (tabulates 2^|new|); errors otherwise or on a missing proposition.
absl::StatusOr<Dfa> WithPropositions(const Dfa& dfa, std::vector<std::string> propositions);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_DFA_H_
