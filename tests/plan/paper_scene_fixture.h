// Loads one paper scene (reference grid import, missions, starts, exact results) once per test binary, so the
// paper-scene suites share the import and the oracle's answers.
#ifndef SGPLAN_TESTS_PLAN_PAPER_SCENE_FIXTURE_H_
#define SGPLAN_TESTS_PLAN_PAPER_SCENE_FIXTURE_H_

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/plan/mission_planner.h"
#include "core/scene/grid_import.h"
#include "core/scene/labeling.h"
#include "core/scene/scene_graph.h"
#include "tests/support/paper_mission.h"

namespace sgplan::plan::testing {

inline std::string PaperScenesDir() { return std::string(SGPLAN_SHARED_DIR) + "/data/paper-scenes"; }

struct LoadedMission {
  PaperMission mission;
  scene::Labeling labeling;
};

struct LoadedPaperScene {
  std::string name;
  scene::SceneGraph graph;
  std::vector<std::array<int32_t, 3>> starts;
  std::vector<LoadedMission> missions;  // missions[i] is mission i + 1
  std::vector<ExactResult> exact;

  // The oracle's answer per (mission, start), computed once per test binary and shared by the suites.
  mutable std::map<std::pair<int, int>, OracleResult> oracle;
  const OracleResult* CachedOracle(int mission, int start) const {
    auto it = oracle.find({mission, start});
    return it == oracle.end() ? nullptr : &it->second;
  }
  const OracleResult& Oracle(int mission, int start, const MissionPlanner& planner, scene::NodeIndex node) const {
    auto it = oracle.find({mission, start});
    if (it == oracle.end()) it = oracle.emplace(std::make_pair(mission, start), planner.SolveWithOracle(node)).first;
    return it->second;
  }

  const ExactResult* Exact(int mission, int start) const {
    for (const ExactResult& r : exact) {
      if (r.scene == name && r.mission == mission && r.start == start) return &r;
    }
    return nullptr;
  }
};

// nullptr (with a reason) when the shared data is absent; failures are reported through ADD_FAILURE.
inline const LoadedPaperScene* GetPaperScene(const std::string& name, std::string* skip_reason) {
  static std::map<std::string, std::unique_ptr<LoadedPaperScene>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second.get();
  const std::string dir = PaperScenesDir() + "/" + name;
  if (!std::filesystem::exists(dir + "/building.yaml")) {
    *skip_reason = "paper scene data not found at " + dir + " (../shared is absent)";
    return nullptr;
  }
  auto s = std::make_unique<LoadedPaperScene>();
  s->name = name;
  const PaperRadii radii = PaperRadiiFor(name);
  auto graph = scene::ImportReferenceGrid(dir, {radii.robot_radius, radii.reach_distance});
  if (!graph.ok()) {
    ADD_FAILURE() << graph.status();
    return nullptr;
  }
  s->graph = *std::move(graph);
  auto starts = LoadPaperStarts(dir + "/initial_positions.yaml");
  if (!starts.ok()) {
    ADD_FAILURE() << starts.status();
    return nullptr;
  }
  s->starts = *starts;
  for (int m = 1; m <= 5; ++m) {
    auto mission = LoadPaperMission(dir + "/missions/" + std::to_string(m), m);
    if (!mission.ok()) {
      ADD_FAILURE() << mission.status();
      return nullptr;
    }
    auto labeling = scene::ComputeLabeling(s->graph, mission->scene_propositions);
    if (!labeling.ok()) {
      ADD_FAILURE() << labeling.status();
      return nullptr;
    }
    s->missions.push_back({*std::move(mission), *std::move(labeling)});
  }
  auto exact = LoadExactResults(PaperScenesDir() + "/exact-results.json");
  if (!exact.ok()) {
    ADD_FAILURE() << exact.status();
    return nullptr;
  }
  s->exact = *exact;
  return (cache[name] = std::move(s)).get();
}

// A suite over the paper scenes by name: SetUp loads the scene (skipping, with the reason, when ../shared is absent).
class PaperSceneSuite : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string why;
    scene_ = GetPaperScene(GetParam(), &why);
    if (scene_ == nullptr && !why.empty()) GTEST_SKIP() << why;
    ASSERT_NE(scene_, nullptr);
  }
  const LoadedPaperScene* scene_ = nullptr;
};

}  // namespace sgplan::plan::testing

#endif  // SGPLAN_TESTS_PLAN_PAPER_SCENE_FIXTURE_H_
