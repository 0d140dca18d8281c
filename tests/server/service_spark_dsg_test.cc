// Integration: the shared Hydra scene graph (../shared/data/spark-dsg) through a real sgplan-server — loaded
// from a data root and inline, its counts, names and NodeSymbols; a chair-then-couch mission avoiding R(2)
// planned to OPTIMAL at the in-process Dijkstra oracle's cost, validated and rendered; a start cut off from the
// goal answered INFEASIBLE naming both; malformed files refused naming the node; and a `sgplan scene convert`
// round trip to the native format planning at the same cost.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/ltl/ltlf_to_dfa.h"
#include "core/ltl/syntax.h"
#include "core/plan/mission_planner.h"
#include "core/scene/labeling.h"
#include "core/scene/native_format.h"
#include "core/scene/spark_dsg_import.h"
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
const std::string kCli = std::string(SGPLAN_BIN_DIR) + "/sgplan";
// Canonical: the server compares requested paths with its (canonical) data roots.
const std::string kDsgDir =
    std::filesystem::weakly_canonical(std::string(SGPLAN_SHARED_DIR) + "/data/spark-dsg").string();
const std::string kDsgFile = kDsgDir + "/apartment_igx_dsg.json";
const std::string kLabels = kDsgDir + "/uhumans2_apartment_label_space.yaml";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The optimum of `formula` from `start` by plain Dijkstra over V x Q, in this process; nullopt if infeasible.
absl::StatusOr<std::optional<double>> OracleCost(const scene::SceneGraph& graph, const std::string& formula,
                                                 scene::NodeIndex start) {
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
  const plan::OracleResult oracle = (*planner)->SolveWithOracle(start);
  if (!oracle.feasible) return std::optional<double>();
  return std::optional<double>(oracle.cost);
}

// The same scene as the server's (same file, same label space, same options): ids agree.
scene::SceneGraph LocalScene() {
  scene::SparkDsgImportOptions options;
  options.label_names = *scene::ParseLabelSpace(ReadFile(kLabels), "labels");
  return *scene::ImportSparkDsgFile(kDsgFile, options);
}

std::vector<uint64_t> ObjectIdsNamed(const scene::SceneGraph& graph, const std::string& name) {
  std::vector<uint64_t> ids;
  for (scene::EntityIndex e : graph.objects()) {
    if (graph.entity(e).name == name) ids.push_back(graph.entity(e).id);
  }
  return ids;
}

uint64_t RoomIdNamed(const scene::SceneGraph& graph, const std::string& name) {
  for (scene::EntityIndex e : graph.rooms()) {
    if (graph.entity(e).name == name) return graph.entity(e).id;
  }
  return 0;
}

// "reach a chair, then the couch, never enter R(2)": the couch outside R(2) (the apartment has one in R(2) too).
std::string ChairThenCouchAvoidingR2(const scene::SceneGraph& graph) {
  const uint64_t r2 = RoomIdNamed(graph, "R(2)");
  std::vector<std::string> chairs;
  for (uint64_t id : ObjectIdsNamed(graph, "chair")) chairs.push_back(absl::StrCat("reach(object_", id, ")"));
  uint64_t couch = 0;
  for (uint64_t id : ObjectIdsNamed(graph, "couch")) {
    if (graph.entity(graph.entity(*graph.FindEntity(id)).parent).id != r2) couch = id;
  }
  return absl::StrCat("F((", absl::StrJoin(chairs, " | "), ") & F reach(object_", couch, ")) & G !enter(room_", r2,
                      ")");
}

class ServiceSparkDsgTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(kDsgFile)) return;
    server_ = new ServerProcess(kServer, {"--data-root", kDsgDir});
    ASSERT_TRUE(server_->Start()) << server_->output();
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void SetUp() override {
    if (!std::filesystem::exists(kDsgFile))
      GTEST_SKIP() << "Spark-DSG data not found at " << kDsgDir << " (needs ../shared)";
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }

  grpc::Status Load(const v1::LoadSceneRequest& request, v1::SceneInfo* info) {
    auto context = ContextWithTimeout(std::chrono::seconds(60));
    return stub_->LoadScene(context.get(), request, info);
  }
  v1::SceneInfo LoadShared(const std::string& id) {
    v1::LoadSceneRequest request;
    request.set_scene_id(id);
    request.set_path(kDsgFile);
    request.set_label_space_path(kLabels);
    v1::SceneInfo info;
    const grpc::Status status = Load(request, &info);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return info;
  }
  v1::SceneInfo GetScene(const std::string& id) {
    auto context = ContextWithTimeout(std::chrono::seconds(30));
    v1::GetSceneRequest request;
    request.set_scene_id(id);
    v1::SceneInfo info;
    const grpc::Status status = stub_->GetScene(context.get(), request, &info);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return info;
  }
  void Compile(const std::string& scene_id, const std::string& mission_id, const std::string& formula) {
    v1::CompileMissionRequest compile;
    compile.set_scene_id(scene_id);
    compile.set_mission_id(mission_id);
    compile.set_formula(formula);
    auto context = ContextWithTimeout(std::chrono::seconds(30));
    v1::Mission mission;
    const grpc::Status status = stub_->CompileMission(context.get(), compile, &mission);
    ASSERT_TRUE(status.ok()) << formula << ": " << status.error_message();
  }
  PlanRun Plan(const std::string& scene_id, const std::string& mission_id, uint64_t start) {
    v1::PlanRequest request;
    request.set_scene_id(scene_id);
    request.set_mission_id(mission_id);
    request.set_start_node(start);
    request.set_config(v1::ALL);
    return RunPlan(*stub_, request);
  }
  // The first node (in index order) outside R(2) from which the mission is feasible, with its optimum.
  static std::pair<scene::NodeIndex, double> FeasibleStart(const scene::SceneGraph& graph, const std::string& formula) {
    const uint64_t r2 = RoomIdNamed(graph, "R(2)");
    for (scene::NodeIndex n = 0; n < graph.num_nodes(); ++n) {
      if (graph.node_room(n) != scene::kNoEntity && graph.entity(graph.node_room(n)).id == r2) continue;
      absl::StatusOr<std::optional<double>> cost = OracleCost(graph, formula, n);
      EXPECT_TRUE(cost.ok()) << cost.status();
      if (cost.ok() && cost->has_value()) return {n, **cost};
    }
    ADD_FAILURE() << "no start satisfies " << formula;
    return {0, 0};
  }

  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

ServerProcess* ServiceSparkDsgTest::server_ = nullptr;

TEST_F(ServiceSparkDsgTest, LoadFromADataRootDetectsTheFormatAndReportsCountsDroppedEdgesAndComponents) {
  const v1::SceneInfo info = LoadShared("apartment");
  EXPECT_EQ(info.num_nodes(), 437u);
  EXPECT_EQ(info.num_rooms(), 4u);
  EXPECT_EQ(info.num_objects(), 27u);
  EXPECT_EQ(info.num_floors(), 1u);
  EXPECT_EQ(info.dropped_edges(), 6u);
  EXPECT_EQ(info.dropped_nodes(), 0u);
  EXPECT_EQ(info.num_components(), 4u);
}

TEST_F(ServiceSparkDsgTest, RobotRadiusDropsNarrowPlacesAndCountsThem) {
  LoadShared("apartment");  // radius 0 first: the second load must not reuse it
  v1::LoadSceneRequest request;
  request.set_scene_id("apartment-narrow");
  request.set_path(kDsgFile);
  request.set_robot_radius(0.5);
  v1::SceneInfo info;
  const grpc::Status status = Load(request, &info);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_GT(info.dropped_nodes(), 0u);
  EXPECT_EQ(info.num_nodes() + info.dropped_nodes(), 437u);
}

