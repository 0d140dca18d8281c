// Integration: Plan, ValidatePath, RenderPlan and GetStats on a real sgplan-server — a paper mission compiled
// from its Spot formula and ap_desc.yaml aliases against exact-results.json, the demo missions against an
// in-process Dijkstra oracle, every streamed path re-checked by ValidatePath, rendered images that parse, the
// errors a client can cause, counters that move, and a Plan stream as JSON through server reflection.
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "core/plan/mission_planner.h"
#include "core/scene/generator.h"
#include "core/scene/labeling.h"
#include "core/scene/native_format.h"
#include "tests/support/paper_mission.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::RunCommand;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::sgplan::testing::TempDir;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
const std::string kReflect = std::string(SGPLAN_SOURCE_DIR) + "/tests/tools/grpc_reflect.py";
const std::string kPaperScenes =
    std::filesystem::path(std::string(SGPLAN_SHARED_DIR) + "/data/paper-scenes").lexically_normal().string();

bool HavePaperScenes() { return std::filesystem::exists(kPaperScenes + "/Allensville/building.yaml"); }

struct DemoMission {
  const char* id;
  const char* formula;
  uint64_t start;
};
// scripts/demo.sh's missions over the bundled demo building.
const DemoMission kDemoMissions[] = {
    {"demo-1", "F(enter(room_20) & F reach(object_32))", 0},
    {"demo-2", "F reach(object_14) & G !enter(room_6)", 9000},
    {"demo-3", "F reach(object_36) & F reach(object_26) & G !enter(room_33)", 100},
};

// The optimum of `formula` from `start` on `graph` by plain Dijkstra over V x Q, computed in this process.
absl::StatusOr<double> OracleCost(const scene::SceneGraph& graph, const std::string& formula, uint64_t start) {
  ltl::FormulaStore store;
  absl::StatusOr<ltl::FormulaId> f = ltl::ParseFormula(ltl::Syntax::kInfix, formula, store);
  if (!f.ok()) return f.status();
  std::vector<std::string> propositions = store.Atoms(*f);
  absl::StatusOr<scene::Labeling> labeling = scene::ComputeLabeling(graph, propositions);
  if (!labeling.ok()) return labeling.status();
  absl::StatusOr<ltl::Dfa> dfa = ltl::BuildDfa(store, *f, propositions);
  if (!dfa.ok()) return dfa.status();
  absl::StatusOr<std::unique_ptr<plan::MissionPlanner>> planner =
      plan::MissionPlanner::Create(graph, *labeling, propositions, *dfa, nullptr);
  if (!planner.ok()) return planner.status();
  const plan::OracleResult oracle = (*planner)->SolveWithOracle(static_cast<scene::NodeIndex>(start));
  if (!oracle.feasible) return absl::NotFoundError("infeasible");
  return oracle.cost;
}

class ServicePlanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<std::string> args;
    if (HavePaperScenes()) {
      args = {"--data-root", kPaperScenes};
    }
    server_ = new ServerProcess(kServer, args);
    ASSERT_TRUE(server_->Start()) << server_->output();
    auto stub = NewPlannerStub(server_->address());
    const grpc::Status status = testing::LoadDemoScene(*stub, "demo");
    ASSERT_TRUE(status.ok()) << status.error_message();
    for (const DemoMission& m : kDemoMissions) {
      const grpc::Status compiled = testing::CompileFormula(*stub, "demo", m.id, m.formula);
      ASSERT_TRUE(compiled.ok()) << m.formula << ": " << compiled.error_message();
    }
  }
  static void TearDownTestSuite() { delete server_; }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }

  // ValidatePath of a streamed path: valid, accepted, and at the cost the update claimed.
  void ExpectValid(const std::string& scene_id, const std::string& mission_id, const v1::PlanUpdate& update) {
    v1::ValidatePathRequest request;
    request.set_scene_id(scene_id);
    request.set_mission_id(mission_id);
    for (const v1::Waypoint& w : update.path()) request.add_nodes(w.node());
    request.set_claimed_cost(update.cost());
    auto context = ContextWithTimeout(std::chrono::seconds(30));
    v1::ValidatePathResponse response;
    const grpc::Status status = stub_->ValidatePath(context.get(), request, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_TRUE(response.valid()) << mission_id << " iteration " << update.iteration() << ": " << response.reason();
    EXPECT_TRUE(response.accepted()) << mission_id;
    EXPECT_NEAR(response.cost(), update.cost(), 1e-6 * std::max(1.0, update.cost())) << mission_id;
  }

  // Anytime contract: at least one IMPROVED then a final OPTIMAL, costs never increase, bounds >= 1.
  void ExpectAnytimeStream(const PlanRun& run, const std::string& what) {
    ASSERT_TRUE(run.status.ok()) << what << ": " << run.status.error_message();
    ASSERT_GE(run.updates.size(), 2u) << what;
    for (size_t i = 0; i + 1 < run.updates.size(); ++i) {
      EXPECT_EQ(run.updates[i].status(), v1::IMPROVED) << what << " update " << i;
      EXPECT_LE(run.updates[i + 1].cost(), run.updates[i].cost() + 1e-9) << what << " update " << i;
      EXPECT_GE(run.updates[i].suboptimality_bound(), 1.0 - 1e-9) << what;
      EXPECT_FALSE(run.updates[i].path().empty()) << what;
    }
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << what << ": " << run.updates.back().message();
    EXPECT_NEAR(run.updates.back().suboptimality_bound(), 1.0, 1e-9) << what;
  }

  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

ServerProcess* ServicePlanTest::server_ = nullptr;

TEST_F(ServicePlanTest, DemoMissionsStreamToTheOracleOptimumAndEveryPathValidates) {
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  for (const DemoMission& m : kDemoMissions) {
    absl::StatusOr<double> oracle = OracleCost(*demo, m.formula, m.start);
    ASSERT_TRUE(oracle.ok()) << m.formula << ": " << oracle.status();
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id(m.id);
    request.set_start_node(m.start);
    request.set_config(v1::ALL);
    const PlanRun run = RunPlan(*stub_, request);
    ExpectAnytimeStream(run, m.id);
    if (run.updates.empty()) continue;
    const v1::PlanUpdate& last = run.updates.back();
    EXPECT_NEAR(last.cost(), *oracle, 1e-6 * *oracle) << m.id;
    EXPECT_EQ(last.config(), "ALL");
    EXPECT_GT(last.expansions(), 0u);
    ASSERT_FALSE(last.path().empty());
    EXPECT_EQ(last.path(0).node(), m.start) << m.id;
    for (const v1::PlanUpdate& update : run.updates) ExpectValid("demo", m.id, update);
  }
}

TEST_F(ServicePlanTest, EveryConfigurationReachesTheSameOptimum) {
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok());
  const DemoMission& m = kDemoMissions[2];
  absl::StatusOr<double> oracle = OracleCost(*demo, m.formula, m.start);
  ASSERT_TRUE(oracle.ok()) << oracle.status();
  for (v1::PlannerConfig config : {v1::NO_LLM, v1::ASTAR, v1::OCC, v1::OBJ, v1::ROOM, v1::FLR}) {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id(m.id);
    request.set_start_node(m.start);
    request.set_config(config);
    const PlanRun run = RunPlan(*stub_, request);
    ASSERT_TRUE(run.status.ok()) << v1::PlannerConfig_Name(config) << ": " << run.status.error_message();
    ASSERT_FALSE(run.updates.empty());
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << v1::PlannerConfig_Name(config);
    EXPECT_NEAR(run.updates.back().cost(), *oracle, 1e-6 * *oracle) << v1::PlannerConfig_Name(config);
    EXPECT_EQ(run.updates.back().config(), v1::PlannerConfig_Name(config));
  }
}

