#include "core/plan/mission_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/common/interrupt.h"
#include "core/common/status_macros.h"
#include "core/ltl/remaining_mission.h"
#include "core/plan/cost_to_go_walk.h"
#include "core/plan/forbidden_exits.h"
#include "core/plan/product_domain.h"
#include "core/plan/unreachable_goals.h"
#include "core/search/amra_star.h"

namespace sgplan::plan {
namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Cost of one guide call: Euclidean distance between the entities' centres; nullopt when an id is unknown.
std::optional<double> CallCost(const scene::SceneGraph& scene, const guide::GuideCall& call) {
  const auto a = scene.FindEntity(static_cast<uint64_t>(call.first));
  const auto b = scene.FindEntity(static_cast<uint64_t>(call.second));
  if (!a || !b) return std::nullopt;
  return (scene.entity(*a).centre - scene.entity(*b).centre).norm();
}

// The automaton, the labeling and the mission must name the same number of propositions.
absl::Status CheckPropositionCounts(const ltl::Dfa& dfa, const scene::Labeling& labeling, size_t num_propositions) {
  if (dfa.propositions().size() != num_propositions) {
    return absl::InvalidArgumentError(absl::StrCat("the automaton has ", dfa.propositions().size(),
                                                   " propositions but the mission lists ", num_propositions));
  }
  if (labeling.proposition_nodes.size() != num_propositions) {
    return absl::InvalidArgumentError(absl::StrCat("the labeling has ", labeling.proposition_nodes.size(),
                                                   " propositions but the mission lists ", num_propositions));
  }
  return absl::OkStatus();
}

// [room ordinal * num_states + q]: the summed cost of the guide's calls for the room in state q; NaN where the
// table has no answered guide.
std::vector<double> GuideCosts(const scene::SceneGraph& scene, const guide::GuideTable& guide, uint32_t nq) {
  std::vector<double> cost(scene.rooms().size() * nq, std::numeric_limits<double>::quiet_NaN());
  for (size_t i = 0; i < scene.rooms().size(); ++i) {
    const uint64_t room_id = scene.entity(scene.rooms()[i]).id;
    for (uint32_t q = 0; q < nq; ++q) {
      const guide::Guide* gd = guide.Find(static_cast<int64_t>(room_id), static_cast<int32_t>(q));
      if (gd == nullptr || !gd->answered) continue;
      double sum = 0.0;
      for (const guide::GuideCall& call : gd->calls) sum += CallCost(scene, call).value_or(0.0);
      cost[i * nq + q] = sum;
    }
  }
  return cost;
}

}  // namespace

