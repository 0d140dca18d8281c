// Planning one mission on one scene: builds the hierarchical product domain (object, room and floor levels),
// h_LTL and h_LLM from a scene graph, its labeling, the mission DFA and an optional LLM guide table, then runs
// AMRA* per request and streams improved paths as scene-level waypoints. Precomputation (distance fields, h_LTL's
// per-state fields) happens in Create() and is reported; infeasible requests come back with a reason a user can
// act on.
//
// With precompute_fields (the default) every field is built in Create() and Plan() only reads the planner, so
// concurrent Plan() calls are safe; without it fields are filled in lazily and one Plan() may run at a time.
// The room and floor levels' fields are built only where a plan may search: when h_LTL's per-state tables are exact
// on every automaton state the initial one reaches, each plan from such a state is a walk down them, and the
// planner leaves those levels out (a search it still runs, e.g. with walk_cost_to_go off, uses the object level
// alone, as a planner inheriting its lower bounds does). A lazy planner keeps them: unused, they cost nothing.
#ifndef SGPLAN_CORE_PLAN_MISSION_PLANNER_H_
#define SGPLAN_CORE_PLAN_MISSION_PLANNER_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "core/common/interrupt.h"
#include "core/guide/guide_table.h"
#include "core/ltl/dfa.h"
#include "core/plan/automaton_table.h"
#include "core/plan/dijkstra_oracle.h"
#include "core/plan/distance_fields.h"
#include "core/plan/llm_heuristic.h"
#include "core/plan/ltl_heuristic.h"
#include "core/plan/path_validator.h"
#include "core/plan/planner_config.h"
#include "core/plan/product_graph.h"
#include "core/scene/labeling.h"
#include "core/scene/scene_graph.h"
#include "core/search/search_options.h"
#include "core/search/search_outcome.h"
#include "core/search/search_tables.h"

namespace sgplan::search {
class AmraStar;
}  // namespace sgplan::search

