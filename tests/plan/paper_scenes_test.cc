// Both paper scenes, all 5 missions x 5 starts: every configuration ends at the oracle's optimum (relative
// 1e-9), which agrees with exact-results.json (same status, cost within 0.5%); every streamed path passes the
// independent validator, costs never increase along the stream and every proven bound holds. Also: h_LTL is
// consistent on every anchor edge of a real scene, our own DFA and the imported Spot automaton give the same
// optima, and infeasible requests say why.
#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/ltl/mission.h"
#include "core/plan/mission_planner.h"
#include "core/plan/path_validator.h"
#include "core/plan/start_cell.h"
#include "tests/plan/paper_scene_fixture.h"

namespace sgplan::plan {
namespace {

using testing::GetPaperScene;
using testing::LoadedPaperScene;

class PaperSceneTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    std::string why;
    scene_ = GetPaperScene(GetParam(), &why);
    if (scene_ == nullptr && !why.empty()) GTEST_SKIP() << why;
    ASSERT_NE(scene_, nullptr);
  }
  const LoadedPaperScene* scene_ = nullptr;
};

std::vector<uint32_t> Nodes(const PlanUpdate& u) {
  std::vector<uint32_t> nodes;
  for (const Waypoint& w : u.path) nodes.push_back(w.node);
  return nodes;
}
std::vector<uint32_t> States(const PlanUpdate& u) {
  std::vector<uint32_t> states;
  for (const Waypoint& w : u.path) states.push_back(w.automaton_state);
  return states;
}

// One configuration's run: its outcome and every streamed update.
struct ConfigRun {
  PlannerConfig config = PlannerConfig::kAll;
  absl::StatusOr<PlanOutcome> outcome = absl::UnknownError("not run");
  std::vector<PlanUpdate> stream;
};

// Plans every configuration from one start on two threads: with its fields precomputed, a MissionPlanner is
// read-only during Plan(), so concurrent requests are safe (and this is the test that shows it).
std::vector<ConfigRun> RunAllConfigs(MissionPlanner& planner, scene::NodeIndex start) {
  std::vector<ConfigRun> runs;
  for (PlannerConfig config : kAllPlannerConfigs) {
    runs.emplace_back();
    runs.back().config = config;
  }
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < runs.size();) {
      PlanOptions opt;
      opt.config = runs[i].config;
      runs[i].outcome = planner.Plan(start, opt, [&runs, i](const PlanUpdate& u) { runs[i].stream.push_back(u); });
    }
  };
  std::thread helper(work);
  work();
  helper.join();
  return runs;
}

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
      for (ConfigRun& run : RunAllConfigs(**planner, *start)) {
        SCOPED_TRACE(std::string(PlannerConfigName(run.config)));
        const std::vector<PlanUpdate>& stream = run.stream;
        ASSERT_TRUE(run.outcome.ok()) << run.outcome.status();
        const PlanOutcome& outcome = *run.outcome;
        if (!oracle.feasible) {
          EXPECT_EQ(outcome.status, SearchStatus::kInfeasible);
          EXPECT_FALSE(outcome.reason.empty());
          EXPECT_TRUE(stream.empty());
          ++infeasible;
          continue;
        }
        ASSERT_EQ(outcome.status, SearchStatus::kOptimal);
        ASSERT_FALSE(stream.empty());
        EXPECT_NEAR(stream.back().cost, oracle.cost, 1e-9 * oracle.cost);
        EXPECT_EQ(stream.back().bound, 1.0);
        for (size_t i = 0; i < stream.size(); ++i) {
          const absl::Status valid =
              ValidatePath((*planner)->Validator(), Nodes(stream[i]), stream[i].cost, States(stream[i]));
          EXPECT_TRUE(valid.ok()) << "update " << i << ": " << valid;
          EXPECT_LE(stream[i].cost, stream[i].bound * oracle.cost * (1 + 1e-9));
          if (i > 0) {
            EXPECT_LE(stream[i].cost, stream[i - 1].cost);
          }
        }
        ++solved;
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
  const ProductGraph& g = (*planner)->graph();
  const AutomatonTable& a = (*planner)->automaton();
  const LtlHeuristic& h = (*planner)->ltl_heuristic();
  // A sample of live automaton states: the initial one and every fourth other.
  std::vector<uint32_t> qs;
  for (uint32_t q = 0; q < a.num_states; ++q) {
    if (!a.dead[q] && (q == a.initial || q % 4 == 0)) qs.push_back(q);
  }
  uint64_t checked = 0, violations = 0;
  for (uint32_t v = 0; v < g.num_nodes(); ++v) {
    for (uint32_t q : qs) {
      const double hv = h.NodeValue(v, q);
      for (uint64_t e = g.edge_offsets[v]; e < g.edge_offsets[v + 1]; ++e) {
        const uint32_t t = g.edge_targets[e];
        const uint32_t tq = a.Next(q, g.node_label[t]);
        if (a.dead[tq]) continue;
        ++checked;
        if (hv > g.edge_costs[e] + h.NodeValue(t, tq)) ++violations;
      }
    }
  }
  EXPECT_GT(checked, g.num_nodes());
  EXPECT_EQ(violations, 0u);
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
      PlanOptions opt;
      opt.config = PlannerConfig::kNoLlm;
      auto outcome = (*own_planner)->Plan(*start, opt, nullptr);
      ASSERT_TRUE(outcome.ok());
      if (!ref.feasible) {
        EXPECT_EQ(outcome->status, SearchStatus::kInfeasible);
        continue;
      }
      ASSERT_EQ(outcome->status, SearchStatus::kOptimal);
      EXPECT_NEAR(outcome->best.cost, ref.cost, 1e-9 * ref.cost);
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
  EXPECT_EQ(outcome->status, SearchStatus::kInfeasible);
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
  EXPECT_EQ(outcome->status, SearchStatus::kInfeasible);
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
