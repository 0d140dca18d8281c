// Both paper scenes, all 5 missions x 5 starts: every configuration ends at the oracle's optimum (relative
// 1e-9), which agrees with exact-results.json (same status, cost within 0.5%); every streamed path passes the
// independent validator, costs never increase along the stream and every proven bound holds. Also: h_LTL is
// consistent on every anchor edge of a real scene, our own DFA and the imported Spot automaton give the same
// optima, and infeasible requests say why.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/plan/path_validator.h"
#include "core/plan/start_cell.h"
#include "tests/plan/paper_scene_fixture.h"
#include "tests/plan/plan_stream_checks.h"

namespace sgplan::plan {
namespace {

using testing::ConfigRun;
using testing::ExpectInfeasible;
using testing::ExpectOptimalStream;
using testing::GetPaperScene;
using testing::LoadedPaperScene;
using testing::RunAllConfigs;

class PaperSceneTest : public testing::PaperSceneSuite {};

TEST_P(PaperSceneTest, EveryConfigurationMatchesTheOracleAndTheExactResults) {
  size_t solved = 0, infeasible = 0;
  for (const auto& lm : scene_->missions) {
    const int m = lm.mission.number;
    auto planner = MissionPlanner::Create(scene_->graph, lm.labeling, lm.mission.propositions, lm.mission.hoa_dfa,
                                          &lm.mission.guide);
    ASSERT_TRUE(planner.ok()) << planner.status();
    for (size_t si = 0; si < scene_->starts.size(); ++si) {
      SCOPED_TRACE(absl::StrCat(GetParam(), " mission ", m, " start ", si));
      const ExactResult* exact = scene_->Exact(m, static_cast<int>(si));
      ASSERT_NE(exact, nullptr);
      const auto& cell = scene_->starts[si];
      auto start = ResolveStartCell(scene_->graph, cell[0], cell[1], static_cast<uint64_t>(cell[2]));
      if (!start.ok()) {
        EXPECT_EQ(exact->status, "start not free") << start.status();
        EXPECT_NE(start.status().message().find("nearest free cell"), std::string::npos) << start.status();
        continue;
      }
      const OracleResult& oracle = scene_->Oracle(m, static_cast<int>(si), **planner, *start);
      if (exact->status != "ok") {
        EXPECT_EQ(exact->status, "infeasible");
        EXPECT_FALSE(oracle.feasible);
      } else {
        ASSERT_TRUE(oracle.feasible);
        ASSERT_TRUE(exact->optimal_cost.has_value());
        EXPECT_NEAR(oracle.cost, *exact->optimal_cost, 0.005 * *exact->optimal_cost);
      }
      for (const ConfigRun& run : RunAllConfigs(**planner, *start)) {
        if (!oracle.feasible) {
          ExpectInfeasible(run);
          ++infeasible;
        } else {
          ExpectOptimalStream(**planner, run, oracle.cost);
          ++solved;
        }
      }
    }
  }
  EXPECT_GT(solved, 0u);
  RecordProperty("solved_runs", static_cast<int>(solved));
  RecordProperty("infeasible_runs", static_cast<int>(infeasible));
}

TEST_P(PaperSceneTest, LtlHeuristicIsConsistentOnEveryAnchorEdge) {
  const auto& lm = scene_->missions[0];
  auto planner =
      MissionPlanner::Create(scene_->graph, lm.labeling, lm.mission.propositions, lm.mission.hoa_dfa, nullptr);
  ASSERT_TRUE(planner.ok()) << planner.status();
  const AutomatonTable& a = (*planner)->automaton();
  // A sample of live automaton states: the initial one and every fourth other.
  std::vector<uint32_t> qs;
  for (uint32_t q = 0; q < a.num_states; ++q) {
    if (!a.dead[q] && (q == a.initial || q % 4 == 0)) qs.push_back(q);
  }
  const testing::EdgeCheck check = testing::CheckHeuristicConsistency(**planner, 1, qs);
  EXPECT_GT(check.checked, (*planner)->graph().num_nodes());
  EXPECT_EQ(check.violations, 0u);
}

TEST_P(PaperSceneTest, OwnDfaAndImportedSpotAutomatonGiveTheSameOptima) {
  for (const auto& lm : scene_->missions) {
    SCOPED_TRACE(absl::StrCat("mission ", lm.mission.number));
    ltl::FormulaStore store;
    // Over the formula's own atoms: Spot may have simplified some out of its automaton (Allensville 3's p3).
    auto own = ltl::CompileMission(store, ltl::Syntax::kSpotPrefix, lm.mission.spot_formula);
    ASSERT_TRUE(own.ok()) << own.status();
    std::vector<scene::Proposition> own_props;
    std::vector<std::string> own_names;
    for (const std::string& alias : own->dfa.propositions()) {
      ASSERT_TRUE(lm.mission.described.contains(alias)) << alias;
      own_props.push_back(lm.mission.described.at(alias));
      own_names.push_back(scene::FormatProposition(own_props.back()));
    }
    auto own_labeling = scene::ComputeLabeling(scene_->graph, own_props);
    ASSERT_TRUE(own_labeling.ok()) << own_labeling.status();
    auto own_planner = MissionPlanner::Create(scene_->graph, *own_labeling, own_names, own->dfa, nullptr);
    ASSERT_TRUE(own_planner.ok()) << own_planner.status();
    // The imported automaton's optima: from the shared oracle answers, or a planner made for the oracle only.
    std::unique_ptr<MissionPlanner> hoa_planner;
    for (size_t si = 0; si < scene_->starts.size(); ++si) {
      const auto& cell = scene_->starts[si];
      auto start = ResolveStartCell(scene_->graph, cell[0], cell[1], static_cast<uint64_t>(cell[2]));
      if (!start.ok()) continue;
      const OracleResult* cached = scene_->CachedOracle(lm.mission.number, static_cast<int>(si));
      if (cached == nullptr && hoa_planner == nullptr) {
        auto made =
            MissionPlanner::Create(scene_->graph, lm.labeling, lm.mission.propositions, lm.mission.hoa_dfa, nullptr);
        ASSERT_TRUE(made.ok()) << made.status();
        hoa_planner = *std::move(made);
      }
      const OracleResult& ref =
          cached != nullptr ? *cached : scene_->Oracle(lm.mission.number, static_cast<int>(si), *hoa_planner, *start);
      testing::ExpectPlanEndsAtTheOracle(**own_planner, *start, ref);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, PaperSceneTest, ::testing::Values("Allensville", "Benevolence"));

// Specific reasons for requests that cannot be planned.
class PaperInfeasibleTest : public ::testing::Test {
 protected:
  const LoadedPaperScene* Scene(const std::string& name) {
    std::string why;
    const LoadedPaperScene* s = GetPaperScene(name, &why);
    if (s == nullptr && !why.empty()) skip_ = why;
    return s;
  }
  std::string skip_;
};

TEST_F(PaperInfeasibleTest, StartOnAnObstacleNamesTheNearestFreeCell) {
  const LoadedPaperScene* s = Scene("Allensville");
  if (s == nullptr) GTEST_SKIP() << skip_;
  const auto& cell = s->starts[2];  // inside the inflated obstacles (README)
  auto start = ResolveStartCell(s->graph, cell[0], cell[1], static_cast<uint64_t>(cell[2]));
  ASSERT_FALSE(start.ok());
  EXPECT_EQ(start.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(start.status().message().find("start not free"), std::string::npos);
  EXPECT_NE(start.status().message().find("nearest free cell is (row "), std::string::npos) << start.status();
}

TEST_F(PaperInfeasibleTest, StartOutsideTheMapIsOutOfRange) {
  const LoadedPaperScene* s = Scene("Allensville");
  if (s == nullptr) GTEST_SKIP() << skip_;
  auto start = ResolveStartCell(s->graph, -3, 100000, 0);
  ASSERT_FALSE(start.ok());
  EXPECT_EQ(start.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_NE(start.status().message().find("outside the map"), std::string::npos) << start.status();
}

TEST_F(PaperInfeasibleTest, StartLabelThatViolatesTheMissionIsReported) {
  const LoadedPaperScene* s = Scene("Allensville");
  if (s == nullptr) GTEST_SKIP() << skip_;
  const auto& lm = s->missions[2];  // mission 3 demands p1 & p2 on the first cell
  auto planner = MissionPlanner::Create(s->graph, lm.labeling, lm.mission.propositions, lm.mission.hoa_dfa, nullptr);
  ASSERT_TRUE(planner.ok());
  const auto& cell = s->starts[1];
  auto start = ResolveStartCell(s->graph, cell[0], cell[1], static_cast<uint64_t>(cell[2]));
  ASSERT_TRUE(start.ok()) << start.status();
  auto outcome = (*planner)->Plan(*start, {}, nullptr);
  ASSERT_TRUE(outcome.ok());
  EXPECT_EQ(outcome->status, search::SearchStatus::kInfeasible);
  EXPECT_NE(outcome->reason.find("start's own label already violates the mission"), std::string::npos)
      << outcome->reason;
}

TEST_F(PaperInfeasibleTest, UnreachableAcceptanceSaysHowFarTheSearchGot) {
  const LoadedPaperScene* s = Scene("Benevolence");
  if (s == nullptr) GTEST_SKIP() << skip_;
  const auto& lm = s->missions[0];  // mission 1 from start 3: every way off floor 2 crosses a forbidden room
  auto planner =
      MissionPlanner::Create(s->graph, lm.labeling, lm.mission.propositions, lm.mission.hoa_dfa, &lm.mission.guide);
  ASSERT_TRUE(planner.ok());
  const auto& cell = s->starts[3];
  auto start = ResolveStartCell(s->graph, cell[0], cell[1], static_cast<uint64_t>(cell[2]));
  ASSERT_TRUE(start.ok()) << start.status();
  auto outcome = (*planner)->Plan(*start, {}, nullptr);
  ASSERT_TRUE(outcome.ok());
  EXPECT_EQ(outcome->status, search::SearchStatus::kInfeasible);
  EXPECT_NE(outcome->reason.find("the mission still needs"), std::string::npos) << outcome->reason;
  EXPECT_NE(outcome->reason.find("forbids"), std::string::npos) << outcome->reason;
}

TEST(UnsatisfiableMissionTest, CompilingAnUnsatisfiableFormulaIsAnError) {
  ltl::FormulaStore store;
  auto m = ltl::CompileMission(store, ltl::Syntax::kSpotPrefix, "& F p1 G ! p1");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(absl::AsciiStrToLower(m.status().message()).find("unsatisfiable"), std::string::npos) << m.status();
}

}  // namespace
}  // namespace sgplan::plan
