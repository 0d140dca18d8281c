// The compiled missions of one scene (and their LLM guides), kept so that Plan, GenerateGuidance,
// ValidatePath and RenderPlan can refer to them by id. Entries are immutable once stored; the store is
// internally synchronised. Under the service's planner memory budget a mission no call is using may be dropped,
// least recently used first; its id then answers NOT_FOUND saying so, until it is compiled again. A mission a
// call holds cannot be dropped; the call's hold enforces the budget again when it goes.
#ifndef SGPLAN_SERVER_MISSION_STORE_H_
#define SGPLAN_SERVER_MISSION_STORE_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "core/common/interrupt.h"
#include "core/guide/guide_table.h"
#include "core/ltl/atom_binding.h"
#include "core/ltl/dfa.h"
#include "core/ltl/syntax.h"
#include "core/plan/mission_planner.h"
#include "core/scene/labeling.h"
#include "core/scene/scene_edits.h"
#include "server/planner_memory.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// Planners for one mission, reused between calls: a MissionPlanner's precomputation (distance fields) is
// the expensive part, and one planner serves one plan at a time, so idle ones wait here. A call that finds none
// idle while another call is building the mission's tables waits for that build; where its h_LTL tables are exact,
// further planners share them and compute nothing (a fleet asking one mission at once builds it once). Setting new
// guidance drops the idle planners built with the old one. Attached to the service's PlannerMemory, its planners
// count in the planner budget, and idle ones may be freed from here when the service is over it.
class PlannerPool {
 public:
  // An h_LTL to start planners from on a later scene version (MissionPlannerOptions::lower_bounds), with the
  // edits of the version it was built on (null: the scene as loaded); valid there while the version's edits cost
  // at least as much (scene::SceneEdits::CostsAtLeast).
  struct LowerBounds {
    std::shared_ptr<plan::LtlHeuristic> heuristic;
    std::shared_ptr<const scene::SceneEdits> base_edits;
  };
  struct Lease {
    std::shared_ptr<const guide::GuideTable> guide;  // keeps the table the planner points to alive
    std::unique_ptr<plan::MissionPlanner> planner;
    bool built = false;           // by this Acquire (precomputation just ran), not taken from the idle ones
    PlannerMemory::InUse memory;  // counts the planner as in use while the lease holds it
  };
  PlannerPool();
  ~PlannerPool();
  PlannerPool(const PlannerPool&) = delete;
  PlannerPool& operator=(const PlannerPool&) = delete;

  // Accounts the planners in `memory` (null: unaccounted, the default), and the mission's own tables of
  // `mission_bytes` for as long as the pool lives; `owner` ("scene/mission") names them in the log, and `store`
  // (may be empty) may drop the mission `mission_id` to make room. Before the first Acquire.
  void Attach(PlannerMemory* memory, std::string owner, uint64_t mission_bytes, std::weak_ptr<MissionHolder> store = {},
              std::string mission_id = "");
  // The mission was used (looked up for a call): the last to be dropped.
  void Touch() const;
  // An idle planner, or a new one built for (scene, mission) with the current guidance. Building stops with
  // CancelledError / DeadlineExceededError when `stop` (may be null) fires; nothing half-built is kept, so the
  // next call builds again. A stopped or failed build is left in *unfinished (may be null: freed here) for the
  // caller to destroy once it has given back what it held for it; `stop` must outlive it.
  absl::StatusOr<Lease> Acquire(const scene::SceneGraph& scene, const struct MissionEntry& mission,
                                const common::Interrupt* stop = nullptr,
                                std::unique_ptr<plan::MissionPlanner>* unfinished = nullptr);
  void Release(Lease lease);
  // Full precomputations of this pool's planners running now (calls that find none idle wait for them).
  int builds_in_flight() const;
  void SetGuide(std::shared_ptr<const guide::GuideTable> guide);
  std::shared_ptr<const guide::GuideTable> guide() const;
  // Planners this pool builds start from `bounds` instead of precomputing, for as long as the pool lives; the
  // bounds count with the mission's tables.
  void InheritLowerBounds(LowerBounds bounds);
  // What the mission's next scene version may inherit: the h_LTL of this pool's newest fully precomputed planner
  // while a planner still holds it (built on `own_edits`, this pool's version's), else what this pool inherited.
  LowerBounds LowerBoundsFor(std::shared_ptr<const scene::SceneEdits> own_edits) const;

