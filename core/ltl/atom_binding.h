// Binding a formula's atoms to a scene: renaming through aliases (`p1 -> enter(room_2)`, as in the paper's
// ap_dict.txt) and checking `enter(room_<id>)`, `reach(object_<id>)`, `enter(floor_<id>)` against the ids a
// scene has. Independent of core/scene: the known ids are plain input.
#ifndef SGPLAN_CORE_LTL_ATOM_BINDING_H_
#define SGPLAN_CORE_LTL_ATOM_BINDING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/ltl/formula.h"

namespace sgplan::ltl {

// alias -> proposition, e.g. "p1" -> "enter(room_2)".
using AtomAliases = absl::flat_hash_map<std::string, std::string>;

// Parses ap_dict.txt: `{'reach(object_21)': 'p1', 'enter(room_10)': 'p2'}` (proposition -> alias) and returns the
// alias -> proposition map. `source` names the input in errors.
absl::StatusOr<AtomAliases> ParseApDict(absl::string_view text, absl::string_view source);

// Replaces every aliased atom by its proposition; atoms without an alias stay. With `require_all`, an atom that
// has no alias is an error naming it.
absl::StatusOr<FormulaId> RenameAtoms(FormulaStore& store, FormulaId f, const AtomAliases& aliases, bool require_all);

// The entity ids a scene has, per kind (any order; duplicates are ignored).
struct SceneIds {
  std::vector<int64_t> rooms;
  std::vector<int64_t> objects;
  std::vector<int64_t> floors;
  std::vector<int64_t> removed_objects;  // objects a scene update removed: named as such in the error
};

enum class AtomKind { kEnterRoom, kReachObject, kEnterFloor };

struct SceneAtom {
  AtomKind kind;
  int64_t id;
};

// Recognises `enter(room_<id>)`, `reach(object_<id>)`, `enter(floor_<id>)`; other shapes are an error that lists
// the accepted ones.
absl::StatusOr<SceneAtom> ParseSceneAtom(absl::string_view atom);

// Checks every atom of f: each must be a scene atom whose id exists. An unknown id is an error that lists the
// closest existing ids of that kind.
absl::Status CheckAtomsAgainstScene(const FormulaStore& store, FormulaId f, const SceneIds& scene);

}  // namespace sgplan::ltl

#endif  // SGPLAN_CORE_LTL_ATOM_BINDING_H_
