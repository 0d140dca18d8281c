#include "server/plan_wire.h"

#include "absl/strings/str_cat.h"
#include "core/scene/spark_dsg_format.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

v1::PlanStatus StatusOf(search::SearchStatus status) {
  switch (status) {
    case search::SearchStatus::kOptimal:
      return v1::OPTIMAL;
    case search::SearchStatus::kTimeLimit:
      return v1::TIME_LIMIT;
    case search::SearchStatus::kCancelled:
      return v1::CANCELLED;
    case search::SearchStatus::kInfeasible:
      return v1::INFEASIBLE;
  }
  return v1::INFEASIBLE;
}

// One waypoint as the client reads it: node, position, floor and room, automaton state, and what holds there.
void WaypointToWire(const plan::Waypoint& w, const scene::SceneGraph& graph, const MissionEntry& mission,
                    v1::Waypoint* waypoint) {
  waypoint->set_node(w.node);
  waypoint->mutable_position()->set_x(w.position.x());
  waypoint->mutable_position()->set_y(w.position.y());
  waypoint->mutable_position()->set_z(w.position.z());
  waypoint->set_floor_id(w.floor_id);
  waypoint->set_room_id(w.room_id);
  waypoint->set_automaton_state(w.automaton_state);
  if (auto symbol = graph.FindNodeExternalId(w.node)) waypoint->set_node_symbol(scene::FormatNodeSymbol(*symbol));
  if (const scene::EntityIndex room = graph.node_room(w.node); room != scene::kNoEntity) {
    waypoint->set_room_name(graph.entity(room).name);
  }
  const uint64_t mask = mission.labeling.MaskOf(w.node);
  for (size_t i = 0; i < mission.propositions.size(); ++i) {
    if ((mask >> i) & 1) waypoint->add_propositions(mission.propositions[i]);
  }
  if (auto cell = graph.CellOfNode(w.node)) {
    waypoint->mutable_cell()->set_row(cell->row);
    waypoint->mutable_cell()->set_col(cell->col);
    const scene::Entity& floor = graph.entity(graph.grid_floors()[cell->grid_floor].floor);
    waypoint->mutable_cell()->set_floor(static_cast<int32_t>(floor.external_id >= 0 ? floor.external_id : floor.id));
  }
}

}  // namespace

plan::PlannerConfig PlannerConfigOf(v1::PlannerConfig config) {
  switch (config) {
    case v1::NO_LLM:
      return plan::PlannerConfig::kNoLlm;
    case v1::ASTAR:
      return plan::PlannerConfig::kAStar;
    case v1::OCC:
      return plan::PlannerConfig::kOcc;
    case v1::OBJ:
      return plan::PlannerConfig::kObj;
    case v1::ROOM:
      return plan::PlannerConfig::kRoom;
    case v1::FLR:
      return plan::PlannerConfig::kFlr;
    default:
      return plan::PlannerConfig::kAll;
  }
}

v1::PlanUpdate ToWire(const plan::PlanUpdate& update, const scene::SceneGraph& graph, const MissionEntry& mission,
                      double since_request_s, double search_s, double preprocessing_s, const std::string& config) {
  v1::PlanUpdate out;
  out.set_iteration(update.iteration);
  out.set_cost(update.cost);
  out.set_suboptimality_bound(update.bound);
  out.set_elapsed_s(since_request_s);
  out.set_search_s(search_s);
  out.set_preprocessing_s(preprocessing_s);
  out.set_expansions(update.stats.expansions);
  for (uint64_t e : update.stats.queue_expansions) out.add_queue_expansions(e);
  out.set_config(config);
  out.set_status(v1::IMPROVED);
  for (const plan::Waypoint& w : update.path) WaypointToWire(w, graph, mission, out.add_path());
  for (uint64_t id : update.entities_entered) out.add_entities_entered(id);
  return out;
}

v1::PlanUpdate FinalUpdate(const plan::PlanOutcome& outcome, const scene::SceneGraph& graph,
                           const MissionEntry& mission, double since_request_s, double search_s, double preprocessing_s,
                           double time_limit_s, const std::string& config) {
  v1::PlanUpdate last;
  if (outcome.has_solution) {
    last = ToWire(outcome.best, graph, mission, since_request_s, search_s, preprocessing_s, config);
  }
  last.set_status(StatusOf(outcome.status));
  last.set_message(outcome.reason);
  last.set_preprocessing_s(preprocessing_s);
  if (!outcome.has_solution && outcome.reason.empty() && outcome.status == search::SearchStatus::kTimeLimit) {
    // Without this the client gets a bare TIME_LIMIT with no path and no hint of what to change.
    last.set_message(absl::StrCat("no solution within the time limit of ", time_limit_s, " s (",
                                  outcome.stats.expansions, " expansions); raise PlanRequest.time_limit_s"));
  }
  last.set_expansions(outcome.stats.expansions);
  last.set_elapsed_s(since_request_s);
  last.set_search_s(search_s);
  last.set_config(config);
  return last;
}

}  // namespace sgplan::server