namespace sgplan::plan {

class MissionPlanner;

struct MissionPlannerOptions {
  LabelDistance label_distance = LabelDistance::kPerProposition;
  bool object_level = true;
  bool room_level = true;
  bool floor_level = true;
  // Memory for the room and floor levels' distance fields (|V| * DistanceFields::FieldBytesPerNode() each, those
  // not already built for the propositions): all of them when they fit, else none, and those levels are left out.
  size_t level_fields_max_bytes = size_t{128} << 20;
  // Compute every distance field in Create() (on up to `field_threads` threads) rather than on first use, so no
  // Plan() pays for one inside its search.
  bool precompute_fields = true;
  int field_threads = 2;
  // h_LTL's per-automaton-state fields (on by default; off = the paper's label abstraction alone).
  LtlHeuristicOptions ltl;
  // When set, a Create() that stops or fails once it has begun building leaves the half-built planner here
  // instead of freeing it (and joining its field threads) before it returns: a caller that holds something for
  // the precomputation (a server's plan slot) gives that back first and destroys this after. Create()'s stop must
  // outlive it.
  std::unique_ptr<MissionPlanner>* keep_unfinished = nullptr;
  // Distance fields shared with the other missions on the same scene (may be null; one cache per scene; it must
  // outlive the planner and be destroyed with its scene). Fields found there are shared, new ones added.
  SceneFieldCache* scene_cache = nullptr;
  // h_LTL of a planner of the same mission on an earlier version of the scene whose every edge costs at most what
  // it costs on this one (scene::SceneEdits::CostsAtLeast): still a consistent lower bound here, so it is used as
  // is and Create() computes no distance field and no h_LTL — a replan right after a door closes starts at once.
  // Without fields there are no hierarchy levels (their jumps would cost the old distances); the cost-to-go walk
  // still proves what it finds by h(start), and where the old bounds are no longer exact the search takes over.
  std::shared_ptr<LtlHeuristic> lower_bounds;
};

struct PlanOptions {
  PlannerConfig config = PlannerConfig::kAll;
  // The search's weight schedule (search_options.h): 10 -> 2 -> 1 by default.
  double w1 = search::kDefaultWeight, w2 = search::kDefaultWeight, w1_decay = search::kDefaultWeightDecay,
         w2_decay = search::kDefaultWeightDecay;
  uint64_t max_expansions = 0;  // 0 = no cap; reached, the search ends TIME_LIMIT
  // Where h_LTL is exact from the start (its per-state tables cover every state on the way), the optimum is a walk
  // down its gradient, proven by h(start), with no search (cost_to_go_walk.h); off: always search (to measure it).
  bool walk_cost_to_go = true;
  // When set, Plan() leaves the search's tables here instead of freeing them before it returns: a caller that
  // holds something for the search (a server's plan slot) gives that back first and frees them after.
  search::SearchTables* keep_tables = nullptr;
};

struct Waypoint {
  scene::NodeIndex node = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  uint64_t floor_id = 0;  // 0 when the node has no floor
  uint64_t room_id = 0;   // 0 when the node is in no room
  uint32_t automaton_state = 0;
};

struct PlanUpdate {
  uint32_t iteration = 0;
  double cost = 0.0;
  double bound = 0.0;         // proven: cost <= bound * optimum
  double elapsed_s = 0.0;     // search time since Plan() started
  search::SearchStats stats;  // expansions per queue ([0] anchor), ...
  std::vector<std::string> queue_names;
  std::vector<Waypoint> path;
  std::vector<uint64_t> entities_entered;  // ids of rooms, floors entered and objects reached, in order
};

struct PlanOutcome {
  search::SearchStatus status = search::SearchStatus::kInfeasible;
  std::string reason;  // for INFEASIBLE: why, and how far the search got
  bool has_solution = false;
  PlanUpdate best;  // the last solution when has_solution
  search::SearchStats stats;
  double fields_seconds = 0.0;  // distance fields computed during this request
};

struct PreprocessStats {
  double seconds = 0.0;         // Create(): tables, proposition fields, h_LTL
  size_t fields_computed = 0;   // so far (lazy jump fields included)
  double fields_seconds = 0.0;  // so far
  // Create()'s phases (wall time): graph copy and automaton table; distance fields computed up front; h_LTL
  // (its label-distance columns and label abstraction; its per-state fields); h_LLM's table.
  double tables_seconds = 0.0;
  double create_fields_seconds = 0.0;
  double ltl_seconds = 0.0;
  double ltl_product_seconds = 0.0;
  double llm_seconds = 0.0;
  size_t memory_bytes = 0;  // fields + heuristic tables
  size_t active_labels = 0;
  size_t fields_from_cache = 0;         // of fields_computed: copied from the scene cache
  bool inherited_lower_bounds = false;  // h_LTL came from MissionPlannerOptions::lower_bounds
  // Room and floor fields left out with their levels: over MissionPlannerOptions::level_fields_max_bytes.
  size_t level_fields_left_out = 0;
  // h_LTL's per-state fields built: one per cost class of the automaton states reached (AutomatonTable::cost_class).
  size_t ltl_product_fields = 0;
};

class MissionPlanner {
 public:
  // `dfa` must be over the labeling's propositions in the same order; `guide` (may be null) is keyed by room id and
  // the DFA's state numbers. All references must outlive the planner. `stop` (may be null) ends the
  // precomputation (on every field thread, within about a millisecond) with CancelledError /
  // DeadlineExceededError naming how far it got; a stopped build's last field threads poll it until the
  // half-built planner is destroyed (options.keep_unfinished), so it must outlive that.
  static absl::StatusOr<std::unique_ptr<MissionPlanner>> Create(const scene::SceneGraph& scene,
                                                                const scene::Labeling& labeling,
                                                                std::vector<std::string> propositions,
                                                                const ltl::Dfa& dfa, const guide::GuideTable* guide,
                                                                const MissionPlannerOptions& options = {},
                                                                const common::Interrupt* stop = nullptr);

  // Plans from a node. Errors (absl::Status) are for bad requests; an unsolvable one is an INFEASIBLE outcome
  // with a reason. `on_update` (may be empty) fires on every improved solution. `stop` (may be null) is the
  // request's one stop condition — its time limit, its caller's deadline, its cancellation — for the walk, the
  // search (TIME_LIMIT or CANCELLED with the best path so far) and fields computed lazily inside it.
  absl::StatusOr<PlanOutcome> Plan(scene::NodeIndex start, const PlanOptions& options,
                                   const std::function<void(const PlanUpdate&)>& on_update,
                                   const common::Interrupt* stop = nullptr);
  // The rest of a mission part-way done: from `start` in automaton `state` (the state with start's label read, as
  // a Waypoint reports it). InvalidArgument for a state the automaton lacks; a violated state is INFEASIBLE.
  absl::StatusOr<PlanOutcome> PlanFrom(scene::NodeIndex start, uint32_t state, const PlanOptions& options,
                                       const std::function<void(const PlanUpdate&)>& on_update,
                                       const common::Interrupt* stop = nullptr);

