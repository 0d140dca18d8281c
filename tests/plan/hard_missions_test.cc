// The eleven harder missions of hard-missions.json (any-order visits, object-in-room pairs, implications, U,
// avoidance, two infeasible), each through our own LTLf automaton: our oracle agrees with the file's independent
// optimum (same status, cost within 0.5 %); every configuration ends at the oracle's optimum, with the gradient
// walk over the exact cost-to-go tables and with the search alone, every streamed path valid, costs never
// increasing, bounds holding. h_LTL is consistent on the product's edges, and the same starts give the same optima
// with the tables warm, cold, or over a budget too small to hold them.
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/plan/start_cell.h"
#include "tests/plan/paper_scene_fixture.h"
#include "tests/plan/plan_stream_checks.h"

namespace sgplan::plan {
namespace {

using testing::ConfigRun;
using testing::GetPaperScene;
using testing::LoadedPaperScene;

// One hard mission compiled against its scene.
struct CompiledHardMission {
  HardMission spec;
  std::vector<std::string> propositions;
  ltl::Dfa dfa;
  scene::Labeling labeling;
};

class HardMissionTest : public testing::PaperSceneSuite {
 protected:
  void SetUp() override {
    PaperSceneSuite::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    auto all = LoadHardMissions(testing::PaperScenesDir() + "/hard-missions.json");
    ASSERT_TRUE(all.ok()) << all.status();
    for (const HardMission& m : *all) {
      if (m.scene != GetParam()) continue;
      // The fixture imports the scene with the paper's radii; the file's missions use the same.
      const PaperRadii radii = PaperRadiiFor(m.scene);
      ASSERT_EQ(m.radii.robot_radius, radii.robot_radius) << "mission " << m.mission;
      ASSERT_EQ(m.radii.reach_distance, radii.reach_distance) << "mission " << m.mission;
      missions_.push_back(Compile(m));
    }
    ASSERT_FALSE(missions_.empty()) << "hard-missions.json has no mission on " << GetParam();
  }

  CompiledHardMission Compile(const HardMission& m) {
    CompiledHardMission c;
    c.spec = m;
    ltl::FormulaStore store;
    auto compiled = ltl::CompileMission(store, ltl::Syntax::kInfix, m.formula_infix);
    EXPECT_TRUE(compiled.ok()) << compiled.status();
    if (!compiled.ok()) return c;
    c.dfa = compiled->dfa;
    c.propositions = c.dfa.propositions();
    std::vector<scene::Proposition> props;
    for (const std::string& text : c.propositions) {
      auto prop = scene::ParseProposition(text);
      EXPECT_TRUE(prop.ok()) << prop.status();
      if (prop.ok()) props.push_back(*prop);
    }
    auto labeling = scene::ComputeLabeling(scene_->graph, props);
    EXPECT_TRUE(labeling.ok()) << labeling.status();
    if (labeling.ok()) c.labeling = *std::move(labeling);
    return c;
  }

  std::unique_ptr<MissionPlanner> Planner(const CompiledHardMission& m, const MissionPlannerOptions& options = {}) {
    auto planner = MissionPlanner::Create(scene_->graph, m.labeling, m.propositions, m.dfa, nullptr, options);
    EXPECT_TRUE(planner.ok()) << planner.status();
    return planner.ok() ? *std::move(planner) : nullptr;
  }

  // The start node of run `run`, or nullopt (checked against the file) when the start is not free.
  std::optional<scene::NodeIndex> Start(const HardMissionRun& run) {
    const auto& cell = scene_->starts.at(run.start);
    auto start = ResolveStartCell(scene_->graph, cell[0], cell[1], static_cast<uint64_t>(cell[2]));
    if (!start.ok()) {
      EXPECT_EQ(run.status, "start not free") << start.status();
      return std::nullopt;
    }
    EXPECT_NE(run.status, "start not free");
    return *start;
  }

  // Our oracle on (mission, start), once per test binary, checked against the file the first time.
  const OracleResult& Oracle(const CompiledHardMission& m, const HardMissionRun& run, const MissionPlanner& planner,
                             scene::NodeIndex start) {
    static std::map<std::string, OracleResult> cache;
    const std::string key = absl::StrCat(m.spec.scene, "/", m.spec.mission, "/", run.start);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    const OracleResult& oracle = cache.emplace(key, planner.SolveWithOracle(start)).first->second;
    if (run.status == "ok") {
      EXPECT_TRUE(oracle.feasible);
      EXPECT_TRUE(run.optimal_cost.has_value());
      if (run.optimal_cost) {
        EXPECT_NEAR(oracle.cost, *run.optimal_cost, 0.005 * *run.optimal_cost);
      }
    } else {
      EXPECT_EQ(run.status, "infeasible");
      EXPECT_FALSE(oracle.feasible);
    }
    return oracle;
  }

