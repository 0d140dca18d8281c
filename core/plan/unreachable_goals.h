// Why a mission is infeasible when the scene graph falls apart: the propositions the mission still needs
// that hold only at nodes no path from the start reaches (a scene graph from a robot often comes in several
// components). Nodes are named by index and, when the scene keeps them, by the source's id (e.g. "p(12)").
#ifndef SGPLAN_CORE_PLAN_UNREACHABLE_GOALS_H_
#define SGPLAN_CORE_PLAN_UNREACHABLE_GOALS_H_

#include <cstdint>
#include <span>
#include <string>

#include "core/scene/labeling.h"
#include "core/scene/scene_graph.h"

namespace sgplan::plan {

// "node 3 (p(3))", or "node 3" for scenes without source ids.
std::string DescribeNode(const scene::SceneGraph& graph, scene::NodeIndex n);

// For each proposition whose bit is in `needed` and that holds somewhere but at no node reachable from
// `start`: a sentence naming the start and where the proposition holds, with the size of the start's
// component. "" when every needed proposition is reachable.
std::string DescribeUnreachableGoals(const scene::SceneGraph& graph, scene::NodeIndex start,
                                     const scene::Labeling& labeling, std::span<const std::string> propositions,
                                     uint64_t needed);

// For each proposition that holds at no node of the scene: a sentence naming it, its entity and why that can
// be (a room or floor without nodes; an object with no node within its reach distance). "" when every
// proposition holds somewhere. Such a proposition never turns true, so a mission that needs it is infeasible
// from every start.
std::string DescribePropositionsHoldingNowhere(const scene::SceneGraph& graph, const scene::Labeling& labeling,
                                               std::span<const std::string> propositions);

}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_UNREACHABLE_GOALS_H_
