// A mission part-way done, on a generated building the planner was never tuned on: continuing from any
// (node, automaton state) of an optimal path gives the optimum of the rest of the mission (our oracle started
// there); a travelled prefix replays to the state the waypoints reported, and the prefix plus the continued plan
// validates as one path of the whole mission; a travelled path that breaks the mission's G clause is refused.
#include "core/plan/mission_progress.h"

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/plan/mission_planner.h"
#include "core/plan/path_validator.h"
#include "tests/plan/generated_mission.h"

namespace sgplan::plan {
namespace {

// A three-floor building (seed 23) and "reach one object, then another, never entering a third room".
struct Problem : testing::GeneratedMission {
  std::unique_ptr<MissionPlanner> planner;
  std::string avoided_room;  // the G clause's room
};

const Problem& GetProblem() {
  static const Problem* problem = [] {
    auto p = std::make_unique<Problem>();
    testing::BuildGeneratedMission(
        scene::GeneratorParams::ForNodeCount(60000, 3, 23),
        [&](const auto& scene) {
          const auto objects = scene.objects();
          const auto rooms = scene.rooms();
          p->avoided_room = absl::StrCat("enter(room_", scene.entity(rooms[rooms.size() / 2]).id, ")");
          const std::string first = absl::StrCat("reach(object_", scene.entity(objects[3]).id, ")");
          const std::string second = absl::StrCat("reach(object_", scene.entity(objects[objects.size() - 5]).id, ")");
          return absl::StrCat("F (", first, " & F ", second, ") & G !", p->avoided_room);
        },
        p.get());
    auto planner = MissionPlanner::Create(p->scene, p->labeling, p->props, p->dfa, nullptr);
    EXPECT_TRUE(planner.ok()) << planner.status();
    p->planner = *std::move(planner);
    return p.release();
  }();
  return *problem;
}

scene::NodeIndex Start() { return static_cast<scene::NodeIndex>(GetProblem().scene.num_nodes() / 7); }

std::vector<uint32_t> Nodes(const std::vector<Waypoint>& path) {
  std::vector<uint32_t> nodes;
  for (const Waypoint& w : path) nodes.push_back(w.node);
  return nodes;
}

PlanOutcome PlanOptimally(const Problem& p, std::optional<uint32_t> state, scene::NodeIndex from, bool walk) {
  PlanOptions options;
  options.walk_cost_to_go = walk;
  auto outcome = state ? p.planner->PlanFrom(from, *state, options, nullptr) : p.planner->Plan(from, options, nullptr);
  EXPECT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_EQ(outcome->status, search::SearchStatus::kOptimal);
  return *outcome;
}

bool Violated(uint32_t q) { return GetProblem().dfa.is_sink(q); }

TEST(MissionProgressTest, ContinuingFromEveryStateOfAnOptimalPathGivesTheOptimumOfTheRest) {
  const Problem& p = GetProblem();
  const PlanOutcome whole = PlanOptimally(p, std::nullopt, Start(), true);
  const std::vector<Waypoint>& path = whole.best.path;
  ASSERT_GT(path.size(), 10u);
  const ValidatorInputs inputs = p.planner->Validator();
  double travelled = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    if (k > 0) {
      const std::vector<uint32_t> step = {path[k - 1].node, path[k].node};
      auto replay = ReplayTravelled(inputs, Violated, p.props, step);
      ASSERT_TRUE(replay.ok()) << replay.status();
      travelled += replay->cost;
    }
    // Every automaton change, and about 12 points between them: each a (node, state) to continue from.
    const bool state_changes = k + 1 < path.size() && path[k + 1].automaton_state != path[k].automaton_state;
    if (!state_changes && k % (path.size() / 12) != 0) continue;
    SCOPED_TRACE(absl::StrCat("waypoint ", k, ": node ", path[k].node, ", state ", path[k].automaton_state));
    const OracleResult oracle =
        SolveWithDijkstraFrom(p.planner->graph(), p.planner->automaton(), path[k].node, path[k].automaton_state);
    ASSERT_TRUE(oracle.feasible);
    EXPECT_NEAR(oracle.cost, whole.best.cost - travelled, 1e-9 * whole.best.cost);
    for (bool walk : {true, false}) {
      SCOPED_TRACE(walk ? "walked" : "searched");
      const PlanOutcome rest = PlanOptimally(p, path[k].automaton_state, path[k].node, walk);
      EXPECT_NEAR(rest.best.cost, oracle.cost, 1e-9 * whole.best.cost);
      ASSERT_FALSE(rest.best.path.empty());
      EXPECT_EQ(rest.best.path.front().node, path[k].node);
      EXPECT_EQ(rest.best.path.front().automaton_state, path[k].automaton_state);
    }
  }
}

TEST(MissionProgressTest, ATravelledPrefixReplaysToTheReportedStateAndWithTheRestValidatesAsTheWholeMission) {
  const Problem& p = GetProblem();
  const PlanOutcome whole = PlanOptimally(p, std::nullopt, Start(), true);
  const std::vector<uint32_t> nodes = Nodes(whole.best.path);
  const ValidatorInputs inputs = p.planner->Validator();
  for (size_t cut : {size_t{1}, nodes.size() / 3, nodes.size() / 2, nodes.size() - 1}) {
    SCOPED_TRACE(absl::StrCat("travelled ", cut, " of ", nodes.size(), " nodes"));
    const std::vector<uint32_t> prefix(nodes.begin(), nodes.begin() + static_cast<long>(cut));
    auto replay = ReplayTravelled(inputs, Violated, p.props, prefix);
    ASSERT_TRUE(replay.ok()) << replay.status();
    EXPECT_EQ(replay->state, whole.best.path[cut - 1].automaton_state);
    const PlanOutcome rest = PlanOptimally(p, replay->state, prefix.back(), true);
    std::vector<uint32_t> joined = prefix;
    const std::vector<uint32_t> continued = Nodes(rest.best.path);
    joined.insert(joined.end(), continued.begin() + 1, continued.end());
    EXPECT_TRUE(ValidatePath(inputs, joined, replay->cost + rest.best.cost).ok());
    EXPECT_NEAR(replay->cost + rest.best.cost, whole.best.cost, 1e-9 * whole.best.cost);
  }
}

TEST(MissionProgressTest, ATravelledPathIntoTheAvoidedRoomIsRefusedNamingTheStep) {
  const Problem& p = GetProblem();
  // A walk into the avoided room: the oracle's path of the mission "go there".
  ltl::FormulaStore store;
  auto into = ltl::CompileMission(store, ltl::Syntax::kInfix, absl::StrCat("F ", p.avoided_room));
  ASSERT_TRUE(into.ok()) << into.status();
  auto labeling = scene::ComputeLabeling(p.scene, into->propositions);
  ASSERT_TRUE(labeling.ok());
  auto planner = MissionPlanner::Create(p.scene, *labeling, into->propositions, into->dfa, nullptr);
  ASSERT_TRUE(planner.ok()) << planner.status();
  const OracleResult walk_in = (*planner)->SolveWithOracle(Start());
  ASSERT_TRUE(walk_in.feasible);

  auto replay = ReplayTravelled(p.planner->Validator(), Violated, p.props, walk_in.path_nodes);
  ASSERT_EQ(replay.status().code(), absl::StatusCode::kFailedPrecondition) << replay.status();
  const std::string message(replay.status().message());
  EXPECT_NE(message.find(absl::StrCat("[", walk_in.path_nodes.size() - 1, "] (node ", walk_in.path_nodes.back())),
            std::string::npos)
      << message;
  EXPECT_NE(message.find(p.avoided_room), std::string::npos) << message;
  EXPECT_NE(message.find("violates the mission"), std::string::npos) << message;
}

TEST(MissionProgressTest, ATravelledPathThatIsNotAWalkIsRefusedNamingTheStep) {
  const Problem& p = GetProblem();
  const PlanOutcome whole = PlanOptimally(p, std::nullopt, Start(), true);
  std::vector<uint32_t> nodes = Nodes(whole.best.path);
  nodes.resize(6);
  nodes[4] = nodes[1];  // 3 -> 1 is no edge of a shortest path's grid walk
  auto replay = ReplayTravelled(p.planner->Validator(), Violated, p.props, nodes);
  ASSERT_EQ(replay.status().code(), absl::StatusCode::kInvalidArgument) << replay.status();
  EXPECT_NE(replay.status().message().find("[3] -> [4]: no edge"), std::string::npos) << replay.status();
  EXPECT_EQ(ReplayTravelled(p.planner->Validator(), Violated, p.props, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace sgplan::plan