  PreprocessStats preprocess_stats() const;
  const ProductGraph& graph() const { return graph_; }
  const AutomatonTable& automaton() const { return automaton_; }
  const LtlHeuristic& ltl_heuristic() const { return *ltl_; }
  // For MissionPlannerOptions::lower_bounds of a planner on a later scene version (shared: it only reads).
  std::shared_ptr<LtlHeuristic> shared_ltl_heuristic() const { return ltl_; }
  // Plain Dijkstra on V × Q from `start`, for checks.
  OracleResult SolveWithOracle(scene::NodeIndex start) const { return SolveWithDijkstra(graph_, automaton_, start); }
  OracleResult SolveWithOracleFrom(scene::NodeIndex start, uint32_t state) const {
    return SolveWithDijkstraFrom(graph_, automaton_, start, state);
  }
  // Inputs for ValidatePath built from the scene's CSR, the labeling and the DFA itself.
  ValidatorInputs Validator() const;

 private:
  MissionPlanner(const scene::SceneGraph& scene, const scene::Labeling& labeling, const ltl::Dfa& dfa)
      : scene_(scene), labeling_(labeling), dfa_(dfa) {}
  // Create()'s phases, in order (on an error Create() hands the planner, as far as it got, to keep_unfinished).
  absl::Status BuildTables();
  absl::StatusOr<std::vector<scene::EntityIndex>> AddFieldSources();
  absl::StatusOr<std::vector<scene::EntityIndex>> AddObjectTargets();
  struct LevelTargetSets {
    std::vector<std::vector<uint32_t>> rooms, floors;  // each sorted
  };
  LevelTargetSets RoomAndFloorSets(const std::vector<scene::EntityIndex>& target_rooms) const;
  void AddRoomAndFloorTargets(const std::vector<scene::EntityIndex>& target_rooms);
  absl::Status PrecomputeFields(const common::Interrupt& create_stop, const common::Interrupt* stop_ptr);
  absl::Status BuildLtlHeuristic(const common::Interrupt* stop_ptr);
  // Instead of AddFieldSources() .. BuildLtlHeuristic(): options_.lower_bounds, checked against the automaton.
  absl::Status InheritLowerBounds();
  void BuildLlmHeuristic(const guide::GuideTable* guide);
  PlanUpdate MakeUpdate(class ProductDomain& domain, const search::SearchSolution& solution,
                        const std::vector<search::QueueSpec>& queues) const;
  // The optimum as a walk down h_LTL's exact tables (cost_to_go_walk.h) into *outcome; false where they are not
  // exact along the way (the caller then searches).
  // Plan() and PlanFrom() once the start state is known not to violate the mission: a walk, else a search.
  absl::StatusOr<PlanOutcome> PlanFromState(scene::NodeIndex start, uint32_t q0, const PlanOptions& options,
                                            const std::function<void(const PlanUpdate&)>& on_update,
                                            const common::Interrupt* stop);
  // AMRA* over `domain` from `start_state` into *outcome (with the reason when infeasible).
  absl::Status Search(class ProductDomain& domain, search::StateId start_state, scene::NodeIndex start,
                      const PlanOptions& options, const std::function<void(const PlanUpdate&)>& on_update,
                      const common::Interrupt* stop, std::chrono::steady_clock::time_point plan_start,
                      PlanOutcome* outcome) const;
  bool WalkPlan(class ProductDomain& domain, search::StateId start, uint64_t max_steps, const common::Interrupt* stop,
                PlanOutcome* outcome) const;
  std::string InfeasibleReason(const search::AmraStar& amra, const class ProductDomain& domain,
                               scene::NodeIndex start) const;

  const scene::SceneGraph& scene_;
  const scene::Labeling& labeling_;
  const ltl::Dfa& dfa_;
  std::vector<std::string> propositions_;
  MissionPlannerOptions options_;
  ProductGraph graph_;
  AutomatonTable automaton_;
  std::unique_ptr<DistanceFields> fields_;
  std::vector<int> proposition_fields_;
  std::shared_ptr<LtlHeuristic> ltl_;
  std::vector<int32_t> node_room_ordinal_;  // per node: index into scene.rooms(), -1 none
  std::unique_ptr<LlmHeuristic> llm_;
  std::vector<int> object_targets_, room_targets_, floor_targets_;
  size_t level_fields_left_out_ = 0;  // room and floor fields not built: over options_.level_fields_max_bytes
  std::vector<uint8_t> object_member_;
  // h_LTL's tables are exact on every reachable state by construction: a plan walks down them, and a search it
  // still runs has an exact h and needs no hierarchy level (whose fields stay unbuilt).
  bool exact_tables_ = false;
  double preprocess_seconds_ = 0.0;
  double tables_seconds_ = 0.0, create_fields_seconds_ = 0.0, ltl_seconds_ = 0.0, llm_seconds_ = 0.0;
};

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_MISSION_PLANNER_H_
