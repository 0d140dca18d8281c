// ScenePlanner: ValidatePath (an independent check of any path against a mission) and RenderPlan (SVG/PNG
// per floor of a path over the scene).
#include <limits>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "core/plan/path_validator.h"
#include "core/render/plan_render.h"
#include "server/mission_walks.h"
#include "server/scene_planner_service.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// Automaton state after each node of the path, from the mission's own DFA.
std::vector<uint32_t> RunAutomaton(const MissionEntry& mission, const std::vector<uint32_t>& nodes) {
  std::vector<uint32_t> states;
  states.reserve(nodes.size());
  uint32_t q = mission.dfa.initial_state();
  for (uint32_t n : nodes) {
    q = mission.dfa.Next(q, mission.labeling.MaskOf(n));
    states.push_back(q);
  }
  return states;
}

// Sum of the cheapest edge between consecutive nodes; infinity when some step has no edge.
double WalkCost(const plan::ValidatorInputs& inputs, const std::vector<uint32_t>& nodes) {
  double cost = 0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    cost += plan::CheapestEdge(inputs, nodes[i - 1], nodes[i]).value_or(std::numeric_limits<double>::infinity());
  }
  return cost;
}

}  // namespace

absl::Status ScenePlannerService::DoValidatePath(const v1::ValidatePathRequest& request,
                                                 v1::ValidatePathResponse* response, const common::Interrupt& stop) {
  SGPLAN_ASSIGN_OR_RETURN(const auto found,
                          FindMission(request.scene_id(), request.mission_id(), "ValidatePathRequest", &stop));
  const auto& scene = found.first;  // plain references: clang 14 cannot capture structured bindings in lambdas
  const auto& mission = found.second;
  SGPLAN_ASSIGN_OR_RETURN(
      const std::vector<uint32_t> nodes,
      CheckedNodes(request.nodes(), *scene->graph, "ValidatePathRequest.nodes", /*allow_empty=*/false));
  const plan::ValidatorInputs inputs = ValidatorInputsFor(*scene->graph, *mission);
  const double cost = WalkCost(inputs, nodes);
  const std::vector<uint32_t> states = RunAutomaton(*mission, nodes);
  response->set_cost(cost);
  response->set_accepted(mission->dfa.is_accepting(states.back()));

  const double claimed = request.claimed_cost() > 0 ? request.claimed_cost() : cost;
  const absl::Status verdict = plan::ValidatePath(inputs, nodes, claimed);
  response->set_valid(verdict.ok());
  response->set_reason(std::string(verdict.message()));
  return absl::OkStatus();
}

absl::Status ScenePlannerService::DoRenderPlan(const v1::RenderPlanRequest& request, v1::RenderPlanResponse* response,
                                               const common::Interrupt& stop) {
  render::ImageFormat format = render::ImageFormat::kSvg;
  if (request.image_format() == "png") {
    format = render::ImageFormat::kPng;
  } else if (!request.image_format().empty() && request.image_format() != "svg") {
    return absl::InvalidArgumentError(
        absl::StrCat("RenderPlanRequest.image_format '", Excerpt(request.image_format()), "' is not svg or png"));
  }
  SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const SceneEntry> scene, FindScene(request.scene_id(), &stop));
  render::PlanDrawing drawing;
  SGPLAN_ASSIGN_OR_RETURN(drawing.nodes, CheckedNodes(request.nodes(), *scene->graph, "RenderPlanRequest.nodes",
                                                      /*allow_empty=*/true));
  if (!request.mission_id().empty()) {
    SGPLAN_ASSIGN_OR_RETURN(const auto found,
                            FindMission(request.scene_id(), request.mission_id(), "RenderPlanRequest", &stop));
    const MissionEntry& mission = *found.second;
    drawing.automaton_states = RunAutomaton(mission, drawing.nodes);
    drawing.title = absl::StrCat(mission.reply.formula_infix(), " on ", request.scene_id());
  } else {
    drawing.title = request.scene_id();
  }
  SGPLAN_ASSIGN_OR_RETURN(std::vector<render::FloorImage> images, render::RenderPlan(*scene->graph, drawing, format));
  for (render::FloorImage& image : images) {
    v1::RenderedFloor* floor = response->add_floors();
    floor->set_floor_id(scene->graph->entity(image.floor).id);
    floor->set_mime_type(image.mime_type);
    floor->set_image(std::move(image.bytes));
  }
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* ScenePlannerService::ValidatePath(grpc::CallbackServerContext* context,
                                                            const v1::ValidatePathRequest* request,
                                                            v1::ValidatePathResponse* response) {
  return Offload(context, "ValidatePath", [this, request, response](const CallCancellation& call) {
    return DoValidatePath(*request, response, call.interrupt());
  });
}

grpc::ServerUnaryReactor* ScenePlannerService::RenderPlan(grpc::CallbackServerContext* context,
                                                          const v1::RenderPlanRequest* request,
                                                          v1::RenderPlanResponse* response) {
  return Offload(context, "RenderPlan", [this, request, response](const CallCancellation& call) {
    return DoRenderPlan(*request, response, call.interrupt());
  });
}

}  // namespace sgplan::server
