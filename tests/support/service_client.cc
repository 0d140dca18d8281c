#include "tests/support/service_client.h"

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/scene/generator.h"
#include "core/scene/native_format.h"

namespace sgplan::testing {

namespace v1 = ::sgplan::v1;
using Clock = std::chrono::steady_clock;

namespace {

std::shared_ptr<grpc::Channel> NewPlannerChannel(const std::string& address) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(256 << 20);
  // A fresh connection per stub so that concurrent tests do not share one HTTP/2 connection by accident.
  args.SetInt("grpc.use_local_subchannel_pool", 1);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
}

}  // namespace

std::unique_ptr<v1::ScenePlanner::Stub> NewPlannerStub(const std::string& address) {
  return v1::ScenePlanner::NewStub(NewPlannerChannel(address));
}

std::unique_ptr<v1::ScenePlanner::Stub> NewConnectedPlannerStub(const std::string& address,
                                                                std::chrono::milliseconds timeout) {
  std::shared_ptr<grpc::Channel> channel = NewPlannerChannel(address);
  channel->WaitForConnected(std::chrono::system_clock::now() + timeout);
  return v1::ScenePlanner::NewStub(channel);
}

std::unique_ptr<grpc::ClientContext> ContextWithTimeout(std::chrono::milliseconds timeout) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + timeout);
  return context;
}

PlanRun RunPlan(v1::ScenePlanner::Stub& stub, const v1::PlanRequest& request, std::chrono::milliseconds timeout,
                const std::function<void(const v1::PlanUpdate&, grpc::ClientContext&)>& on_update) {
  PlanRun run;
  const auto start = Clock::now();
  std::unique_ptr<grpc::ClientContext> context = ContextWithTimeout(timeout);
  std::unique_ptr<grpc::ClientReader<v1::PlanUpdate>> reader = stub.Plan(context.get(), request);
  v1::PlanUpdate update;
  while (reader->Read(&update)) {
    if (run.updates.empty()) {
      run.first_update = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
    }
    run.updates.push_back(update);
    if (on_update) on_update(run.updates.back(), *context);
  }
  run.status = reader->Finish();
  run.duration = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  return run;
}

bool WaitForStats(v1::ScenePlanner::Stub& stub, const std::function<bool(const v1::ServerStats&)>& done,
                  std::chrono::milliseconds timeout, v1::ServerStats* last) {
  const auto until = Clock::now() + timeout;
  while (true) {
    v1::ServerStats stats;
    std::unique_ptr<grpc::ClientContext> context = ContextWithTimeout(std::chrono::seconds(10));
    const bool answered = stub.GetStats(context.get(), v1::GetStatsRequest(), &stats).ok();
    if (answered && last != nullptr) *last = stats;
    if (answered && done(stats)) return true;
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool WaitUntilNoPlans(v1::ScenePlanner::Stub& stub, std::chrono::milliseconds timeout) {
  return WaitForStats(
      stub, [](const v1::ServerStats& s) { return s.plans_running() == 0 && s.plans_queued() == 0; }, timeout);
}

v1::SceneGraph DemoSceneMessage() {
  v1::SceneGraph message;
  absl::StatusOr<scene::SceneGraph> graph = scene::DemoScene();
  if (graph.ok()) scene::ToProto(*graph, &message);
  return message;
}

grpc::Status LoadDemoScene(v1::ScenePlanner::Stub& stub, const std::string& scene_id) {
  v1::LoadSceneRequest load;
  load.set_scene_id(scene_id);
  *load.mutable_scene() = DemoSceneMessage();
  auto context = ContextWithTimeout(std::chrono::seconds(60));
  v1::SceneInfo info;
  return stub.LoadScene(context.get(), load, &info);
}

grpc::Status CompileFormula(v1::ScenePlanner::Stub& stub, const std::string& scene_id, const std::string& mission_id,
                            const std::string& formula, v1::Mission* mission, std::chrono::seconds deadline) {
  v1::CompileMissionRequest compile;
  compile.set_scene_id(scene_id);
  compile.set_mission_id(mission_id);
  compile.set_formula(formula);
  auto context = ContextWithTimeout(deadline);
  v1::Mission reply;
  return stub.CompileMission(context.get(), compile, mission != nullptr ? mission : &reply);
}

long ProcessCpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The command name (field 2) is in parentheses and may contain spaces: parse after the last ')'.
  const size_t close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  long utime = -1, stime = -1;
  // Fields from 3 (state) on; utime is field 14, stime field 15.
  for (int index = 3; index <= 15 && fields >> field; ++index) {
    if (index == 14) utime = std::stol(field);
    if (index == 15) stime = std::stol(field);
  }
  return utime < 0 || stime < 0 ? -1 : utime + stime;
}

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "sgplan-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
}

TempDir::~TempDir() {
  if (path_.empty()) return;
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace sgplan::testing