TEST_F(ServiceSparkDsgTest, GetSceneNamesObjectsFromTheLabelSpaceAndListsNodeSymbols) {
  LoadShared("apartment");
  const v1::SceneInfo info = GetScene("apartment");
  EXPECT_THAT(info.attribute_hierarchy_yaml(), HasSubstr("chair"));
  EXPECT_THAT(info.attribute_hierarchy_yaml(), HasSubstr("couch"));
  ASSERT_EQ(info.node_symbols_size(), 437);
  for (const std::string& symbol : info.node_symbols()) EXPECT_EQ(symbol.substr(0, 2), "p(") << symbol;
  const scene::SceneGraph local = LocalScene();
  EXPECT_EQ(info.entity_symbols().at(RoomIdNamed(local, "R(2)")), "R(2)");
}

TEST_F(ServiceSparkDsgTest, InlineFileContentWithAnInlineLabelSpaceGivesTheSameScene) {
  const v1::SceneInfo by_path = LoadShared("apartment");
  v1::LoadSceneRequest request;
  request.set_scene_id("apartment-inline");
  request.set_file_content(ReadFile(kDsgFile));
  request.set_label_space_yaml(ReadFile(kLabels));
  v1::SceneInfo info;
  const grpc::Status status = Load(request, &info);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(info.digest(), by_path.digest());
  EXPECT_EQ(info.dropped_edges(), 6u);
}

TEST_F(ServiceSparkDsgTest, ChairThenCouchAvoidingR2IsOptimalAtTheOracleCostValidatesAndRenders) {
  LoadShared("apartment");
  const scene::SceneGraph local = LocalScene();
  const std::string formula = ChairThenCouchAvoidingR2(local);
  Compile("apartment", "chair-couch", formula);
  const auto [start, oracle] = FeasibleStart(local, formula);
  const PlanRun run = Plan("apartment", "chair-couch", start);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  const v1::PlanUpdate& last = run.updates.back();
  EXPECT_EQ(last.status(), v1::OPTIMAL) << last.message();
  EXPECT_NEAR(last.cost(), oracle, 1e-6 * std::max(1.0, oracle)) << formula;

  const v1::SceneInfo scene = GetScene("apartment");
  ASSERT_FALSE(last.path().empty());
  for (const v1::Waypoint& w : last.path()) {
    ASSERT_LT(w.node(), static_cast<uint64_t>(scene.node_symbols_size()));
    EXPECT_EQ(w.node_symbol(), scene.node_symbols(static_cast<int>(w.node())));
    EXPECT_NE(w.room_name(), "R(2)");
  }

  v1::ValidatePathRequest validate;
  validate.set_scene_id("apartment");
  validate.set_mission_id("chair-couch");
  for (const v1::Waypoint& w : last.path()) validate.add_nodes(w.node());
  validate.set_claimed_cost(last.cost());
  v1::ValidatePathResponse verdict;
  auto context = ContextWithTimeout(std::chrono::seconds(30));
  ASSERT_TRUE(stub_->ValidatePath(context.get(), validate, &verdict).ok());
  EXPECT_TRUE(verdict.valid()) << verdict.reason();
  EXPECT_TRUE(verdict.accepted()) << verdict.reason();

  for (const std::string format : {"svg", "png"}) {
    v1::RenderPlanRequest render;
    render.set_scene_id("apartment");
    render.set_mission_id("chair-couch");
    for (const v1::Waypoint& w : last.path()) render.add_nodes(w.node());
    render.set_image_format(format);
    v1::RenderPlanResponse images;
    context = ContextWithTimeout(std::chrono::seconds(30));
    const grpc::Status rendered = stub_->RenderPlan(context.get(), render, &images);
    ASSERT_TRUE(rendered.ok()) << rendered.error_message();
    ASSERT_EQ(images.floors_size(), 1) << format;
    const std::string& bytes = images.floors(0).image();
    if (format == "svg") {
      EXPECT_THAT(bytes, HasSubstr("<svg"));
      EXPECT_THAT(bytes, HasSubstr("couch"));
      EXPECT_THAT(bytes, HasSubstr("id=\"path\""));
    } else {
      EXPECT_EQ(bytes.substr(1, 3), "PNG");
    }
  }
}

