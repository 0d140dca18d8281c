#include "core/plan/automaton_table.h"

#include <algorithm>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"

namespace sgplan::plan {
namespace {

// Without refinement: every live, non-accepting state its own class (dead states together, accepting ones
// together, as those have one cost-to-go each).
std::vector<uint32_t> UnrefinedClasses(const AutomatonTable& t) {
  std::vector<uint32_t> cls(t.num_states);
  int64_t dead = -1, accepting = -1;
  uint32_t next = 0;
  for (uint32_t q = 0; q < t.num_states; ++q) {
    int64_t* shared = t.dead[q] ? &dead : t.accepting[q] ? &accepting : nullptr;
    if (shared == nullptr || *shared < 0) {
      cls[q] = next++;
      if (shared != nullptr) *shared = cls[q];
    } else {
      cls[q] = static_cast<uint32_t>(*shared);
    }
  }
  return cls;
}

// Moore refinement over the occurring labels, from the blocks dead / accepting / other. Accepting states are not
// refined: a plan stops at the first. Beyond `max_work` table entries visited, UnrefinedClasses(): a refinement
// cut short would merge states it has not told apart yet.
std::vector<uint32_t> CostClasses(const AutomatonTable& t, uint64_t max_work) {
  const uint32_t nq = t.num_states;
  std::vector<uint32_t> block(nq, 0);
  size_t num_blocks = 0;
  uint64_t work = 0;
  std::vector<uint32_t> signature(t.num_labels + 2);
  while (true) {
    work += uint64_t{nq} * signature.size();
    if (work > max_work) return UnrefinedClasses(t);
    absl::flat_hash_map<std::vector<uint32_t>, uint32_t> ids;
    std::vector<uint32_t> refined(nq);
    for (uint32_t q = 0; q < nq; ++q) {
      std::fill(signature.begin(), signature.end(), 0);
      signature[0] = t.dead[q] ? 0 : t.accepting[q] ? 1 : 2;
      if (signature[0] == 2) {
        signature[1] = block[q];
        for (uint32_t l = 0; l < t.num_labels; ++l) signature[l + 2] = block[t.Next(q, l)];
      }
      refined[q] = ids.try_emplace(signature, static_cast<uint32_t>(ids.size())).first->second;
    }
    block.swap(refined);
    if (ids.size() == num_blocks) return block;
    num_blocks = ids.size();
  }
}

}  // namespace

absl::StatusOr<AutomatonTable> MakeAutomatonTable(uint32_t num_states, uint32_t initial,
                                                  std::span<const uint8_t> accepting,
                                                  std::span<const uint64_t> label_masks,
                                                  const std::function<uint32_t(uint32_t, uint64_t)>& next,
                                                  uint64_t max_refinement_work) {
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
  t.cost_class = CostClasses(t, max_refinement_work);
  return t;
}

}  // namespace sgplan::plan