absl::StatusOr<std::unique_ptr<MissionPlanner>> MissionPlanner::Create(
    const scene::SceneGraph& scene, const scene::Labeling& labeling, std::vector<std::string> propositions,
    const ltl::Dfa& dfa, const guide::GuideTable* guide, const MissionPlannerOptions& options,
    const common::Interrupt* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const common::Interrupt never;
  const common::Interrupt& create_stop = stop != nullptr ? *stop : never;
  const common::Interrupt* stop_ptr = create_stop.enabled() ? &create_stop : nullptr;
  SGPLAN_RETURN_IF_ERROR(CheckPropositionCounts(dfa, labeling, propositions.size()));
  std::unique_ptr<MissionPlanner> p(new MissionPlanner(scene, labeling, dfa));
  // An early return below hands what was built so far to options.keep_unfinished, when set (else `p` frees it).
  struct HandBack {
    std::unique_ptr<MissionPlanner>& built;
    std::unique_ptr<MissionPlanner>* out;
    ~HandBack() {
      if (out != nullptr && built != nullptr) *out = std::move(built);
    }
  } hand_back{p, options.keep_unfinished};
  p->propositions_ = std::move(propositions);
  p->options_ = options;
  p->options_.keep_unfinished = nullptr;
  SGPLAN_RETURN_IF_ERROR(p->BuildTables());
  p->tables_seconds_ = Seconds(t0);
  if (p->options_.lower_bounds != nullptr) {
    SGPLAN_RETURN_IF_ERROR(p->InheritLowerBounds());
  } else {
    SGPLAN_ASSIGN_OR_RETURN(const std::vector<scene::EntityIndex> target_rooms, p->AddFieldSources());
    // A precomputing planner whose tables will be exact (known before any field) walks down them. It needs no
    // label abstraction, whose bound never exceeds an exact table, and so no distance field up front: they stay
    // lazy, for a search it may still run (where the tables make h exact). Fields it builds then go without
    // label stretches, which only a search's jumps read.
    const bool walks = p->options_.precompute_fields &&
                       LtlHeuristic::ExactByConstruction(p->automaton_, p->graph_.num_nodes(), p->options_.ltl);
    p->fields_->set_label_stretches(!walks);
    p->exact_tables_ = walks;
    if (walks) {
      p->options_.ltl.label_abstraction = false;
    } else {
      SGPLAN_RETURN_IF_ERROR(p->PrecomputeFields(create_stop, stop_ptr));
    }
    SGPLAN_RETURN_IF_ERROR(p->BuildLtlHeuristic(stop_ptr));
    // AMRA*'s room and floor levels serve a search only: where h_LTL's tables are exact on every reachable state,
    // each plan walks down them, and a search it still runs from a state with a table uses the anchor alone
    // (Search()). Lazy fields cost nothing unused, so a lazy planner keeps the levels.
    if (!p->options_.precompute_fields || !p->ltl_->ExactOnEveryReachableState()) {
      p->AddRoomAndFloorTargets(target_rooms);
      SGPLAN_RETURN_IF_ERROR(p->PrecomputeFields(create_stop, stop_ptr));
    }
  }
  p->BuildLlmHeuristic(guide);
  p->preprocess_seconds_ = Seconds(t0);
  return p;
}

// The product graph (the scene's CSR and the labeling) and the automaton table over the occurring labels.
absl::Status MissionPlanner::BuildTables() {
  ProductGraph& g = graph_;
  g.edge_offsets = scene_.edge_offsets();
  g.edge_targets = scene_.edge_targets();
  g.edge_costs = scene_.edge_costs();
  g.node_label = labeling_.node_label;
  g.num_labels = static_cast<uint32_t>(labeling_.num_labels());
  SGPLAN_RETURN_IF_ERROR(g.Validate());

  std::vector<uint8_t> accepting(dfa_.num_states());
  for (uint32_t q = 0; q < dfa_.num_states(); ++q) accepting[q] = dfa_.is_accepting(q) ? 1 : 0;
  SGPLAN_ASSIGN_OR_RETURN(automaton_,
                          MakeAutomatonTable(dfa_.num_states(), dfa_.initial_state(), accepting, labeling_.label_mask,
                                             [&dfa = dfa_](uint32_t q, uint64_t m) { return dfa.Next(q, m); }));
  // An initial state that is dead and not accepting is not an error of the request: Plan() reports it per start.
  return absl::OkStatus();
}

absl::Status MissionPlanner::InheritLowerBounds() {
  const LtlHeuristic& bounds = *options_.lower_bounds;
  if (bounds.num_states() != automaton_.num_states || bounds.num_nodes() != graph_.num_nodes()) {
    return absl::InvalidArgumentError(absl::StrCat("the inherited h_LTL is over ", bounds.num_nodes(), " nodes and ",
                                                   bounds.num_states(), " automaton states, the mission over ",
                                                   graph_.num_nodes(), " and ", automaton_.num_states));
  }
  fields_ = std::make_unique<DistanceFields>(graph_);  // none: no hierarchy levels
  ltl_ = options_.lower_bounds;
  return absl::OkStatus();
}

// The distance-field sources: one per proposition, which are also the object level's targets. Returns the rooms
// the mission enters or holds its objects in, for AddRoomAndFloorTargets.
absl::StatusOr<std::vector<scene::EntityIndex>> MissionPlanner::AddFieldSources() {
  fields_ = std::make_unique<DistanceFields>(graph_);
  if (options_.scene_cache != nullptr) {
    SGPLAN_RETURN_IF_ERROR(options_.scene_cache->Bind(graph_));
    fields_->set_cache(options_.scene_cache);
  }
  for (const auto& nodes : labeling_.proposition_nodes) proposition_fields_.push_back(fields_->AddSource(nodes));
  return AddObjectTargets();
}