// Loads a paper scene (radii from its README), compiles one of its missions from the Spot formula and the
// ap_desc.yaml aliases, plans from one of its starts and checks the stream against exact-results.json. Returns
// the request, for further calls from other starts.
v1::PlanRequest PlanPaperCase(
    v1::ScenePlanner::Stub& stub, const std::string& scene, int number, int start,
    const std::function<void(const std::string&, const std::string&, const v1::PlanUpdate&)>& validate) {
  v1::PlanRequest request;
  absl::StatusOr<std::vector<plan::ExactResult>> exact = plan::LoadExactResults(kPaperScenes + "/exact-results.json");
  EXPECT_TRUE(exact.ok()) << exact.status();
  absl::StatusOr<plan::PaperMission> paper =
      plan::LoadPaperMission(absl::StrCat(kPaperScenes, "/", scene, "/missions/", number), number);
  EXPECT_TRUE(paper.ok()) << paper.status();
  absl::StatusOr<std::vector<std::array<int32_t, 3>>> starts =
      plan::LoadPaperStarts(kPaperScenes + "/" + scene + "/initial_positions.yaml");
  EXPECT_TRUE(starts.ok()) << starts.status();
  if (!exact.ok() || !paper.ok() || !starts.ok()) return request;
  std::optional<double> expected;
  for (const plan::ExactResult& r : *exact) {
    if (r.scene == scene && r.mission == number && r.start == start) expected = r.optimal_cost;
  }
  EXPECT_TRUE(expected.has_value()) << scene << " " << number << " " << start;

  const plan::PaperRadii radii = plan::PaperRadiiFor(scene);
  v1::LoadSceneRequest load;
  load.set_scene_id(scene);
  load.set_path(scene);
  load.set_format(v1::REFERENCE_GRID);
  load.set_robot_radius(radii.robot_radius);
  load.set_object_reach_distance(radii.reach_distance);
  auto context = ContextWithTimeout(std::chrono::seconds(120));
  v1::SceneInfo info;
  grpc::Status status = stub.LoadScene(context.get(), load, &info);
  EXPECT_TRUE(status.ok()) << status.error_message();

  const std::string mission_id = absl::StrCat(scene, "-", number);
  v1::CompileMissionRequest compile;
  compile.set_scene_id(scene);
  compile.set_mission_id(mission_id);
  compile.set_formula(paper->spot_formula);
  compile.set_syntax(v1::SPOT_PREFIX);
  for (size_t i = 0; i < paper->aliases.size(); ++i) {
    (*compile.mutable_propositions())[paper->aliases[i]] = paper->propositions[i];
  }
  context = ContextWithTimeout(std::chrono::seconds(60));
  v1::Mission mission;
  status = stub.CompileMission(context.get(), compile, &mission);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(mission.propositions_size(), static_cast<int>(paper->propositions.size()));

  const auto cell = (*starts)[static_cast<size_t>(start)];
  request.set_scene_id(scene);
  request.set_mission_id(mission_id);
  request.mutable_start_cell()->set_row(cell[0]);
  request.mutable_start_cell()->set_col(cell[1]);
  request.mutable_start_cell()->set_floor(cell[2]);
  const PlanRun run = RunPlan(stub, request);
  const std::string what = absl::StrCat(scene, " mission ", number, " start ", start);
  EXPECT_TRUE(run.status.ok()) << what << ": " << run.status.error_message();
  EXPECT_GE(run.updates.size(), 2u) << what;
  if (run.updates.empty() || !expected) return request;
  for (size_t i = 0; i + 1 < run.updates.size(); ++i) {
    EXPECT_EQ(run.updates[i].status(), v1::IMPROVED) << what;
    EXPECT_LE(run.updates[i + 1].cost(), run.updates[i].cost() + 1e-9) << what;
  }
  const v1::PlanUpdate& last = run.updates.back();
  EXPECT_EQ(last.status(), v1::OPTIMAL) << what << ": " << last.message();
  EXPECT_NEAR(last.cost(), *expected, 0.005 * *expected) << what;
  EXPECT_EQ(last.path(0).cell().row(), cell[0]) << what;
  EXPECT_EQ(last.path(0).cell().col(), cell[1]) << what;
  EXPECT_EQ(last.path(0).cell().floor(), cell[2]) << what;
  for (const v1::PlanUpdate& update : run.updates) validate(scene, mission_id, update);
  return request;
}

