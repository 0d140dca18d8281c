// Renders a scene floor by floor, with a plan drawn over it: rooms coloured and labelled by name and id,
// objects, the path, its start and goal, and the points where the automaton state changes. SVG (vector
// overlays on an embedded raster of the floor) or PNG.
#ifndef SGPLAN_CORE_RENDER_PLAN_RENDER_H_
#define SGPLAN_CORE_RENDER_PLAN_RENDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"

namespace sgplan::render {

enum class ImageFormat { kSvg, kPng };

struct PlanDrawing {
  std::vector<scene::NodeIndex> nodes;     // the path; may be empty (scene only)
  std::vector<uint32_t> automaton_states;  // per node, or empty
  std::string title;                       // e.g. the mission text
};

struct FloorImage {
  scene::EntityIndex floor = scene::kNoEntity;
  std::string mime_type;  // "image/svg+xml" or "image/png"
  std::string bytes;
};

// One image per floor of the scene, in floor order. InvalidArgument when a path node is out of range or the
// state list has the wrong length.
absl::StatusOr<std::vector<FloorImage>> RenderPlan(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                                   ImageFormat format);

}  // namespace sgplan::render

#endif  // SGPLAN_CORE_RENDER_PLAN_RENDER_H_