  std::vector<CompiledHardMission> missions_;
};

TEST_P(HardMissionTest, EveryConfigurationWalkedOrSearchedEndsAtTheOracleAndTheFile) {
  size_t solved = 0, infeasible = 0;
  for (const CompiledHardMission& m : missions_) {
    std::unique_ptr<MissionPlanner> planner = Planner(m);
    ASSERT_NE(planner, nullptr);
    for (const HardMissionRun& run : m.spec.runs) {
      SCOPED_TRACE(absl::StrCat(GetParam(), " hard mission ", m.spec.mission, " start ", run.start));
      const std::optional<scene::NodeIndex> start = Start(run);
      if (!start) continue;
      const OracleResult& oracle = Oracle(m, run, *planner, *start);
      for (bool walk : {true, false}) {
        SCOPED_TRACE(walk ? "walk" : "search");
        PlanOptions base;
        base.walk_cost_to_go = walk;
        for (const ConfigRun& r : testing::RunAllConfigs(*planner, *start, base)) {
          if (oracle.feasible) {
            testing::ExpectOptimalStream(*planner, r, oracle.cost);
            ++solved;
          } else {
            testing::ExpectInfeasible(r);
            ++infeasible;
          }
        }
      }
    }
  }
  EXPECT_GT(solved, 0u);
  RecordProperty("solved_runs", static_cast<int>(solved));
  RecordProperty("infeasible_runs", static_cast<int>(infeasible));
}

TEST_P(HardMissionTest, LtlHeuristicIsConsistentOnSampledProductEdges) {
  for (const CompiledHardMission& m : missions_) {
    SCOPED_TRACE(absl::StrCat("hard mission ", m.spec.mission));
    std::unique_ptr<MissionPlanner> planner = Planner(m);
    ASSERT_NE(planner, nullptr);
    // Every 13th node (a stride prime to the grid's row length), every live automaton state, every edge.
    const testing::EdgeCheck check = testing::CheckHeuristicConsistency(*planner, 13);
    EXPECT_GT(check.checked, planner->graph().num_nodes() / 13);
    EXPECT_EQ(check.violations, 0u);
  }
}

// Warm (one planner for every start), cold (a planner per start), and with h_LTL's per-state tables over a budget
// too small for them (one table, none): the same optima, no error.
TEST_P(HardMissionTest, SameOptimaWarmColdAndOverTheTableBudget) {
  // The smallest automaton among the missions feasible from every free start: the over-budget runs search with the
  // weaker label abstraction, which stays quick there.
  const CompiledHardMission* chosen = nullptr;
  for (const CompiledHardMission& c : missions_) {
    const bool feasible = std::all_of(c.spec.runs.begin(), c.spec.runs.end(),
                                      [](const HardMissionRun& r) { return r.status != "infeasible"; });
    if (feasible && (chosen == nullptr || c.dfa.num_states() < chosen->dfa.num_states())) chosen = &c;
  }
  ASSERT_NE(chosen, nullptr);
  const CompiledHardMission& m = *chosen;
  const size_t table = scene_->graph.num_nodes() * sizeof(double);
  struct Variant {
    std::string name;
    size_t table_bytes;
    bool cold;
  };
  const std::vector<Variant> variants = {{"warm", size_t{256} << 20, false},
                                         {"cold", size_t{256} << 20, true},
                                         {"one table", table, false},
                                         {"none", 0, false}};
  for (const Variant& variant : variants) {
    SCOPED_TRACE(variant.name);
    MissionPlannerOptions options;
    options.ltl.product_fields_max_bytes = variant.table_bytes;
    std::unique_ptr<MissionPlanner> planner = Planner(m, options);
    ASSERT_NE(planner, nullptr);
    for (const HardMissionRun& run : m.spec.runs) {
      SCOPED_TRACE(absl::StrCat("hard mission ", m.spec.mission, " start ", run.start));
      const std::optional<scene::NodeIndex> start = Start(run);
      if (!start) continue;
      if (variant.cold) planner = Planner(m, options);
      testing::ExpectPlanEndsAtTheOracle(*planner, *start, Oracle(m, run, *planner, *start));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, HardMissionTest, ::testing::Values("Allensville", "Benevolence"));

}  // namespace
}  // namespace sgplan::plan