// Object targets: the fields of the mission's reach propositions, with their nodes in object_member_. Returns the
// rooms the mission enters or holds its objects, sorted and distinct.
absl::StatusOr<std::vector<scene::EntityIndex>> MissionPlanner::AddObjectTargets() {
  std::vector<scene::EntityIndex> target_rooms;
  object_member_.assign(scene_.num_nodes(), 0);
  for (size_t i = 0; i < propositions_.size(); ++i) {
    SGPLAN_ASSIGN_OR_RETURN(auto prop, scene::ParseProposition(propositions_[i]));
    const bool reach = prop.kind == scene::PropositionKind::kReachObject;
    if (reach && scene_.WasRemoved(prop.entity_id)) {
      object_targets_.push_back(proposition_fields_[i]);  // holds nowhere (labeling.h): the search says infeasible
      continue;
    }
    SGPLAN_ASSIGN_OR_RETURN(auto e, scene_.GetEntity(prop.entity_id));
    if (reach) {
      object_targets_.push_back(proposition_fields_[i]);
      for (scene::NodeIndex v : labeling_.proposition_nodes[i]) object_member_[v] = 1;
      const scene::EntityIndex room = scene_.entity(e).parent;
      if (room != scene::kNoEntity && scene_.entity(room).kind == scene::EntityKind::kRoom) {
        target_rooms.push_back(room);
      }
    } else if (prop.kind == scene::PropositionKind::kEnterRoom) {
      target_rooms.push_back(e);
    }
  }
  std::sort(target_rooms.begin(), target_rooms.end());
  target_rooms.erase(std::unique(target_rooms.begin(), target_rooms.end()), target_rooms.end());
  return target_rooms;
}

// The node sets of the room level's targets (the members of each target room) and, on a scene of several floors,
// the floor level's (the members of their floors), each sorted; only for the levels the options ask for.
MissionPlanner::LevelTargetSets MissionPlanner::RoomAndFloorSets(
    const std::vector<scene::EntityIndex>& target_rooms) const {
  LevelTargetSets sets;
  auto& [rooms, floors] = sets;
  std::vector<scene::EntityIndex> target_floors;
  for (scene::EntityIndex r : target_rooms) {
    const auto members = scene_.members(r);
    if (members.empty()) continue;
    if (options_.room_level) rooms.emplace_back(members.begin(), members.end());
    if (scene_.entity(r).parent != scene::kNoEntity) target_floors.push_back(scene_.entity(r).parent);
  }
  std::sort(target_floors.begin(), target_floors.end());
  target_floors.erase(std::unique(target_floors.begin(), target_floors.end()), target_floors.end());
  if (options_.floor_level && scene_.floors().size() > 1) {
    for (scene::EntityIndex f : target_floors) {
      const auto members = scene_.members(f);
      if (!members.empty()) floors.emplace_back(members.begin(), members.end());
    }
  }
  for (auto* level : {&rooms, &floors}) {
    for (auto& set : *level) std::sort(set.begin(), set.end());
  }
  return sets;
}

// Room and floor targets. Their fields serve those levels' jumps alone, which shorten a search's way to its first
// path where h is loose. All of them are registered when the fields not registered yet fit
// options_.level_fields_max_bytes, else none: on large buildings they cost more than they save (docs/benchmarks.md,
// "Room and floor levels within a memory budget").
void MissionPlanner::AddRoomAndFloorTargets(const std::vector<scene::EntityIndex>& target_rooms) {
  auto [rooms, floors] = RoomAndFloorSets(target_rooms);
  std::vector<const std::vector<uint32_t>*> unregistered;
  for (const auto* level : {&rooms, &floors}) {
    for (const auto& set : *level) {
      const bool seen = std::any_of(unregistered.begin(), unregistered.end(), [&](auto* u) { return *u == set; });
      if (!seen && fields_->FindSource(set) < 0) unregistered.push_back(&set);
    }
  }
  const size_t bytes = unregistered.size() * graph_.num_nodes() * fields_->FieldBytesPerNode();
  if (bytes > options_.level_fields_max_bytes) {
    level_fields_left_out_ = unregistered.size();
    return;
  }
  for (auto& set : rooms) room_targets_.push_back(fields_->AddSource(std::move(set)));
  for (auto& set : floors) floor_targets_.push_back(fields_->AddSource(std::move(set)));
}