// h_LLM on a graph scene: a guide table between its rooms and objects (imported, as an LLM would answer it) is
// kept and the guided search still ends at the optimum.
TEST_F(ServiceSparkDsgTest, GuidanceBetweenRoomsAndObjectsIsKeptAndTheGuidedPlanIsOptimal) {
  LoadShared("apartment");
  const scene::SceneGraph local = LocalScene();
  const std::string formula = ChairThenCouchAvoidingR2(local);
  Compile("apartment", "guided", formula);
  const uint64_t r0 = RoomIdNamed(local, "R(0)"), r1 = RoomIdNamed(local, "R(1)");
  uint64_t couch = 0;
  for (uint64_t id : ObjectIdsNamed(local, "couch")) {
    if (local.entity(local.entity(*local.FindEntity(id)).parent).id == r1) couch = id;
  }
  ASSERT_NE(couch, 0u);
  v1::GenerateGuidanceRequest guidance;
  guidance.set_scene_id("apartment");
  guidance.set_mission_id("guided");
  guidance.set_reference_guide_yaml(
      absl::StrCat(r0, ":\n  0:\n  - move(", r0, ", ", r1, ")\n", r1, ":\n  0:\n  - reach(", r1, ", ", couch, ")\n"));
  v1::Guidance table;
  auto context = ContextWithTimeout(std::chrono::seconds(30));
  const grpc::Status status = stub_->GenerateGuidance(context.get(), guidance, &table);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(table.imported());
  EXPECT_EQ(table.calls_dropped(), 0u);
  ASSERT_EQ(table.entries_size(), 2) << table.DebugString();
  EXPECT_EQ(table.entries(0).calls_size() + table.entries(1).calls_size(), 2) << table.DebugString();
  const auto [start, oracle] = FeasibleStart(local, formula);
  const PlanRun run = Plan("apartment", "guided", start);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL);
  EXPECT_NEAR(run.updates.back().cost(), oracle, 1e-6 * std::max(1.0, oracle));
}

TEST_F(ServiceSparkDsgTest, StartAndGoalInDifferentComponentsIsInfeasibleNamingBoth) {
  LoadShared("apartment");
  const scene::SceneGraph local = LocalScene();
  const uint64_t couch = ObjectIdsNamed(local, "couch")[0];
  const std::string formula = absl::StrCat("F reach(object_", couch, ")");
  Compile("apartment", "couch", formula);
  // A start from which the oracle cannot reach the couch: it lies in another component.
  scene::NodeIndex start = scene::kNoNode;
  for (scene::NodeIndex n = 0; n < local.num_nodes() && start == scene::kNoNode; ++n) {
    absl::StatusOr<std::optional<double>> cost = OracleCost(local, formula, n);
    ASSERT_TRUE(cost.ok()) << cost.status();
    if (!cost->has_value()) start = n;
  }
  ASSERT_NE(start, scene::kNoNode) << "every place reaches the couch";
  const PlanRun run = Plan("apartment", "couch", start);
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  const v1::PlanUpdate& last = run.updates.back();
  EXPECT_EQ(last.status(), v1::INFEASIBLE);
  const std::string symbol = scene::FormatNodeSymbol(*local.FindNodeExternalId(start));
  EXPECT_THAT(last.message(), HasSubstr(absl::StrCat("the start node ", start, " (", symbol, ")")));
  EXPECT_THAT(last.message(), HasSubstr("different connected components"));
  EXPECT_THAT(last.message(), HasSubstr(absl::StrCat("reach(object_", couch, ") holds only at")));
}