TEST_F(ServicePlanTest, PaperMissionFromItsSpotFormulaMatchesTheExactResult) {
  if (!HavePaperScenes()) GTEST_SKIP() << "paper scenes not found under " << kPaperScenes << " (SGPLAN_SHARED_DIR)";
  auto validate = [this](const std::string& s, const std::string& m, const v1::PlanUpdate& u) { ExpectValid(s, m, u); };
  v1::PlanRequest request = PlanPaperCase(*stub_, "Allensville", 1, 0, validate);

  // The paper's start 2 lies within the robot radius of an obstacle: refused with the reason and a way out.
  absl::StatusOr<std::vector<std::array<int32_t, 3>>> starts =
      plan::LoadPaperStarts(kPaperScenes + "/Allensville/initial_positions.yaml");
  ASSERT_TRUE(starts.ok()) << starts.status();
  request.mutable_start_cell()->set_row((*starts)[2][0]);
  request.mutable_start_cell()->set_col((*starts)[2][1]);
  const PlanRun refused = RunPlan(*stub_, request);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << refused.status.error_message();
  EXPECT_THAT(refused.status.error_message(), HasSubstr("PlanRequest.start_cell"));
  EXPECT_THAT(refused.status.error_message(), HasSubstr("within the robot radius"));
  EXPECT_THAT(refused.status.error_message(), HasSubstr("nearest free cell"));
  EXPECT_TRUE(refused.updates.empty());
}

TEST_F(ServicePlanTest, ThreeFloorPaperSceneFromStartsOnTwoFloors) {
  if (!HavePaperScenes()) GTEST_SKIP() << "paper scenes not found under " << kPaperScenes << " (SGPLAN_SHARED_DIR)";
  auto validate = [this](const std::string& s, const std::string& m, const v1::PlanUpdate& u) { ExpectValid(s, m, u); };
  PlanPaperCase(*stub_, "Benevolence", 2, 3, validate);  // starts on floor 2
  PlanPaperCase(*stub_, "Benevolence", 2, 0, validate);  // starts on floor 0
}