// Every field up front (with precompute_fields), so no Plan() computes one inside its search.
absl::Status MissionPlanner::PrecomputeFields(const common::Interrupt& create_stop, const common::Interrupt* stop_ptr) {
  if (create_stop.Stopped())
    return create_stop.ToStatus(absl::StrCat("0 of ", fields_->num_sources(), " distance fields"));
  const auto t_fields = std::chrono::steady_clock::now();
  if (options_.precompute_fields && !fields_->ComputeAll(options_.field_threads, stop_ptr)) {
    return create_stop.ToStatus(
        absl::StrCat(fields_->num_computed(), " of ", fields_->num_sources(), " distance fields"));
  }
  create_fields_seconds_ += Seconds(t_fields);
  return absl::OkStatus();
}

// h_LTL over the fields, with the scene's positions for Euclidean label distances unless the options give some.
absl::Status MissionPlanner::BuildLtlHeuristic(const common::Interrupt* stop_ptr) {
  const auto t_ltl = std::chrono::steady_clock::now();
  LtlHeuristicOptions ltl_options = options_.ltl;
  if (options_.label_distance == LabelDistance::kEuclidean && !ltl_options.position) {
    ltl_options.position = [&scene = scene_](uint32_t v) { return scene.position(v); };
  }
  SGPLAN_ASSIGN_OR_RETURN(ltl_, LtlHeuristic::Build(graph_, automaton_, labeling_.label_mask, proposition_fields_,
                                                    options_.label_distance, *fields_, ltl_options, stop_ptr));
  ltl_seconds_ = Seconds(t_ltl);
  return absl::OkStatus();
}

// h_LLM: guide cost per (room, automaton state), from the guide table when there is one.
void MissionPlanner::BuildLlmHeuristic(const guide::GuideTable* guide) {
  const auto t_llm = std::chrono::steady_clock::now();
  std::vector<int32_t> room_ordinal(scene_.num_entities(), -1);
  for (size_t i = 0; i < scene_.rooms().size(); ++i) room_ordinal[scene_.rooms()[i]] = static_cast<int32_t>(i);
  node_room_ordinal_.resize(scene_.num_nodes());
  for (scene::NodeIndex v = 0; v < scene_.num_nodes(); ++v) {
    const scene::EntityIndex r = scene_.node_room(v);
    node_room_ordinal_[v] = r == scene::kNoEntity ? -1 : room_ordinal[r];
  }
  if (guide != nullptr) {
    llm_ = std::make_unique<LlmHeuristic>(node_room_ordinal_, GuideCosts(scene_, *guide, dfa_.num_states()), automaton_,
                                          ltl_.get());
  }
  llm_seconds_ = Seconds(t_llm);
}

PreprocessStats MissionPlanner::preprocess_stats() const {
  PreprocessStats s;
  s.seconds = preprocess_seconds_;
  s.tables_seconds = tables_seconds_;
  s.create_fields_seconds = create_fields_seconds_;
  s.ltl_seconds = ltl_seconds_;
  s.ltl_product_seconds = ltl_->product_seconds();
  s.llm_seconds = llm_seconds_;
  s.fields_computed = fields_->num_computed();
  s.fields_seconds = fields_->compute_seconds();
  s.fields_from_cache = fields_->cache_hits();
  s.inherited_lower_bounds = options_.lower_bounds != nullptr;
  s.memory_bytes = fields_->MemoryBytes() + ltl_->MemoryBytes() + automaton_.next.capacity() * 4 +
                   node_room_ordinal_.capacity() * 4 + object_member_.capacity();
  s.active_labels = ltl_->num_active_labels();
  s.level_fields_left_out = level_fields_left_out_;
  s.ltl_product_fields = ltl_->num_product_fields();
  return s;
}

