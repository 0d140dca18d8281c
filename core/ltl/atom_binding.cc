// Alias renaming, ap_dict.txt parsing and scene-id checks for mission atoms.
#include "core/ltl/atom_binding.h"

#include <algorithm>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/status_macros.h"

namespace sgplan::ltl {
namespace {

FormulaId Rename(FormulaStore& store, FormulaId f, const AtomAliases& aliases,
                 absl::flat_hash_map<FormulaId, FormulaId>& memo) {
  if (auto it = memo.find(f); it != memo.end()) return it->second;
  const FormulaNode n = store.node(f);
  FormulaId out = f;
  if (n.op == Op::kAtom) {
    if (auto it = aliases.find(store.atom_name(n.atom)); it != aliases.end()) out = store.Atom(it->second);
  } else if (IsUnary(n.op)) {
    out = store.Unary(n.op, Rename(store, n.lhs, aliases, memo));
  } else if (IsBinary(n.op)) {
    const FormulaId lhs = Rename(store, n.lhs, aliases, memo);
    out = store.Binary(n.op, lhs, Rename(store, n.rhs, aliases, memo));
  }
  memo[f] = out;
  return out;
}

}  // namespace

absl::StatusOr<AtomAliases> ParseApDict(absl::string_view text, absl::string_view source) {
  // A Python dict literal of string pairs: { 'key': 'value', ... }.
  AtomAliases aliases;
  size_t i = 0;
  auto skip = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\t' || text[i] == '\r')) ++i;
  };
  auto error = [&](absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": character ", i + 1, ": ", what));
  };
  auto read_string = [&]() -> absl::StatusOr<std::string> {
    skip();
    if (i >= text.size() || (text[i] != '\'' && text[i] != '"')) return error("expected a quoted string");
    const char quote = text[i];
    const size_t close = text.find(quote, i + 1);
    if (close == absl::string_view::npos) return error("unterminated string");
    std::string s(text.substr(i + 1, close - i - 1));
    i = close + 1;
    return s;
  };
  skip();
  if (i >= text.size() || text[i] != '{') return error("expected '{' (a dict of proposition: alias)");
  ++i;
  skip();
  while (i < text.size() && text[i] != '}') {
    SGPLAN_ASSIGN_OR_RETURN(auto proposition, read_string());
    skip();
    if (i >= text.size() || text[i] != ':') return error("expected ':' after the proposition");
    ++i;
    SGPLAN_ASSIGN_OR_RETURN(auto alias, read_string());
    if (!aliases.try_emplace(alias, proposition).second) {
      return error(absl::StrCat("alias '", alias, "' is used twice"));
    }
    skip();
    if (i < text.size() && text[i] == ',') ++i, skip();
  }
  if (i >= text.size()) return error("expected '}' at the end");
  return aliases;
}

absl::StatusOr<FormulaId> RenameAtoms(FormulaStore& store, FormulaId f, const AtomAliases& aliases, bool require_all) {
  if (require_all) {
    for (const std::string& atom : store.Atoms(f)) {
      if (!aliases.contains(atom)) {
        std::vector<std::string> known;
        for (const auto& [alias, proposition] : aliases) known.push_back(alias);
        std::sort(known.begin(), known.end());
        return absl::InvalidArgumentError(
            absl::StrCat("atom '", atom, "' has no alias; known aliases: ", absl::StrJoin(known, ", ")));
      }
    }
  }
  absl::flat_hash_map<FormulaId, FormulaId> memo;
  return Rename(store, f, aliases, memo);
}

absl::StatusOr<SceneAtom> ParseSceneAtom(absl::string_view atom) {
  static constexpr struct {
    absl::string_view prefix;
    AtomKind kind;
  } kShapes[] = {{"enter(room_", AtomKind::kEnterRoom},
                 {"reach(object_", AtomKind::kReachObject},
                 {"enter(floor_", AtomKind::kEnterFloor}};
  for (const auto& shape : kShapes) {
    if (!absl::StartsWith(atom, shape.prefix) || !absl::EndsWith(atom, ")")) continue;
    const absl::string_view digits = atom.substr(shape.prefix.size(), atom.size() - shape.prefix.size() - 1);
    int64_t id = 0;
    if (!digits.empty() && absl::SimpleAtoi(digits, &id)) return SceneAtom{shape.kind, id};
  }
  return absl::InvalidArgumentError(
      absl::StrCat("atom '", atom,
                   "' is not a scene proposition; expected enter(room_<id>), reach(object_<id>) or "
                   "enter(floor_<id>) with a numeric id"));
}

absl::Status CheckAtomsAgainstScene(const FormulaStore& store, FormulaId f, const SceneIds& scene) {
  for (const std::string& atom : store.Atoms(f)) {
    SGPLAN_ASSIGN_OR_RETURN(auto parsed, ParseSceneAtom(atom));
    const std::vector<int64_t>* ids = &scene.rooms;
    absl::string_view kind = "room";
    if (parsed.kind == AtomKind::kReachObject) ids = &scene.objects, kind = "object";
    if (parsed.kind == AtomKind::kEnterFloor) ids = &scene.floors, kind = "floor";
    if (std::find(ids->begin(), ids->end(), parsed.id) != ids->end()) continue;
    const std::vector<int64_t>& removed = scene.removed_objects;
    if (parsed.kind == AtomKind::kReachObject &&
        std::find(removed.begin(), removed.end(), parsed.id) != removed.end()) {
      return absl::NotFoundError(absl::StrCat("atom '", atom, "': the scene has no object with id ", parsed.id,
                                              " (a scene update removed it)"));
    }
    std::vector<int64_t> closest = *ids;
    std::sort(closest.begin(), closest.end());
    closest.erase(std::unique(closest.begin(), closest.end()), closest.end());
    const int64_t id = parsed.id;
    std::stable_sort(closest.begin(), closest.end(),
                     [id](int64_t a, int64_t b) { return std::llabs(a - id) < std::llabs(b - id); });
    if (closest.size() > 5) closest.resize(5);
    std::sort(closest.begin(), closest.end());
    std::vector<std::string> names;
    for (int64_t c : closest) names.push_back(absl::StrCat(kind, "_", c));
    return absl::NotFoundError(
        absl::StrCat("atom '", atom, "': the scene has no ", kind, " with id ", id,
                     closest.empty() ? absl::StrCat("; it has no ", kind, "s at all")
                                     : absl::StrCat("; closest existing ", kind, "s: ", absl::StrJoin(names, ", "))));
  }
  return absl::OkStatus();
}

}  // namespace sgplan::ltl