TEST_F(ServicePlanTest, RenderPlanGivesSvgAndPngPerFloor) {
  v1::PlanRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("demo-1");
  request.set_start_node(0);
  const PlanRun run = RunPlan(*stub_, request);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  v1::RenderPlanRequest render;
  render.set_scene_id("demo");
  render.set_mission_id("demo-1");
  for (const v1::Waypoint& w : run.updates.back().path()) render.add_nodes(w.node());

  for (const std::string format : {"svg", "png"}) {
    render.set_image_format(format);
    auto context = ContextWithTimeout(std::chrono::seconds(60));
    v1::RenderPlanResponse response;
    const grpc::Status status = stub_->RenderPlan(context.get(), render, &response);
    ASSERT_TRUE(status.ok()) << format << ": " << status.error_message();
    ASSERT_EQ(response.floors_size(), 2) << format;  // demo-1 goes upstairs: both floors are drawn
    for (const v1::RenderedFloor& floor : response.floors()) {
      const std::string& image = floor.image();
      if (format == "png") {
        EXPECT_EQ(floor.mime_type(), "image/png");
        ASSERT_GE(image.size(), 33u);
        EXPECT_EQ(image.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
        EXPECT_EQ(image.substr(12, 4), "IHDR");
        EXPECT_EQ(image.substr(image.size() - 8, 4), "IEND");
      } else {
        EXPECT_EQ(floor.mime_type(), "image/svg+xml");
        const size_t root = image.find("<svg");
        ASSERT_NE(root, std::string::npos);
        EXPECT_THAT(image.substr(root, image.find('>', root) - root),
                    HasSubstr("xmlns=\"http://www.w3.org/2000/svg\""));
        EXPECT_NE(image.rfind("</svg>"), std::string::npos);
        EXPECT_THAT(image, HasSubstr("<polyline points=\""));  // the path
      }
    }
  }
  render.set_image_format("gif");
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  v1::RenderPlanResponse response;
  const grpc::Status status = stub_->RenderPlan(context.get(), render, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("RenderPlanRequest.image_format"));
}

TEST_F(ServicePlanTest, ValidatePathRejectsABrokenPath) {
  v1::ValidatePathRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("demo-1");
  request.add_nodes(0);
  request.add_nodes(9000);  // not a neighbour of node 0
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  v1::ValidatePathResponse response;
  grpc::Status status = stub_->ValidatePath(context.get(), request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_FALSE(response.valid());
  EXPECT_FALSE(response.reason().empty());

  request.add_nodes(1u << 30);
  context = ContextWithTimeout(std::chrono::seconds(10));
  status = stub_->ValidatePath(context.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("ValidatePathRequest.nodes[2]"));
}

TEST_F(ServicePlanTest, RequestErrorsNameTheFieldOrToken) {
  auto compile = [this](const std::string& formula, v1::Mission* mission) {
    v1::CompileMissionRequest request;
    request.set_scene_id("demo");
    request.set_formula(formula);
    auto context = ContextWithTimeout(std::chrono::seconds(10));
    return stub_->CompileMission(context.get(), request, mission);
  };
  v1::Mission mission;
  grpc::Status status = compile("F (reach(object_32) & ) U", &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("CompileMissionRequest.formula"));
  EXPECT_THAT(status.error_message(), HasSubstr("')'"));
  status = compile("F reach(object_32) && G", &mission);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("CompileMissionRequest.formula"));
  status = compile("F reach(object_99999)", &mission);
  EXPECT_NE(status.error_code(), grpc::StatusCode::OK);
  EXPECT_THAT(status.error_message(), HasSubstr("object_99999"));

  v1::PlanRequest plan;
  plan.set_scene_id("demo");
  plan.set_mission_id("no-such-mission");
  plan.set_start_node(0);
  PlanRun run = RunPlan(*stub_, plan);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(run.status.error_message(), HasSubstr("no-such-mission"));

  plan.set_mission_id("demo-1");
  plan.set_start_node(1u << 30);
  run = RunPlan(*stub_, plan);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("PlanRequest.start_node"));

  plan.clear_start();
  run = RunPlan(*stub_, plan);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("PlanRequest.start"));

  plan.set_start_node(0);
  plan.set_time_limit_s(-1);
  run = RunPlan(*stub_, plan);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("PlanRequest.time_limit_s"));
  plan.set_time_limit_s(601);  // over the default --max-plan-seconds 600
  run = RunPlan(*stub_, plan);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(run.status.error_message(), HasSubstr("--max-plan-seconds"));

  // A demo-scene start cell on a wall: refused with the reason.
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok());
  plan.set_time_limit_s(0);
  plan.mutable_start_cell()->set_row(0);
  plan.mutable_start_cell()->set_col(0);
  plan.mutable_start_cell()->set_floor(static_cast<int32_t>(demo->entity(demo->floors()[0]).id));
  run = RunPlan(*stub_, plan);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << run.status.error_message();
  EXPECT_THAT(run.status.error_message(), HasSubstr("start not free"));
}

TEST_F(ServicePlanTest, InfeasibleMissionEndsWithAReason) {
  v1::CompileMissionRequest compile;
  compile.set_scene_id("demo");
  compile.set_mission_id("demo-infeasible");
  // Every route to the kitchen runs through the corridor the mission forbids.
  compile.set_formula("F enter(room_20) & G !enter(room_2)");
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  v1::Mission mission;
  grpc::Status status = stub_->CompileMission(context.get(), compile, &mission);
  ASSERT_TRUE(status.ok()) << status.error_message();
  v1::PlanRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("demo-infeasible");
  request.set_start_node(0);
  const PlanRun run = RunPlan(*stub_, request);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_EQ(run.updates.size(), 1u);
  EXPECT_EQ(run.updates[0].status(), v1::INFEASIBLE);
  EXPECT_FALSE(run.updates[0].message().empty());
  EXPECT_TRUE(run.updates[0].path().empty());
}

