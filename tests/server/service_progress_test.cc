// Integration: a mission part-way done (PlanRequest.progress) on a real sgplan-server over the demo building — a
// robot drives half of its optimal plan and asks for the rest, by the path travelled or by the automaton state a
// waypoint reported: the rest is the optimum of what is left, its waypoints continue the automaton states, and the
// travelled part plus the new plan validates as one path of the whole mission. Progress a client gets wrong is an
// error naming the field, and a travelled path that breaks the mission is FAILED_PRECONDITION naming the step.
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "tests/support/server_process.h"
#include "tests/support/service_client.h"

namespace sgplan {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::NewPlannerStub;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::RunPlan;
using ::sgplan::testing::ServerProcess;
using ::testing::HasSubstr;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
// "Reach the laptop, never entering room 6", and a mission that walks into room 6.
constexpr const char* kMission = "F reach(object_14) & G !enter(room_6)";
constexpr const char* kIntoRoom6 = "F enter(room_6)";
constexpr uint64_t kStart = 9000;

std::vector<uint64_t> Nodes(const v1::PlanUpdate& update) {
  std::vector<uint64_t> nodes;
  for (const v1::Waypoint& w : update.path()) nodes.push_back(w.node());
  return nodes;
}

class ServiceProgressTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess(kServer, {});
    ASSERT_TRUE(server_->Start()) << server_->output();
    auto stub = NewPlannerStub(server_->address());
    const grpc::Status loaded = testing::LoadDemoScene(*stub, "demo");
    ASSERT_TRUE(loaded.ok()) << loaded.error_message();
    for (const auto& [id, formula] : {std::pair{"avoid", kMission}, std::pair{"into", kIntoRoom6}}) {
      const grpc::Status compiled = testing::CompileFormula(*stub, "demo", id, formula);
      ASSERT_TRUE(compiled.ok()) << formula << ": " << compiled.error_message();
    }
  }
  static void TearDownTestSuite() { delete server_; }
  void SetUp() override {
    ASSERT_NE(server_, nullptr);
    stub_ = NewPlannerStub(server_->address());
  }

  static v1::PlanRequest Request(const std::string& mission_id) {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id(mission_id);
    return request;
  }
  // The final update of an optimal plan.
  v1::PlanUpdate Optimum(const v1::PlanRequest& request) {
    const PlanRun run = RunPlan(*stub_, request);
    EXPECT_TRUE(run.status.ok()) << run.status.error_message();
    if (run.updates.empty()) return {};
    EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL) << run.updates.back().message();
    return run.updates.back();
  }
  v1::ValidatePathResponse Validate(const std::vector<uint64_t>& nodes) {
    v1::ValidatePathRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("avoid");
    for (uint64_t n : nodes) request.add_nodes(n);
    auto context = ContextWithTimeout(std::chrono::seconds(30));
    v1::ValidatePathResponse response;
    const grpc::Status status = stub_->ValidatePath(context.get(), request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }
  grpc::Status PlanStatus(const v1::PlanRequest& request) { return RunPlan(*stub_, request).status; }

  static ServerProcess* server_;
  std::unique_ptr<v1::ScenePlanner::Stub> stub_;
};

ServerProcess* ServiceProgressTest::server_ = nullptr;

TEST_F(ServiceProgressTest, HalfDrivenTheRestIsTheOptimumOfWhatIsLeftAndTheWholeValidates) {
  v1::PlanRequest request = Request("avoid");
  request.set_start_node(kStart);
  const v1::PlanUpdate whole = Optimum(request);
  const std::vector<uint64_t> nodes = Nodes(whole);
  ASSERT_GT(nodes.size(), 4u);
  const size_t half = nodes.size() / 2;
  const std::vector<uint64_t> travelled(nodes.begin(), nodes.begin() + static_cast<long>(half));
  const double travelled_cost = Validate(travelled).cost();
  const v1::Waypoint& here = whole.path(static_cast<int>(half) - 1);

  // By the path travelled, with no start (its last node is the start).
  v1::PlanRequest rest_request = Request("avoid");
  for (uint64_t n : travelled) rest_request.mutable_progress()->mutable_travelled()->add_nodes(n);
  const v1::PlanUpdate rest = Optimum(rest_request);
  ASSERT_GT(rest.path_size(), 0);
  EXPECT_NEAR(rest.cost(), whole.cost() - travelled_cost, 1e-6 * whole.cost());
  EXPECT_EQ(rest.path(0).node(), here.node());
  EXPECT_EQ(rest.path(0).automaton_state(), here.automaton_state());
  std::vector<uint64_t> joined = travelled;
  for (int i = 1; i < rest.path_size(); ++i) joined.push_back(rest.path(i).node());
  const v1::ValidatePathResponse verdict = Validate(joined);
  EXPECT_TRUE(verdict.valid()) << verdict.reason();
  EXPECT_TRUE(verdict.accepted());
  EXPECT_NEAR(verdict.cost(), whole.cost(), 1e-6 * whole.cost());

  // By the automaton state the waypoint reported, from its node.
  v1::PlanRequest by_state = Request("avoid");
  by_state.set_start_node(here.node());
  by_state.mutable_progress()->set_automaton_state(here.automaton_state());
  EXPECT_NEAR(Optimum(by_state).cost(), rest.cost(), 1e-9 * whole.cost());
}

TEST_F(ServiceProgressTest, ATravelledPathIntoTheAvoidedRoomIsFailedPreconditionNamingTheStep) {
  v1::PlanRequest into = Request("into");
  into.set_start_node(kStart);
  const std::vector<uint64_t> walk_in = Nodes(Optimum(into));
  ASSERT_FALSE(walk_in.empty());
  v1::PlanRequest request = Request("avoid");
  for (uint64_t n : walk_in) request.mutable_progress()->mutable_travelled()->add_nodes(n);
  const grpc::Status status = PlanStatus(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("PlanRequest.progress.travelled.nodes"));
  EXPECT_THAT(status.error_message(), HasSubstr(absl::StrCat("[", walk_in.size() - 1, "] (node ", walk_in.back())));
  EXPECT_THAT(status.error_message(), HasSubstr("enter(room_6)"));
}

TEST_F(ServiceProgressTest, ProgressAClientGetsWrongIsAnErrorNamingTheField) {
  v1::PlanRequest request = Request("avoid");
  request.set_start_node(kStart);
  request.mutable_progress()->set_automaton_state(999);
  grpc::Status status = PlanStatus(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("PlanRequest.progress.automaton_state = 999"));

  request = Request("avoid");
  for (uint64_t n : {kStart, kStart + 5000}) request.mutable_progress()->mutable_travelled()->add_nodes(n);
  status = PlanStatus(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("PlanRequest.progress.travelled.nodes: [0] -> [1]: no edge"));

  request = Request("avoid");
  request.mutable_progress()->mutable_travelled()->add_nodes(uint64_t{1} << 40);
  status = PlanStatus(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("PlanRequest.progress.travelled.nodes[0]"));

  request = Request("avoid");
  request.set_start_node(kStart + 1);
  request.mutable_progress()->mutable_travelled()->add_nodes(kStart);
  status = PlanStatus(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("not PlanRequest.progress.travelled.nodes's last node"));

  request = Request("avoid");  // neither a start nor a travelled path
  status = PlanStatus(request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("PlanRequest.start"));
}

}  // namespace
}  // namespace sgplan
