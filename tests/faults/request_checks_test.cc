// Requests a client can send but the API does not define, through a real sgplan-server: an enum number no value has
// (PlannerConfig 99, FormulaSyntax 99, SceneFormat 99) is INVALID_ARGUMENT naming the field rather than running as a
// default, and a start position farther than --max-start-distance-m from the node it would snap to is
// INVALID_ARGUMENT rather than a plan from somewhere else; a position on the map still plans. Each answers at once
// and the server plans the demo afterwards.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "tests/faults/fault_server.h"
#include "tests/support/service_client.h"

namespace sgplan::faults {
namespace {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;
using ::sgplan::testing::PlanRun;
using ::sgplan::testing::RunPlan;
using Clock = std::chrono::steady_clock;

class RequestChecksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server_.Start()) << server_.output();
    ASSERT_TRUE(server_.LoadDemo().ok());
    v1::Mission mission;
    ASSERT_TRUE(server_.Compile(kDemoInfix, "demo-mission", &mission).ok());
  }
  PlanRun PlanFrom(const v1::Point& start, int config = v1::NO_LLM) {
    v1::PlanRequest request;
    request.set_scene_id("demo");
    request.set_mission_id("demo-mission");
    *request.mutable_start_position() = start;
    request.set_config(static_cast<v1::PlannerConfig>(config));
    return RunPlan(server_.stub(), request, std::chrono::seconds(30));
  }
  static v1::Point PointAt(double x, double y, double z) {
    v1::Point p;
    p.set_x(x);
    p.set_y(y);
    p.set_z(z);
    return p;
  }

  FaultServer server_{{}};
};

TEST_F(RequestChecksTest, UnknownPlannerConfigIsInvalidArgumentNamingTheField) {
  const v1::SceneGraph demo = sgplan::testing::DemoSceneMessage();
  const v1::Vector3& node = demo.nodes(0).position();
  const PlanRun run = PlanFrom(PointAt(node.x(), node.y(), node.z()), 99);
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << run.status.error_message();
  EXPECT_TRUE(absl::StrContains(run.status.error_message(), "PlanRequest.config = 99")) << run.status.error_message();
  EXPECT_TRUE(run.updates.empty());
  EXPECT_LT(run.duration.count(), 2000);
  EXPECT_EQ(server_.PlanDemo(), "OPTIMAL");
}

TEST_F(RequestChecksTest, UnknownFormulaSyntaxAndSceneFormatAreInvalidArgumentNamingTheField) {
  v1::CompileMissionRequest compile;
  compile.set_scene_id("demo");
  compile.set_formula(kDemoInfix);
  compile.set_syntax(static_cast<v1::FormulaSyntax>(99));
  v1::Mission mission;
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  const grpc::Status compiled = server_.stub().CompileMission(context.get(), compile, &mission);
  EXPECT_EQ(compiled.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << compiled.error_message();
  EXPECT_TRUE(absl::StrContains(compiled.error_message(), "CompileMissionRequest.syntax = 99"))
      << compiled.error_message();

  v1::LoadSceneRequest load;
  load.set_scene_id("demo-again");
  *load.mutable_scene() = sgplan::testing::DemoSceneMessage();
  load.set_format(static_cast<v1::SceneFormat>(99));
  v1::SceneInfo info;
  context = ContextWithTimeout(std::chrono::seconds(10));
  const grpc::Status loaded = server_.stub().LoadScene(context.get(), load, &info);
  EXPECT_EQ(loaded.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << loaded.error_message();
  EXPECT_TRUE(absl::StrContains(loaded.error_message(), "LoadSceneRequest.format = 99")) << loaded.error_message();
  EXPECT_EQ(server_.PlanDemo(), "OPTIMAL");
}

TEST_F(RequestChecksTest, StartPositionFarOffTheMapIsInvalidArgument) {
  const PlanRun run = PlanFrom(PointAt(1e9, 0, 0));
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << run.status.error_message();
  EXPECT_TRUE(absl::StrContains(run.status.error_message(), "PlanRequest.start_position"))
      << run.status.error_message();
  EXPECT_TRUE(absl::StrContains(run.status.error_message(), "--max-start-distance-m")) << run.status.error_message();
  EXPECT_TRUE(run.updates.empty());
  EXPECT_LT(run.duration.count(), 2000);
  EXPECT_EQ(server_.PlanDemo(), "OPTIMAL");
}

TEST_F(RequestChecksTest, StartPositionNearANodeIsSnappedAndPlanned) {
  const v1::SceneGraph demo = sgplan::testing::DemoSceneMessage();
  const v1::Vector3& node = demo.nodes(0).position();
  const PlanRun run = PlanFrom(PointAt(node.x() + 0.3, node.y() - 0.2, node.z()));
  ASSERT_TRUE(run.status.ok()) << run.status.error_message();
  ASSERT_FALSE(run.updates.empty());
  EXPECT_EQ(run.updates.back().status(), v1::OPTIMAL);
}

// A megabyte-long id, image format or path comes back as a short message, not as a megabyte status.
TEST_F(RequestChecksTest, LongClientStringsAreEchoedAsExcerpts) {
  const std::string huge(1'000'000, 'z');
  v1::GetSceneRequest get;
  get.set_scene_id(huge);
  v1::SceneInfo info;
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  const grpc::Status got = server_.stub().GetScene(context.get(), get, &info);
  EXPECT_EQ(got.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_LT(got.error_message().size(), 400u);
  EXPECT_TRUE(absl::StrContains(got.error_message(), "(1000000 bytes)")) << got.error_message().substr(0, 400);

  v1::RenderPlanRequest render;
  render.set_scene_id("demo");
  render.set_image_format(huge);
  v1::RenderPlanResponse rendered;
  context = ContextWithTimeout(std::chrono::seconds(10));
  const grpc::Status drawn = server_.stub().RenderPlan(context.get(), render, &rendered);
  EXPECT_EQ(drawn.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_LT(drawn.error_message().size(), 400u);

  v1::LoadSceneRequest load;
  load.set_path(huge);
  context = ContextWithTimeout(std::chrono::seconds(10));
  const grpc::Status loaded = server_.stub().LoadScene(context.get(), load, &info);
  EXPECT_EQ(loaded.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(absl::StrContains(loaded.error_message(), "over the limit of 4096")) << loaded.error_message();

  v1::PlanRequest plan;
  plan.set_scene_id("demo");
  plan.set_mission_id(huge);
  plan.set_start_node(0);
  const PlanRun run = RunPlan(server_.stub(), plan, std::chrono::seconds(10));
  EXPECT_EQ(run.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_LT(run.status.error_message().size(), 400u);
  EXPECT_EQ(server_.PlanDemo(), "OPTIMAL");
}

}  // namespace
}  // namespace sgplan::faults