TEST_F(ServicePlanTest, GetStatsCountersMove) {
  auto stats = [this] {
    auto context = ContextWithTimeout(std::chrono::seconds(10));
    v1::ServerStats response;
    EXPECT_TRUE(stub_->GetStats(context.get(), v1::GetStatsRequest(), &response).ok());
    return response;
  };
  auto calls = [](const v1::ServerStats& s, const std::string& method) {
    for (const v1::MethodStats& m : s.methods()) {
      if (m.method() == method) return std::make_pair(m.calls(), m.errors());
    }
    return std::make_pair(uint64_t{0}, uint64_t{0});
  };
  const v1::ServerStats before = stats();
  v1::PlanRequest request;
  request.set_scene_id("demo");
  request.set_mission_id("demo-2");
  request.set_start_node(9000);
  const PlanRun ok = RunPlan(*stub_, request);
  ASSERT_TRUE(ok.status.ok()) << ok.status.error_message();
  request.set_mission_id("no-such-mission");
  const PlanRun failed = RunPlan(*stub_, request);
  ASSERT_EQ(failed.status.error_code(), grpc::StatusCode::NOT_FOUND);
  const v1::ServerStats after = stats();

  EXPECT_EQ(after.plans_started(), before.plans_started() + 1);
  EXPECT_EQ(after.plans_finished(), before.plans_finished() + 1);
  EXPECT_EQ(after.plans_optimal(), before.plans_optimal() + 1);
  EXPECT_EQ(after.expansions(), before.expansions() + ok.updates.back().expansions());
  EXPECT_EQ(calls(after, "Plan").first, calls(before, "Plan").first + 2);
  EXPECT_EQ(calls(after, "Plan").second, calls(before, "Plan").second + 1);
  EXPECT_EQ(calls(after, "GetStats").first, calls(before, "GetStats").first + 1);
  EXPECT_EQ(after.plans_running(), 0u);
  EXPECT_EQ(after.plans_queued(), 0u);
  EXPECT_GE(after.scenes_loaded(), 1u);
  EXPECT_GT(after.scene_memory_bytes(), 0u);
  EXPECT_GT(after.uptime_s(), before.uptime_s());
}

TEST_F(ServicePlanTest, ReflectionClientStreamsAPlanAsJson) {
  std::string output;
  const int rc = RunCommand({"/usr/bin/python3", kReflect, "call", server_->address(), "sgplan.v1.ScenePlanner/Plan",
                             R"({"sceneId": "demo", "missionId": "demo-1", "startNode": "0", "config": "ALL"})"},
                            &output);
  ASSERT_EQ(rc, 0) << output;
  std::vector<std::string> lines;
  for (size_t begin = 0, end; begin < output.size(); begin = end + 1) {
    end = output.find('\n', begin);
    if (end == std::string::npos) end = output.size();
    if (output.compare(begin, 1, "{") == 0) lines.push_back(output.substr(begin, end - begin));
  }
  ASSERT_GE(lines.size(), 2u) << output;
  EXPECT_THAT(lines.front(), HasSubstr("\"status\": \"IMPROVED\""));
  EXPECT_THAT(lines.back(), HasSubstr("\"status\": \"OPTIMAL\""));
  EXPECT_THAT(lines.back(), HasSubstr("\"path\": ["));

  output.clear();
  ASSERT_EQ(RunCommand({"/usr/bin/python3", kReflect, "call", server_->address(), "sgplan.v1.ScenePlanner/GetScene",
                        R"({"sceneId": "demo"})"},
                       &output),
            0)
      << output;
  EXPECT_THAT(output, HasSubstr("\"attributeHierarchyYaml\""));
  output.clear();
  EXPECT_EQ(RunCommand({"/usr/bin/python3", kReflect, "call", server_->address(), "sgplan.v1.ScenePlanner/GetScene",
                        R"({"sceneId": "absent"})"},
                       &output),
            1);
  EXPECT_THAT(output, HasSubstr("NOT_FOUND"));
}

}  // namespace
}  // namespace sgplan