 private:
  class Idle;
  static constexpr size_t kMaxIdle = 4;
  std::shared_ptr<Idle> idle_;  // shared (weakly) with the PlannerMemory, which frees from it
  // A planner's own bytes: an h_LTL inherited from the last version (`counted_with_mission`, may be null) is shared
  // by the pool's planners and counted once, with the mission; any other counts in full.
  static uint64_t OwnBytes(const plan::MissionPlanner& planner, const plan::LtlHeuristic* counted_with_mission);
  absl::StatusOr<std::unique_ptr<plan::MissionPlanner>> Build(const scene::SceneGraph& scene,
                                                              const struct MissionEntry& mission,
                                                              const guide::GuideTable* guide,
                                                              plan::MissionPlannerOptions options,
                                                              const common::Interrupt* stop,
                                                              std::unique_ptr<plan::MissionPlanner>* unfinished);
  // The mission's own tables plus the h_LTL it inherited.
  uint64_t MissionBytes() const;

  PlannerMemory* memory_ = nullptr;
  std::string owner_;
  uint64_t mission_bytes_ = 0;  // the labeling, automaton and reply (MissionEntry::TablesBytes)
  PlannerMemory::InUse mission_tables_;
};

struct MissionEntry {
  std::string mission_id;
  std::vector<std::string> propositions;  // bit i of a label mask = propositions[i]
  ltl::Dfa dfa;
  scene::Labeling labeling;
  sgplan::v1::Mission reply;  // what CompileMission / TranslateMission answered
  mutable PlannerPool planners;

  // The labeling, automaton and reply (what the mission keeps besides its planners).
  uint64_t TablesBytes() const;
};

// What to compile: a formula text in a syntax, with aliases; `field` names it in errors.
struct MissionSpec {
  std::string field;
  std::string formula;
  ltl::Syntax syntax = ltl::Syntax::kInfix;
  ltl::AtomAliases aliases;
  std::string mission_id;  // "" = derived from the formula
  // The automaton's construction stops at this many states (0 = no limit) and when `stop` (may be null) fires.
  uint32_t max_states = 0;
  const common::Interrupt* stop = nullptr;
};

struct SceneEntry;
// Parses, binds the atoms to the scene (unknown ids are errors listing the closest ones), labels the scene
// for the mission's propositions and builds the minimal DFA (full alphabet up to 16 propositions, else
// over the scene's occurring labels). Over a limit: RESOURCE_EXHAUSTED; stopped: the Interrupt's status.
// The entry is not yet stored: the caller may add to its reply before MissionStore::Put.
absl::StatusOr<std::shared_ptr<MissionEntry>> CompileMissionForScene(const SceneEntry& scene, const MissionSpec& spec);

// Create with std::make_shared: the planner memory holds it weakly, to drop missions from it.
class MissionStore final : public MissionHolder, public std::enable_shared_from_this<MissionStore> {
 public:
  // `memory` (may be null) accounts the missions and their planners; `scene_id` names them in its log.
  explicit MissionStore(PlannerMemory* memory = nullptr, std::string scene_id = "")
      : memory_(memory), scene_id_(std::move(scene_id)) {}
  // Stores `mission` (replacing one of its id) and returns a hold on it, as Get does.
  std::shared_ptr<const MissionEntry> Put(std::shared_ptr<const MissionEntry> mission);
  // A hold on the mission: while any copy of it lives, the budget cannot drop the mission, so once the last copy
  // goes the budget is enforced again. NOT_FOUND naming the mission and the scene (and saying when it was dropped
  // to stay within the budget). Let go of holds with no lock of the store's or the planner memory's held.
  absl::StatusOr<std::shared_ptr<const MissionEntry>> Get(const std::string& mission_id,
                                                          const std::string& scene_id) const;
  std::vector<std::string> Ids() const;
  std::vector<std::shared_ptr<const MissionEntry>> All() const;
  bool DropIdleMission(const std::string& mission_id) override;

 private:
  // `mission` behind a hold whose last copy enforces the budget once it has let go (`mission` itself with no
  // planner memory).
  std::shared_ptr<const MissionEntry> Hold(std::shared_ptr<const MissionEntry> mission) const;

  // Ids of dropped missions remembered for their NOT_FOUND message; beyond this many the oldest are forgotten.
  static constexpr size_t kMaxDroppedIds = 1024;

  PlannerMemory* const memory_;
  const std::string scene_id_;
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<std::string, std::shared_ptr<const MissionEntry>> missions_ ABSL_GUARDED_BY(mutex_);
  std::vector<std::string> dropped_ ABSL_GUARDED_BY(mutex_);  // oldest first
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_MISSION_STORE_H_
