#include "server/scene_versions.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/common/status_macros.h"
#include "core/scene/attribute_hierarchy.h"
#include "server/scene_changes.h"

namespace sgplan::server {
namespace {

namespace v1 = sgplan::v1;

bool NamesAnObject(const MissionEntry& mission) {
  return std::any_of(mission.propositions.begin(), mission.propositions.end(),
                     [](const std::string& p) { return absl::StartsWith(p, "reach("); });
}

// The mission's labels on the next version: recomputed where objects moved, came or went (a removed object's
// reach holds nowhere), else as they were. Whether they changed goes to `changed`.
absl::StatusOr<scene::Labeling> CarriedLabels(const MissionEntry& previous, const SceneEntry& current,
                                              const SceneEntry& next, bool& changed) {
  changed = false;
  const bool same_objects =
      current.edits == nullptr ? !next.edits->HasObjectEdits() : current.edits->SameObjectsAs(*next.edits);
  if (same_objects || !NamesAnObject(previous)) return previous.labeling;
  SGPLAN_ASSIGN_OR_RETURN(scene::Labeling labeling, scene::ComputeLabeling(*next.graph, previous.propositions,
                                                                           scene::RemovedObjects::kHoldNowhere));
  changed = labeling.proposition_nodes != previous.labeling.proposition_nodes;
  return labeling;
}

// Whether the automaton reads every label mask of `labeling` as it was built to (a listed alphabet sends masks it
// does not list to a rejecting sink).
bool AutomatonCovers(const ltl::Dfa& dfa, const scene::Labeling& labeling) {
  if (dfa.alphabet().full) return true;
  const std::vector<uint64_t>& listed = dfa.alphabet().listed;
  return std::all_of(labeling.label_mask.begin(), labeling.label_mask.end(),
                     [&](uint64_t mask) { return std::find(listed.begin(), listed.end(), mask) != listed.end(); });
}

// The mission on the next version, with no planners yet. They start from the previous planners' h_LTL where the
// labels are the same and the new version's edits make every edge cost at least what it did there. An automaton
// over a listed alphabet that the new labels outgrow is compiled again (then without the old guide, whose state
// numbers were the old automaton's); null when that fails (the mission names an object the update removed).
std::shared_ptr<MissionEntry> CarriedMission(const MissionEntry& previous, const SceneEntry& current,
                                             const SceneEntry& next) {
  bool relabeled = false;
  absl::StatusOr<scene::Labeling> labeling = CarriedLabels(previous, current, next, relabeled);
  if (!labeling.ok()) return nullptr;
  if (relabeled && !AutomatonCovers(previous.dfa, *labeling)) {
    MissionSpec spec;
    spec.field = "mission";
    spec.formula = previous.reply.formula_infix();
    spec.mission_id = previous.mission_id;
    absl::StatusOr<std::shared_ptr<MissionEntry>> recompiled = CompileMissionForScene(next, spec);
    return recompiled.ok() ? *std::move(recompiled) : nullptr;
  }
  auto mission = std::make_shared<MissionEntry>();
  mission->mission_id = previous.mission_id;
  mission->propositions = previous.propositions;
  mission->dfa = previous.dfa;
  mission->labeling = *std::move(labeling);
  mission->reply = previous.reply;
  mission->planners.SetGuide(previous.planners.guide());
  if (relabeled) return mission;
  PlannerPool::LowerBounds bounds = previous.planners.LowerBoundsFor(current.edits);
  if (bounds.heuristic != nullptr && (bounds.base_edits == nullptr || next.edits->CostsAtLeast(*bounds.base_edits))) {
    mission->planners.InheritLowerBounds(std::move(bounds));
  }
  return mission;
}

std::shared_ptr<SceneEntry> MakeVersion(const SceneEntry& current, scene::SceneEdits edits, v1::SceneUpdate update,
                                        PlannerMemory* memory) {
  const absl::Time start = absl::Now();
  scene::EditTotals totals;
  scene::SceneGraph graph = scene::ApplySceneEdits(*current.loaded, edits, &totals);
  auto next = std::make_shared<SceneEntry>();
  next->scene_id = current.scene_id;
  next->source_key = current.source_key;
  next->digest = SceneVersionDigest(current.loaded_digest, edits);
  next->hierarchy = scene::BuildAttributeHierarchy(graph);
  next->memory_bytes = graph.MemoryBytes() + current.loaded->MemoryBytes();
  next->graph = std::make_shared<const scene::SceneGraph>(std::move(graph));
  next->loaded = current.loaded;
  next->loaded_digest = current.loaded_digest;
  next->edits = std::make_shared<const scene::SceneEdits>(std::move(edits));
  next->version = current.version + 1;
  next->load_seconds = absl::ToDoubleSeconds(absl::Now() - start);
  next->missions = std::make_shared<MissionStore>(memory, current.scene_id);
  for (const auto& mission : current.missions->All()) {
    if (std::shared_ptr<MissionEntry> carried = CarriedMission(*mission, current, *next)) {
      next->missions->Put(std::move(carried));
    }
  }
  update.set_version(next->version);
  update.set_digest(next->digest);
  update.set_nodes_blocked(totals.nodes_blocked);
  update.set_edges_removed(totals.edges_removed);
  update.set_edges_scaled(totals.edges_scaled);
  next->updates = current.updates;
  next->updates.push_back(std::make_shared<const v1::SceneUpdate>(std::move(update)));
  return next;
}

scene::SceneEdits EditsOf(const SceneEntry& entry) {
  return entry.edits != nullptr ? *entry.edits : scene::SceneEdits(entry.loaded->num_nodes());
}

}  // namespace

absl::StatusOr<std::shared_ptr<SceneEntry>> NextSceneVersion(const SceneEntry& current,
                                                             const v1::UpdateSceneRequest& request,
                                                             PlannerMemory* memory) {
  scene::SceneEdits edits = EditsOf(current);
  SGPLAN_RETURN_IF_ERROR(AddSceneChanges(*current.loaded, request.changes(), edits));
  v1::SceneUpdate update;
  *update.mutable_changes() = request.changes();
  update.set_note(request.note());
  update.set_applied_unix_s(absl::ToDoubleSeconds(absl::Now() - absl::UnixEpoch()));
  return MakeVersion(current, std::move(edits), std::move(update), memory);
}

absl::StatusOr<std::shared_ptr<SceneEntry>> ReplaySceneUpdate(const SceneEntry& current, const v1::SceneUpdate& update,
                                                              PlannerMemory* memory) {
  scene::SceneEdits edits = EditsOf(current);
  SGPLAN_RETURN_IF_ERROR(AddSceneChanges(*current.loaded, update.changes(), edits));
  std::shared_ptr<SceneEntry> next = MakeVersion(current, std::move(edits), update, memory);
  if (next->digest != update.digest() || next->version != update.version()) {
    return absl::InternalError(absl::StrCat("scene '", current.scene_id, "': replaying update ", update.version(),
                                            " gave digest ", next->digest, " at version ", next->version,
                                            ", not the recorded ", update.digest()));
  }
  return next;
}

}  // namespace sgplan::server
