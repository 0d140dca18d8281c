// One Plan call written as Server-Sent Events for the HTTP door: an `update` event per PlanUpdate (its JSON), then
// an `end` event with the call's status. The call is read on a thread of its own, which writes each update as it
// arrives; meanwhile the caller's thread writes a comment line (": …") whenever nothing was written for a
// `heartbeat`, so that a client that went away is noticed (a write to it fails) and the plan is cancelled within
// about two heartbeats, not at its next improvement.
#ifndef SGPLAN_SERVER_HTTP_PLAN_EVENTS_H_
#define SGPLAN_SERVER_HTTP_PLAN_EVENTS_H_

#include <functional>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "server/waypoint_json_cache.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"

namespace sgplan::server {

// "event: NAME\ndata: JSON\n\n".
std::string ServerSentEvent(absl::string_view name, absl::string_view json);

// `write` returns false once the client is gone; the plan is then cancelled and the rest of its stream dropped.
// `waypoints` keeps the JSON of waypoints across streams (plan_update_json.h).
void StreamPlanEvents(sgplan::v1::ScenePlanner::Stub& stub, grpc::ClientContext& context,
                      const sgplan::v1::PlanRequest& request, absl::Duration heartbeat,
                      const std::function<bool(absl::string_view)>& write, WaypointJsonCache& waypoints);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_HTTP_PLAN_EVENTS_H_