ValidatorInputs MissionPlanner::Validator() const {
  ValidatorInputs in;
  in.edge_offsets = scene_.edge_offsets();
  in.edge_targets = scene_.edge_targets();
  in.edge_costs = scene_.edge_costs();
  in.node_mask = [this](uint32_t v) { return labeling_.MaskOf(v); };
  in.next = [this](uint32_t q, uint64_t m) { return dfa_.Next(q, m); };
  in.accepting = [this](uint32_t q) { return dfa_.is_accepting(q); };
  in.initial = dfa_.initial_state();
  return in;
}

bool MissionPlanner::WalkPlan(ProductDomain& domain, search::StateId start, uint64_t max_steps,
                              const common::Interrupt* stop, PlanOutcome* outcome) const {
  std::optional<search::SearchSolution> walked = WalkCostToGo(domain, *ltl_, start, max_steps, stop);
  if (!walked) return false;
  outcome->status = search::SearchStatus::kOptimal;
  outcome->stats = walked->stats;
  outcome->has_solution = true;
  outcome->best = MakeUpdate(domain, *walked, {});
  return true;
}

PlanUpdate MissionPlanner::MakeUpdate(ProductDomain& domain, const search::SearchSolution& solution,
                                      const std::vector<search::QueueSpec>& queues) const {
  PlanUpdate u;
  u.iteration = solution.iteration;
  u.cost = solution.cost;
  u.bound = solution.bound;
  u.elapsed_s = solution.stats.elapsed_s;
  u.stats = solution.stats;
  u.queue_names.push_back("anchor");
  for (const search::QueueSpec& q : queues) u.queue_names.push_back(q.name);
  const ProductDomain::NodePath path = domain.ToNodePath(solution.states, solution.actions);
  u.path.reserve(path.nodes.size());
  uint64_t last_room = 0, last_floor = 0, reached = 0;
  for (size_t i = 0; i < path.nodes.size(); ++i) {
    Waypoint w;
    w.node = path.nodes[i];
    w.position = scene_.position(w.node);
    const scene::EntityIndex f = scene_.node_floor(w.node), r = scene_.node_room(w.node);
    w.floor_id = f == scene::kNoEntity ? 0 : scene_.entity(f).id;
    w.room_id = r == scene::kNoEntity ? 0 : scene_.entity(r).id;
    w.automaton_state = path.states[i];
    if (w.floor_id != 0 && w.floor_id != last_floor) u.entities_entered.push_back(w.floor_id);
    if (w.room_id != 0 && w.room_id != last_room) u.entities_entered.push_back(w.room_id);
    last_floor = w.floor_id;
    last_room = w.room_id;
    // Objects: a reach proposition that turns true for the first time.
    const uint64_t mask = labeling_.MaskOf(w.node);
    for (uint64_t m = mask & ~reached; m != 0; m &= m - 1) {
      const int bit = std::countr_zero(m);
      auto prop = scene::ParseProposition(propositions_[bit]);
      if (prop.ok() && prop->kind == scene::PropositionKind::kReachObject) {
        u.entities_entered.push_back(prop->entity_id);
        reached |= uint64_t{1} << bit;
      }
    }
    u.path.push_back(w);
  }
  return u;
}

