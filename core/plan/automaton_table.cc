#include "core/plan/automaton_table.h"

#include "absl/strings/str_cat.h"

namespace sgplan::plan {

absl::StatusOr<AutomatonTable> MakeAutomatonTable(uint32_t num_states, uint32_t initial,
                                                  std::span<const uint8_t> accepting,
                                                  std::span<const uint64_t> label_masks,
                                                  const std::function<uint32_t(uint32_t, uint64_t)>& next) {
  if (num_states == 0) return absl::InvalidArgumentError("automaton has no states");
  if (initial >= num_states) {
    return absl::InvalidArgumentError(absl::StrCat("initial state ", initial, " outside [0, ", num_states, ")"));
  }
  if (accepting.size() != num_states) {
    return absl::InvalidArgumentError(
        absl::StrCat("accepting has ", accepting.size(), " flags for ", num_states, " states"));
  }
  AutomatonTable t;
  t.num_states = num_states;
  t.num_labels = static_cast<uint32_t>(label_masks.size());
  t.initial = initial;
  t.accepting.assign(accepting.begin(), accepting.end());
  t.next.resize(static_cast<size_t>(num_states) * t.num_labels);
  for (uint32_t q = 0; q < num_states; ++q) {
    for (uint32_t l = 0; l < t.num_labels; ++l) {
      const uint32_t to = next(q, label_masks[l]);
      if (to >= num_states) {
        return absl::InvalidArgumentError(absl::StrCat("transition from state ", q, " on mask 0x",
                                                       absl::Hex(label_masks[l]), " goes to ", to, ", outside [0, ",
                                                       num_states, ")"));
      }
      t.next[static_cast<size_t>(q) * t.num_labels + l] = to;
    }
  }
  // Live states reach an accepting state over occurring labels: a backward fixpoint (the automaton is small).
  std::vector<uint8_t> live(accepting.begin(), accepting.end());
  for (bool changed = true; changed;) {
    changed = false;
    for (uint32_t q = 0; q < num_states; ++q) {
      if (live[q]) continue;
      for (uint32_t l = 0; l < t.num_labels; ++l) {
        if (live[t.Next(q, l)]) {
          live[q] = 1;
          changed = true;
          break;
        }
      }
    }
  }
  t.dead.resize(num_states);
  for (uint32_t q = 0; q < num_states; ++q) t.dead[q] = live[q] ? 0 : 1;
  return t;
}

}  // namespace sgplan::plan
