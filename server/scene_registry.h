// The service's loaded scenes: shared read-only by concurrent calls (shared_ptr<const>), bounded by a
// memory budget with least-recently-used eviction, and with loads of the same source deduplicated (a second
// request for a source that is loading waits for the first and shares its result).
#ifndef SGPLAN_SERVER_SCENE_REGISTRY_H_
#define SGPLAN_SERVER_SCENE_REGISTRY_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/common/interrupt.h"
#include "core/scene/attribute_hierarchy.h"
#include "core/scene/scene_edits.h"
#include "core/scene/scene_graph.h"
#include "server/mission_store.h"

namespace sgplan::server {

// One loaded scene. Immutable except for its mission store, which is internally synchronised.
struct SceneEntry {
  std::string scene_id;
  std::string source_key;  // what deduplicates loads: canonical path + import options, or "inline:<digest>"
  std::string digest;      // SHA-256 of the graph's content
  std::shared_ptr<const scene::SceneGraph> graph;
  scene::AttributeHierarchy hierarchy;
  double load_seconds = 0;
  size_t memory_bytes = 0;
  std::shared_ptr<MissionStore> missions = std::make_shared<MissionStore>();
  // UpdateScene (scene_versions.h): 0 as loaded, +1 per update; the graph as loaded, which every version is made
  // from (the same as `graph` at version 0); the edits that make this version of it (null at version 0); the
  // updates applied, oldest first (shared by the versions: a new one copies pointers, not every change so far).
  uint64_t version = 0;
  std::string loaded_digest;
  std::shared_ptr<const scene::SceneGraph> loaded;
  std::shared_ptr<const scene::SceneEdits> edits;
  std::vector<std::shared_ptr<const sgplan::v1::SceneUpdate>> updates;
};

class SceneRegistry {
 public:
  using Loader = std::function<absl::StatusOr<scene::SceneGraph>()>;

  // `planners` (may be null) accounts the planners of every scene's missions.
  explicit SceneRegistry(size_t memory_budget_bytes, PlannerMemory* planners = nullptr)
      : memory_budget_bytes_(memory_budget_bytes), planners_(planners) {}

  // Loads (or reuses) the scene for `source_key` under `scene_id` ("" = derive one from the source).
  // A scene id already bound to a different source is ALREADY_EXISTS. `source_key` empty means the
  // source cannot be deduplicated before loading (inline scenes: deduplicated by digest afterwards).
  // `stop` (may be null) is the caller's own interrupt: a call waiting for another's load of the same source
  // gives up when it fires (CANCELLED / DEADLINE_EXCEEDED), the other's load runs on.
  absl::StatusOr<std::shared_ptr<const SceneEntry>> Load(const std::string& scene_id, const std::string& source_key,
                                                         const Loader& loader, const common::Interrupt* stop = nullptr);
  // NOT_FOUND naming the id (and saying when it was evicted).
  absl::StatusOr<std::shared_ptr<const SceneEntry>> Get(const std::string& scene_id);
  std::vector<std::shared_ptr<const SceneEntry>> List() const;
  bool Delete(const std::string& scene_id);
  // Puts `next`, the next version of `current` (an entry Get or Load answered), in its place: ABORTED when another
  // update replaced `current` first, NOT_FOUND when it was deleted or evicted meanwhile. Plans holding `current`
  // run on with it; it is freed when the last lets go.
  absl::Status Replace(const SceneEntry& current, std::shared_ptr<SceneEntry> next);
  PlannerMemory* planner_memory() const { return planners_; }
  size_t memory_bytes() const;

 private:
  struct InFlight;
  // Waits for `flight` unless `stop` fires first; its status then.
  static absl::Status AwaitFlight(InFlight& flight, const common::Interrupt* stop);
  // Load's steps: the first two under Load's lock, the last two take the lock themselves.
  std::optional<absl::StatusOr<std::shared_ptr<const SceneEntry>>> FindLoaded(const std::string& scene_id,
                                                                              const std::string& source_key)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  std::shared_ptr<InFlight> JoinOrStartFlight(const std::string& source_key, bool* leader)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  std::shared_ptr<SceneEntry> NewEntry(const std::string& scene_id, const std::string& source_key,
                                       scene::SceneGraph&& graph, absl::Time start) const;
  absl::StatusOr<std::shared_ptr<const SceneEntry>> InsertLoaded(std::shared_ptr<SceneEntry> entry)
      ABSL_LOCKS_EXCLUDED(mutex_);
  void FinishFlight(const std::string& source_key, InFlight& flight,
                    const absl::StatusOr<std::shared_ptr<const SceneEntry>>& result) ABSL_LOCKS_EXCLUDED(mutex_);

  std::shared_ptr<const SceneEntry> Insert(std::shared_ptr<SceneEntry> entry) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void EvictOverBudget(const std::string& keep) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  void Touch(const std::string& scene_id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  const size_t memory_budget_bytes_;
  PlannerMemory* const planners_;
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<std::string, std::shared_ptr<SceneEntry>> scenes_ ABSL_GUARDED_BY(mutex_);
  absl::flat_hash_map<std::string, uint64_t> last_use_ ABSL_GUARDED_BY(mutex_);
  absl::flat_hash_map<std::string, std::shared_ptr<InFlight>> loading_ ABSL_GUARDED_BY(mutex_);
  absl::flat_hash_map<std::string, std::string> evicted_ ABSL_GUARDED_BY(mutex_);  // id -> why
  uint64_t clock_ ABSL_GUARDED_BY(mutex_) = 0;
};

// SHA-256 over the graph's nodes, edges and entities (hex).
std::string SceneDigest(const scene::SceneGraph& graph);
// The digest of a scene version: the loaded graph's digest when the edits change nothing, else a SHA-256 over
// that digest and the edits in their canonical order (hex). The version's graph is a function of the two, so this
// names it as SceneDigest would, without hashing every node and edge again on each update.
std::string SceneVersionDigest(const std::string& loaded_digest, const scene::SceneEdits& edits);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SCENE_REGISTRY_H_
