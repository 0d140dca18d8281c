// The sgplan.v1.ScenePlanner gRPC service: a thin layer that maps requests onto the core planner
// and the LLM client. Per-call state lives in each call's reactor; state shared between calls
// (scene registry, missions, plan pool) lives here.
#ifndef SGPLAN_SERVER_SCENE_PLANNER_SERVICE_H_
#define SGPLAN_SERVER_SCENE_PLANNER_SERVICE_H_

#include "server/server_config.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"

namespace sgplan::server {

// RPCs not yet overridden answer UNIMPLEMENTED (the generated base class does so).
class ScenePlannerService final : public sgplan::v1::ScenePlanner::CallbackService {
 public:
  explicit ScenePlannerService(const ServerConfig& config) : config_(config) {}

 private:
  const ServerConfig& config_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SCENE_PLANNER_SERVICE_H_