std::string MissionPlanner::InfeasibleReason(const search::AmraStar& amra, const ProductDomain& domain,
                                             scene::NodeIndex start) const {
  std::vector<uint8_t> reached(automaton_.num_states, 0);
  uint64_t stored = 0;
  amra.ForEachStored([&](search::StateId s, double) {
    reached[domain.QOf(s)] = 1;
    ++stored;
  });
  // One stored state: h_LTL (its cost-to-go tables or its label abstraction) already proved, at the start, that no
  // accepting state is reachable.
  std::string text =
      stored <= 1 ? absl::StrCat("no path from node ", start,
                                 " satisfies the mission: from its (node, automaton state) no accepting state is "
                                 "reachable (proven by h_LTL before any search)")
                  : absl::StrCat("no path from node ", start, " satisfies the mission: all ", stored,
                                 " reachable (node, automaton state) pairs were explored");
  auto remaining = ltl::ComputeRemainingMissions(dfa_, labeling_.label_mask);
  if (remaining.ok()) {
    int best = -1;
    for (uint32_t q = 0; q < automaton_.num_states; ++q) {
      if (!reached[q] || !(*remaining)[q].reachable) continue;
      if (best < 0 || (*remaining)[q].letters.size() < (*remaining)[best].letters.size()) best = static_cast<int>(q);
    }
    if (best >= 0) {
      absl::StrAppend(
          &text, "; the furthest it got is automaton state ", best,
          ", from which the mission still needs: ", ltl::DescribeWord(propositions_, (*remaining)[best].masks));
      uint64_t needed = 0;
      for (uint64_t mask : (*remaining)[best].masks) needed |= mask;
      const std::string apart = DescribeUnreachableGoals(scene_, start, labeling_, propositions_, needed);
      if (!apart.empty()) text = absl::StrCat(apart, "; ", text);
    }
  }
  const std::string nowhere = DescribePropositionsHoldingNowhere(scene_, labeling_, propositions_);
  if (!nowhere.empty()) text = absl::StrCat(nowhere, " — so it never turns true; ", text);
  // The labels whose moves the mission forbade most often.
  std::vector<uint64_t> blocked = domain.blocked_by_label();
  if (std::all_of(blocked.begin(), blocked.end(), [](uint64_t n) { return n == 0; })) {
    blocked =
        CountForbiddenExits(graph_, automaton_, start, automaton_.Next(automaton_.initial, graph_.node_label[start]));
  }
  std::vector<uint32_t> order(blocked.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return blocked[a] > blocked[b]; });
  std::vector<std::string> parts;
  for (size_t i = 0; i < order.size() && i < 3 && blocked[order[i]] > 0; ++i) {
    parts.push_back(absl::StrCat("'", ltl::DescribeLetter(propositions_, labeling_.label_mask[order[i]]), "' (",
                                 blocked[order[i]], " moves)"));
  }
  if (!parts.empty()) {
    absl::StrAppend(&text, "; every way on was cut off by moves the mission forbids: ", absl::StrJoin(parts, ", "));
  }
  return text;
}

absl::StatusOr<PlanOutcome> MissionPlanner::Plan(scene::NodeIndex start, const PlanOptions& options,
                                                 const std::function<void(const PlanUpdate&)>& on_update,
                                                 const common::Interrupt* stop) {
  if (start >= scene_.num_nodes()) {
    return absl::InvalidArgumentError(absl::StrCat("start node ", start, " outside [0, ", scene_.num_nodes(), ")"));
  }
  const uint32_t q0 = automaton_.Next(automaton_.initial, graph_.node_label[start]);
  if (automaton_.dead[q0]) {
    PlanOutcome outcome;
    outcome.reason = absl::StrCat("the start's own label already violates the mission: at node ", start, " '",
                                  ltl::DescribeLetter(propositions_, labeling_.MaskOf(start)),
                                  "' holds, and no continuation can satisfy the mission after it");
    // Usually because the mission needs something this scene never offers: say that first.
    const std::string nowhere = DescribePropositionsHoldingNowhere(scene_, labeling_, propositions_);
    if (!nowhere.empty()) {
      outcome.reason = absl::StrCat(nowhere, " — so it never turns true, and ", outcome.reason);
    }
    return outcome;
  }
  return PlanFromState(start, q0, options, on_update, stop);
}

absl::StatusOr<PlanOutcome> MissionPlanner::PlanFrom(scene::NodeIndex start, uint32_t state, const PlanOptions& options,
                                                     const std::function<void(const PlanUpdate&)>& on_update,
                                                     const common::Interrupt* stop) {
  if (start >= scene_.num_nodes()) {
    return absl::InvalidArgumentError(absl::StrCat("start node ", start, " outside [0, ", scene_.num_nodes(), ")"));
  }
  if (state >= automaton_.num_states) {
    return absl::InvalidArgumentError(
        absl::StrCat("automaton state ", state, " outside [0, ", automaton_.num_states, ")"));
  }
  if (automaton_.dead[state]) {
    PlanOutcome outcome;
    outcome.reason =
        absl::StrCat("in automaton state ", state, " the mission is already violated: no continuation from node ",
                     start, " can satisfy it");
    return outcome;
  }
  return PlanFromState(start, state, options, on_update, stop);
}

