// The planner's updates and outcomes in their wire form (sgplan.v1.PlanUpdate), and the wire's planner
// configurations in the planner's terms.
#ifndef SGPLAN_SERVER_PLAN_WIRE_H_
#define SGPLAN_SERVER_PLAN_WIRE_H_

#include <string>

#include "core/plan/mission_planner.h"
#include "core/plan/planner_config.h"
#include "core/scene/scene_graph.h"
#include "server/mission_store.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// PLANNER_CONFIG_UNSPECIFIED (and any unknown value) is ALL.
plan::PlannerConfig PlannerConfigOf(sgplan::v1::PlannerConfig config);

// An IMPROVED update: the path with each waypoint's node, cell, room and propositions. `since_request_s` is the
// call's time so far, `search_s` its search's (from where its time limit counts), `preprocessing_s` its planner's
// precomputation.
sgplan::v1::PlanUpdate ToWire(const plan::PlanUpdate& update, const scene::SceneGraph& graph,
                              const MissionEntry& mission, double since_request_s, double search_s,
                              double preprocessing_s, const std::string& config);

// The stream's last update: the outcome's best path (if any) with how the search ended; a TIME_LIMIT with no
// path says which limit to raise.
sgplan::v1::PlanUpdate FinalUpdate(const plan::PlanOutcome& outcome, const scene::SceneGraph& graph,
                                   const MissionEntry& mission, double since_request_s, double search_s,
                                   double preprocessing_s, double time_limit_s, const std::string& config);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_PLAN_WIRE_H_
