// Importing a reference guide table (llm_heuristic.yaml text) for a compiled mission. Without an automaton
// the table's state numbers are the mission automaton's own. With the automaton the table was written for
// (the paper's automaton.aut, HOA) its states are mapped onto the mission's by walking both automata in
// step over the mission's letters; the walk also proves that they accept the same words, so a guide never
// lands on a state that means something else.
#ifndef SGPLAN_SERVER_GUIDE_IMPORT_H_
#define SGPLAN_SERVER_GUIDE_IMPORT_H_

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/guide/guide_table.h"
#include "core/guide/guide_yaml.h"
#include "core/ltl/atom_binding.h"
#include "core/scene/scene_graph.h"
#include "server/mission_store.h"

namespace sgplan::server {

struct ImportedGuide {
  guide::GuideTable table;
  uint32_t entries_dropped = 0;  // keyed by reference states the mission never reaches
};

// `hoa` empty: no mapping. `aliases` rename the HOA's atoms (p1 -> enter(room_2)). `yaml_options` bound the
// YAML's expansion and carry the call's interrupt, also polled while the states are mapped and the entries
// checked. Errors name the GenerateGuidanceRequest field at fault.
absl::StatusOr<ImportedGuide> ImportReferenceGuide(const scene::SceneGraph& graph, const MissionEntry& mission,
                                                   absl::string_view yaml, absl::string_view hoa,
                                                   const ltl::AtomAliases& aliases,
                                                   const guide::GuideYamlOptions& yaml_options = {});

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_GUIDE_IMPORT_H_