absl::StatusOr<PlanOutcome> MissionPlanner::PlanFromState(scene::NodeIndex start, uint32_t q0,
                                                          const PlanOptions& options,
                                                          const std::function<void(const PlanUpdate&)>& on_update,
                                                          const common::Interrupt* stop) {
  if (stop != nullptr && !stop->enabled()) stop = nullptr;
  const auto plan_start = std::chrono::steady_clock::now();
  const double fields_before = fields_->compute_seconds();
  std::vector<HierarchyLevel> levels;
  if (!exact_tables_) {
    if (options_.object_level && !object_targets_.empty()) {
      levels.push_back({"object", object_member_, object_targets_});
    }
    if (options_.room_level && !room_targets_.empty()) levels.push_back({"room", {}, room_targets_});
    if (options_.floor_level && !floor_targets_.empty()) levels.push_back({"floor", {}, floor_targets_});
  }
  ProductDomain domain(graph_, automaton_, *fields_, std::move(levels));
  if (stop != nullptr) domain.set_interrupt(stop);

  const search::StateId start_state = domain.Encode(start, q0);
  PlanOutcome outcome;
  if (options.walk_cost_to_go && WalkPlan(domain, start_state, options.max_expansions, stop, &outcome)) {
    if (on_update) on_update(outcome.best);
  } else {
    SGPLAN_RETURN_IF_ERROR(Search(domain, start_state, start, options, on_update, stop, plan_start, &outcome));
  }
  outcome.fields_seconds = fields_->compute_seconds() - fields_before;
  return outcome;
}

absl::Status MissionPlanner::Search(ProductDomain& domain, search::StateId start_state, scene::NodeIndex start,
                                    const PlanOptions& options, const std::function<void(const PlanUpdate&)>& on_update,
                                    const common::Interrupt* stop, std::chrono::steady_clock::time_point plan_start,
                                    PlanOutcome* outcome) const {
  search::SearchOptions so;
  so.w1 = options.w1;
  so.w2 = options.w2;
  so.w1_decay = options.w1_decay;
  so.w2_decay = options.w2_decay;
  so.max_expansions = options.max_expansions;
  so.anchor_heuristic = ltl_.get();
  so.queues = QueuesFor(options.config, domain, ltl_.get(), UsesLlm(options.config) ? llm_.get() : nullptr);
  // Where the anchor's h is the exact cost-to-go, the anchor alone goes straight down it (its weight w1 breaks the
  // ties among equally short ways toward the deepest state): inadmissible queues could only add expansions, and an
  // h_LLM queue runs wherever its guide points until w2 times the anchor's key stops it. Tables inherited from an
  // earlier scene version are exact only where nothing changed: not here.
  if (options_.lower_bounds == nullptr && ltl_->ExactOnEveryReachableState() &&
      ltl_->HasProductField(domain.QOf(start_state))) {
    so.queues.clear();
  }
  const std::vector<search::QueueSpec> queues = so.queues;
  search::AmraStar amra(domain, std::move(so));
  // Times count from Plan()'s start, as its stop's time limit does: the walk tried first is part of it.
  const double before_search_s = Seconds(plan_start);
  auto update_of = [&](const search::SearchSolution& s) {
    PlanUpdate update = MakeUpdate(domain, s, queues);
    update.elapsed_s += before_search_s;
    return update;
  };
  SGPLAN_ASSIGN_OR_RETURN(auto result, amra.Run(
                                           start_state,
                                           [&](const search::SearchSolution& s) {
                                             if (on_update) on_update(update_of(s));
                                           },
                                           stop));
  outcome->status = result.status;
  outcome->stats = result.stats;
  outcome->stats.elapsed_s += before_search_s;
  outcome->has_solution = result.has_solution;
  if (result.has_solution) outcome->best = update_of(result.best);
  if (result.status == search::SearchStatus::kInfeasible) outcome->reason = InfeasibleReason(amra, domain, start);
  if (options.keep_tables != nullptr) *options.keep_tables = amra.TakeTables();
  return absl::OkStatus();
}

}  // namespace sgplan::plan
