#include "tests/faults/fault_server.h"

#include <signal.h>

#include "absl/strings/str_cat.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/support/service_client.h"

namespace sgplan::faults {

namespace v1 = ::sgplan::v1;
using ::sgplan::testing::ContextWithTimeout;

FaultServer::FaultServer(std::vector<std::string> args) : args_(std::move(args)) {}

FaultServer::~FaultServer() {
  if (process_ != nullptr) {
    const auto exit = process_->Stop(SIGTERM, std::chrono::seconds(5));
    if (!exit.exited && exit.signal == 0) process_->Stop(SIGKILL, std::chrono::seconds(5));
  }
}

bool FaultServer::Start() {
  process_ = std::make_unique<sgplan::testing::ServerProcess>(kServerBinary, args_);
  if (!process_->Start()) return false;
  address_ = process_->address();
  stub_ = sgplan::testing::NewPlannerStub(address_);
  return true;
}

void FaultServer::Kill() { process_->Stop(SIGKILL, std::chrono::seconds(5)); }

sgplan::testing::ProcessExit FaultServer::Terminate(std::chrono::milliseconds timeout) {
  return process_->Stop(SIGTERM, timeout);
}

grpc::Status FaultServer::LoadDemo(const std::string& scene_id) {
  v1::LoadSceneRequest request;
  request.set_scene_id(scene_id);
  *request.mutable_scene() = sgplan::testing::DemoSceneMessage();
  v1::SceneInfo info;
  auto context = ContextWithTimeout(std::chrono::seconds(60));
  return stub_->LoadScene(context.get(), request, &info);
}

grpc::Status FaultServer::Compile(const std::string& formula, const std::string& mission_id, v1::Mission* mission) {
  v1::CompileMissionRequest request;
  request.set_scene_id("demo");
  request.set_formula(formula);
  request.set_mission_id(mission_id);
  auto context = ContextWithTimeout(std::chrono::seconds(60));
  return stub_->CompileMission(context.get(), request, mission);
}

grpc::Status FaultServer::Translate(const std::string& text, const std::string& mission_id, v1::Mission* mission,
                                    std::chrono::milliseconds timeout) {
  v1::TranslateMissionRequest request;
  request.set_scene_id("demo");
  request.set_text(text);
  request.set_mission_id(mission_id);
  auto context = ContextWithTimeout(timeout);
  return stub_->TranslateMission(context.get(), request, mission);
}

grpc::Status FaultServer::Guidance(const std::string& mission_id, v1::Guidance* guidance,
                                   std::chrono::milliseconds timeout) {
  v1::GenerateGuidanceRequest request;
  request.set_scene_id("demo");
  request.set_mission_id(mission_id);
  auto context = ContextWithTimeout(timeout);
  return stub_->GenerateGuidance(context.get(), request, guidance);
}

grpc::Status FaultServer::Stats(v1::ServerStats* stats) {
  // Read the server's log pipe as we go: a full pipe would block the server's logging, and with it its calls.
  process_->output();
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  return stub_->GetStats(context.get(), {}, stats);
}

std::string FaultServer::Health() {
  auto health = grpc::health::v1::Health::NewStub(grpc::CreateChannel(address_, grpc::InsecureChannelCredentials()));
  auto context = ContextWithTimeout(std::chrono::seconds(10));
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = health->Check(context.get(), {}, &response);
  if (!status.ok()) return absl::StrCat("error ", status.error_code(), ": ", status.error_message());
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status());
}

std::string FaultServer::PlanDemo(const std::string& mission_id) {
  v1::Mission mission;
  if (grpc::Status s = Compile(kDemoInfix, mission_id, &mission); !s.ok()) {
    return absl::StrCat("CompileMission error ", s.error_code(), ": ", s.error_message());
  }
  v1::PlanRequest request;
  request.set_scene_id("demo");
  request.set_mission_id(mission_id);
  request.set_start_node(0);
  request.set_config(v1::NO_LLM);
  const sgplan::testing::PlanRun run = sgplan::testing::RunPlan(*stub_, request, std::chrono::seconds(60));
  if (!run.status.ok()) return absl::StrCat("Plan error ", run.status.error_code(), ": ", run.status.error_message());
  if (run.updates.empty()) return "Plan sent no update";
  return v1::PlanStatus_Name(run.updates.back().status());
}

}  // namespace sgplan::faults
