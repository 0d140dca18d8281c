#include "server/scene_versions.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "core/common/status_macros.h"
#include "core/scene/attribute_hierarchy.h"
#include "server/scene_changes.h"

namespace sgplan::server {
namespace {

namespace v1 = sgplan::v1;

// The mission as compiled for the previous version, with no planners yet; they start from the previous
// planners' h_LTL where the new version's edits make every edge cost at least what it did there.
std::shared_ptr<MissionEntry> CarriedMission(const MissionEntry& previous, const SceneEntry& current,
                                             const scene::SceneEdits& next_edits) {
  auto mission = std::make_shared<MissionEntry>();
  mission->mission_id = previous.mission_id;
  mission->propositions = previous.propositions;
  mission->dfa = previous.dfa;
  mission->labeling = previous.labeling;
  mission->reply = previous.reply;
  mission->planners.SetGuide(previous.planners.guide());
  PlannerPool::LowerBounds bounds = previous.planners.LowerBoundsFor(current.edits);
  if (bounds.heuristic != nullptr && (bounds.base_edits == nullptr || next_edits.CostsAtLeast(*bounds.base_edits))) {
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
    next->missions->Put(CarriedMission(*mission, current, *next->edits));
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
