#include "server/guide_import.h"

#include <deque>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/guide/guide_yaml.h"
#include "core/ltl/hoa.h"

namespace sgplan::server {
namespace {

constexpr char kYamlField[] = "GenerateGuidanceRequest.reference_guide_yaml";
constexpr char kHoaField[] = "GenerateGuidanceRequest.reference_automaton_hoa";

// reference state -> mission state, for every pair reachable by the same word.
absl::StatusOr<absl::flat_hash_map<uint32_t, uint32_t>> MapStates(const ltl::Dfa& reference,
                                                                  const ltl::AtomAliases& aliases,
                                                                  const MissionEntry& mission,
                                                                  const common::Interrupt* interrupt) {
  const ltl::Dfa& ours = mission.dfa;
  // Bit of each reference atom in the mission's masks (-1: the mission lacks it, so it never holds).
  std::vector<int> bit_of;
  for (const std::string& atom : reference.propositions()) {
    auto alias = aliases.find(atom);
    const std::string& name = alias == aliases.end() ? atom : alias->second;
    int bit = -1;
    for (size_t i = 0; i < ours.propositions().size(); ++i) {
      if (ours.propositions()[i] == name) bit = static_cast<int>(i);
    }
    bit_of.push_back(bit);
  }
  auto reference_mask = [&](uint64_t mask) {
    uint64_t out = 0;
    for (size_t j = 0; j < bit_of.size(); ++j) {
      if (bit_of[j] >= 0 && (mask >> bit_of[j]) & 1) out |= uint64_t{1} << j;
    }
    return out;
  };

  absl::flat_hash_map<uint32_t, uint32_t> map;
  uint32_t poll_counter = 0;
  std::deque<std::pair<uint32_t, uint32_t>> queue;
  map[reference.initial_state()] = ours.initial_state();
  queue.emplace_back(reference.initial_state(), ours.initial_state());
  while (!queue.empty()) {
    const auto [r, q] = queue.front();
    queue.pop_front();
    for (uint32_t letter = 0; letter < ours.num_letters(); ++letter) {
      if (interrupt != nullptr && interrupt->Poll(poll_counter)) {
        return interrupt->ToStatus(absl::StrCat(map.size(), " reference states mapped"), "guide import");
      }
      const uint64_t mask = ours.LetterMask(letter);
      const uint32_t r2 = reference.Next(r, reference_mask(mask));
      const uint32_t q2 = ours.NextByLetter(q, letter);
      if (reference.is_accepting(r2) != ours.is_accepting(q2)) {
        return absl::InvalidArgumentError(
            absl::StrCat(kHoaField, ": the automaton accepts other words than mission '", mission.mission_id,
                         "' (reference state ", r2, " vs mission state ", q2,
                         "); give reference_propositions so its atoms name the mission's propositions"));
      }
      auto [it, inserted] = map.emplace(r2, q2);
      if (inserted) {
        queue.emplace_back(r2, q2);
      } else if (it->second != q2) {
        return absl::InvalidArgumentError(absl::StrCat(kHoaField, ": reference state ", r2,
                                                       " corresponds to mission states ", it->second, " and ", q2,
                                                       ", so the automata are not equivalent"));
      }
    }
  }
  return map;
}

}  // namespace

absl::StatusOr<ImportedGuide> ImportReferenceGuide(const scene::SceneGraph& graph, const MissionEntry& mission,
                                                   absl::string_view yaml, absl::string_view hoa,
                                                   const ltl::AtomAliases& aliases,
                                                   const guide::GuideYamlOptions& yaml_options) {
  const common::Interrupt* interrupt = yaml_options.interrupt;
  SGPLAN_ASSIGN_OR_RETURN(const guide::GuideTable reference,
                          guide::ParseGuideTableYaml(yaml, kYamlField, yaml_options));
  absl::flat_hash_map<uint32_t, uint32_t> state_map;
  if (!hoa.empty()) {
    SGPLAN_ASSIGN_OR_RETURN(const ltl::Dfa automaton, ltl::ParseHoa(hoa, kHoaField, interrupt));
    SGPLAN_ASSIGN_OR_RETURN(state_map, MapStates(automaton, aliases, mission, interrupt));
  }
  ImportedGuide out;
  uint32_t poll_counter = 0;
  for (const auto& [key, guide] : reference.entries()) {
    if (interrupt != nullptr && interrupt->Poll(poll_counter)) {
      return interrupt->ToStatus(absl::StrCat(out.table.entries().size(), " guide entries checked"), "guide import");
    }
    if (graph.FindRoom(static_cast<uint64_t>(key.room)) == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat(kYamlField, ": room ", key.room, " is not a room of the scene"));
    }
    uint32_t state = static_cast<uint32_t>(key.state);
    if (hoa.empty()) {
      if (key.state < 0 || state >= mission.dfa.num_states()) {
        return absl::InvalidArgumentError(absl::StrCat(
            kYamlField, ": state ", key.state, " (room ", key.room, ") is not a state of the mission's automaton (0..",
            mission.dfa.num_states() - 1, "); give reference_automaton_hoa to map its states"));
      }
    } else {
      auto it = state_map.find(state);
      if (key.state < 0 || it == state_map.end()) {
        out.entries_dropped++;
        continue;
      }
      state = it->second;
    }
    // Several reference states may map to one (a non-minimal reference automaton): the first guide wins.
    if (out.table.Find(key.room, static_cast<int32_t>(state)) == nullptr) {
      out.table.Set(key.room, static_cast<int32_t>(state), guide);
    }
  }
  return out;
}

}  // namespace sgplan::server
