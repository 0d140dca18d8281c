// Propositions -> node sets -> per-node masks -> distinct label ids (first occurrence order) with CSR node lists.
#include "core/scene/labeling.h"

#include <algorithm>
#include <cmath>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "core/common/status_macros.h"
#include "core/scene/grid_reach.h"

namespace sgplan::scene {
namespace {

struct PropositionForm {
  PropositionKind kind;
  absl::string_view prefix;  // "enter(room_"
  EntityKind entity_kind;
};
constexpr PropositionForm kForms[] = {
    {PropositionKind::kEnterRoom, "enter(room_", EntityKind::kRoom},
    {PropositionKind::kReachObject, "reach(object_", EntityKind::kObject},
    {PropositionKind::kEnterFloor, "enter(floor_", EntityKind::kFloor},
};

const PropositionForm& FormOf(PropositionKind kind) {
  for (const PropositionForm& f : kForms) {
    if (f.kind == kind) return f;
  }
  return kForms[0];
}

EntityIndex FloorOf(const SceneGraph& graph, EntityIndex e) {
  while (e != kNoEntity && graph.entity(e).kind != EntityKind::kFloor) e = graph.entity(e).parent;
  return e;
}

// Nodes within planar distance d of any anchor point, on the given floor (or anywhere when floor is none).
std::vector<NodeIndex> NodesNear(const SceneGraph& graph, EntityIndex floor,
                                 const std::vector<Eigen::Vector2d>& anchors, double d) {
  std::vector<NodeIndex> out;
  const double d2 = d * d;
  auto test = [&](NodeIndex n) {
    const Eigen::Vector2d p = graph.position(n).head<2>();
    for (const Eigen::Vector2d& a : anchors) {
      if ((p - a).squaredNorm() <= d2) {
        out.push_back(n);
        return;
      }
    }
  };
  if (floor != kNoEntity) {
    for (NodeIndex n : graph.members(floor)) test(n);
  } else {
    for (NodeIndex n = 0; n < graph.num_nodes(); ++n) test(n);
  }
  return out;
}

bool IsBox(const Entity& object) { return (object.size.array() > 0).all(); }

// An object with a 3-D box and no footprint (scene graphs from robots): its member nodes (the places it is
// linked to) and every node of its floor within 3-D distance d of the box.
std::vector<NodeIndex> BoxReachNodes(const SceneGraph& graph, EntityIndex object, double d) {
  const Entity& e = graph.entity(object);
  const Eigen::Vector3d lo = e.centre - e.size / 2, hi = e.centre + e.size / 2;
  std::vector<NodeIndex> out(graph.members(object).begin(), graph.members(object).end());
  auto test = [&](NodeIndex n) {
    const Eigen::Vector3d& p = graph.position(n);
    if ((p - p.cwiseMax(lo).cwiseMin(hi)).squaredNorm() <= d * d) out.push_back(n);
  };
  const EntityIndex floor = FloorOf(graph, object);
  if (floor != kNoEntity) {
    for (NodeIndex n : graph.members(floor)) test(n);
  } else {
    for (NodeIndex n = 0; n < graph.num_nodes(); ++n) test(n);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<NodeIndex> ReachNodes(const SceneGraph& graph, EntityIndex object, double d) {
  // Grid footprints, on every floor the object has one (nodes of different floors never coincide).
  std::vector<NodeIndex> out;
  bool has_footprint = false;
  for (const GridFloor& grid : graph.grid_floors()) {
    for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
      if (grid.footprint_entity[k] != object) continue;
      has_footprint = true;
      std::span<const uint32_t> cells(grid.footprint_cells.data() + grid.footprint_offsets[k],
                                      grid.footprint_offsets[k + 1] - grid.footprint_offsets[k]);
      const std::vector<NodeIndex> nodes =
          ReachWindowNodes(grid.rows, grid.cols, grid.cell_node, cells, ReachHalfWindow(d, grid.resolution.x()),
                           ReachHalfWindow(d, grid.resolution.y()));
      out.insert(out.end(), nodes.begin(), nodes.end());
    }
  }
  if (has_footprint) {
    std::sort(out.begin(), out.end());
    return out;
  }
  if (IsBox(graph.entity(object))) return BoxReachNodes(graph, object, d);
  std::vector<Eigen::Vector2d> anchors;
  for (NodeIndex n : graph.members(object)) anchors.push_back(graph.position(n).head<2>());
  if (anchors.empty()) anchors.push_back(graph.entity(object).centre.head<2>());
  return NodesNear(graph, FloorOf(graph, object), anchors, d);
}

}  // namespace

absl::StatusOr<Proposition> ParseProposition(absl::string_view text) {
  const std::string compact = absl::StrReplaceAll(absl::StripAsciiWhitespace(text), {{" ", ""}, {"\t", ""}});
  for (const PropositionForm& form : kForms) {
    if (!absl::StartsWith(compact, form.prefix) || !absl::EndsWith(compact, ")")) continue;
    absl::string_view digits(compact);
    digits.remove_prefix(form.prefix.size());
    digits.remove_suffix(1);
    uint64_t id = 0;
    if (digits.empty() || !absl::SimpleAtoi(digits, &id)) break;
    return Proposition{form.kind, id, std::nullopt};
  }
  return absl::InvalidArgumentError(
      absl::StrCat("proposition '", text, "' is not enter(room_<id>), reach(object_<id>) or enter(floor_<id>)"));
}

std::string FormatProposition(const Proposition& proposition) {
  return absl::StrCat(FormOf(proposition.kind).prefix, proposition.entity_id, ")");
}

absl::StatusOr<Labeling> ComputeLabeling(const SceneGraph& graph, std::span<const Proposition> propositions,
                                         RemovedObjects removed) {
  if (propositions.size() > 64) {
    return absl::InvalidArgumentError(
        absl::StrCat(propositions.size(), " propositions; a mission may have at most 64"));
  }
  Labeling labeling;
  labeling.proposition_nodes.resize(propositions.size());
  for (size_t i = 0; i < propositions.size(); ++i) {
    const Proposition& p = propositions[i];
    const PropositionForm& form = FormOf(p.kind);
    std::optional<EntityIndex> e = graph.FindEntity(form.entity_kind, p.entity_id);
    const bool was_removed = !e && p.kind == PropositionKind::kReachObject && graph.WasRemoved(p.entity_id);
    if (was_removed && removed == RemovedObjects::kHoldNowhere) continue;
    if (!e) {
      return absl::NotFoundError(absl::StrCat("proposition ", i, " '", FormatProposition(p), "': scene '", graph.name(),
                                              "' has no ", EntityKindName(form.entity_kind), " with id ", p.entity_id,
                                              was_removed ? " (a scene update removed it)" : ""));
    }
    if (p.kind == PropositionKind::kReachObject) {
      const double d =
          (p.reach_distance && *p.reach_distance >= 0) ? *p.reach_distance : graph.default_reach_distance();
      if (!std::isfinite(d)) {
        return absl::InvalidArgumentError(
            absl::StrCat("proposition ", i, " '", FormatProposition(p), "': reach distance is not finite"));
      }
      labeling.proposition_nodes[i] = ReachNodes(graph, *e, d);
    } else {
      const auto members = graph.members(*e);
      labeling.proposition_nodes[i].assign(members.begin(), members.end());
    }
  }
  // Masks per node, then distinct masks in order of first occurrence.
  const size_t n = graph.num_nodes();
  std::vector<uint64_t> mask(n, 0);
  for (size_t i = 0; i < propositions.size(); ++i) {
    const uint64_t bit = uint64_t{1} << i;
    for (NodeIndex v : labeling.proposition_nodes[i]) mask[v] |= bit;
  }
  labeling.node_label.resize(n);
  absl::flat_hash_map<uint64_t, uint32_t> label_of_mask;
  uint64_t last_mask = 0;
  uint32_t last_label = UINT32_MAX;
  for (size_t v = 0; v < n; ++v) {
    if (last_label == UINT32_MAX || mask[v] != last_mask) {  // neighbouring cells mostly share a mask
      auto [it, inserted] = label_of_mask.try_emplace(mask[v], static_cast<uint32_t>(labeling.label_mask.size()));
      if (inserted) labeling.label_mask.push_back(mask[v]);
      last_mask = mask[v];
      last_label = it->second;
    }
    labeling.node_label[v] = last_label;
  }
  std::vector<uint32_t> offsets(labeling.label_mask.size() + 1, 0);
  for (uint32_t l : labeling.node_label) ++offsets[l + 1];
  for (size_t k = 1; k < offsets.size(); ++k) offsets[k] += offsets[k - 1];
  labeling.label_node_offsets = offsets;
  labeling.label_nodes.resize(n);
  for (size_t v = 0; v < n; ++v) labeling.label_nodes[offsets[labeling.node_label[v]]++] = static_cast<NodeIndex>(v);
  return labeling;
}

absl::StatusOr<Labeling> ComputeLabeling(const SceneGraph& graph, std::span<const std::string> propositions,
                                         RemovedObjects removed) {
  std::vector<Proposition> parsed;
  parsed.reserve(propositions.size());
  for (const std::string& text : propositions) {
    SGPLAN_ASSIGN_OR_RETURN(Proposition p, ParseProposition(text));
    parsed.push_back(p);
  }
  return ComputeLabeling(graph, std::span<const Proposition>(parsed), removed);
}

}  // namespace sgplan::scene