TEST_F(ServiceSparkDsgTest, MalformedFilesAreInvalidArgumentNamingTheNodeOrEdge) {
  struct Case {
    const char* what;
    std::string json;
    const char* needle;
  };
  const std::string place = R"({"id":8070450532247928833,"layer":3,"attributes":{"type":"PlaceNodeAttributes",)"
                            R"("position":[0,0,0],"distance":1}})";
  const std::vector<Case> cases = {
      {"duplicate id",
       absl::StrCat(R"({"directed":false,"edges":[],"layer_ids":[3],"nodes":[)", place, ",", place, "]}"),
       "node p(1) (nodes[1]) has the id of nodes[0]"},
      {"non-finite position",
       R"({"directed":false,"edges":[],"layer_ids":[3],"nodes":[{"id":8070450532247928834,"layer":3,)"
       R"("attributes":{"type":"PlaceNodeAttributes","position":[0,null,0],"distance":1}}]})",
       "node p(2) (nodes[0]): 'position' is not finite"},
      {"no places", R"({"directed":false,"edges":[],"layer_ids":[3],"nodes":[]})", "no places"},
      {"bad edge", R"({"directed":false,"edges":[{"source":1,"target":"x"}],"layer_ids":[3],"nodes":[]})", "edges[0]"},
      {"not a DSG", R"({"directed":false,"layer_ids":[1]})", "not a Spark-DSG scene graph"},
      {"not JSON", R"({"directed":false,"layer_ids":)", "not JSON"},
  };
  for (const Case& c : cases) {
    v1::LoadSceneRequest request;
    request.set_file_content(c.json);
    request.set_format(v1::SPARK_DSG_JSON);
    v1::SceneInfo info;
    const grpc::Status status = Load(request, &info);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.needle)) << c.what;
    EXPECT_THAT(status.error_message(), HasSubstr("LoadSceneRequest.file_content")) << c.what;
  }
  v1::LoadSceneRequest labels;
  labels.set_path(kDsgFile);
  labels.set_label_space_yaml("label_names: [{label: 1}]");
  v1::SceneInfo info;
  const grpc::Status status = Load(labels, &info);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("label_names[0]"));
}

TEST_F(ServiceSparkDsgTest, ConvertToNativeAndBackPlansAtTheSameCost) {
  TempDir dir;
  const std::string native = dir.path() + "/apartment.pb";
  std::string output;
  ASSERT_EQ(RunCommand({kCli, "scene", "convert", kDsgFile, native, "--labels", kLabels}, &output), 0) << output;
  v1::LoadSceneRequest request;
  request.set_scene_id("apartment-native");
  ASSERT_TRUE(request.mutable_scene()->ParseFromString(ReadFile(native)));
  v1::SceneInfo info;
  const grpc::Status status = Load(request, &info);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(info.num_nodes(), 437u);
  LoadShared("apartment");

  const scene::SceneGraph local = LocalScene();
  const std::string formula = ChairThenCouchAvoidingR2(local);
  const auto [start, oracle] = FeasibleStart(local, formula);
  Compile("apartment", "round-trip", formula);
  Compile("apartment-native", "round-trip", formula);
  const PlanRun from_dsg = Plan("apartment", "round-trip", start);
  const PlanRun from_native = Plan("apartment-native", "round-trip", start);
  ASSERT_FALSE(from_dsg.updates.empty());
  ASSERT_FALSE(from_native.updates.empty());
  EXPECT_EQ(from_native.updates.back().status(), v1::OPTIMAL);
  EXPECT_NEAR(from_native.updates.back().cost(), from_dsg.updates.back().cost(), 1e-9);
  EXPECT_NEAR(from_native.updates.back().cost(), oracle, 1e-6 * std::max(1.0, oracle));
  // The native file keeps the symbols.
  EXPECT_EQ(from_native.updates.back().path(0).node_symbol(), from_dsg.updates.back().path(0).node_symbol());
}

}  // namespace
}  // namespace sgplan
