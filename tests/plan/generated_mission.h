// A mission over a generated building, ready for MissionPlanner::Create: the scene, the compiled automaton, the
// propositions and the labeling (the tests of tests/plan that plan on generated buildings share it).
#ifndef SGPLAN_TESTS_PLAN_GENERATED_MISSION_H_
#define SGPLAN_TESTS_PLAN_GENERATED_MISSION_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/ltl/mission.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"

namespace sgplan::testing {

struct GeneratedMission {
  scene::SceneGraph scene;
  ltl::FormulaStore store;
  ltl::Dfa dfa;
  std::vector<std::string> props;
  scene::Labeling labeling;
};

// Fills *m with the building of `params` and the mission `formula(scene)` returns (INFIX syntax, the scene's
// proposition names). In place: the automaton and the labeling stay next to the scene and store they were made from.
inline void BuildGeneratedMission(const scene::GeneratorParams& params,
                                  const std::function<std::string(const scene::SceneGraph&)>& formula,
                                  GeneratedMission* m) {
  auto scene = scene::GenerateBuilding(params);
  ASSERT_TRUE(scene.ok()) << scene.status();
  m->scene = *std::move(scene);
  auto compiled = ltl::CompileMission(m->store, ltl::Syntax::kInfix, formula(m->scene));
  ASSERT_TRUE(compiled.ok()) << compiled.status();
  m->dfa = compiled->dfa;
  m->props = compiled->propositions;
  auto labeling = scene::ComputeLabeling(m->scene, m->props);
  ASSERT_TRUE(labeling.ok()) << labeling.status();
  m->labeling = *std::move(labeling);
}

inline std::unique_ptr<GeneratedMission> MakeGeneratedMission(
    const scene::GeneratorParams& params, const std::function<std::string(const scene::SceneGraph&)>& formula) {
  auto m = std::make_unique<GeneratedMission>();
  BuildGeneratedMission(params, formula, m.get());
  return m;
}

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_PLAN_GENERATED_MISSION_H_
