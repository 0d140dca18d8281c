// Test support for integration tests of the ScenePlanner service: a gRPC client stub to a real
// sgplan-server, a Plan call collected to its end (every streamed update and the final status), waits on the
// server's GetStats counters (e.g. until no plan runs), the demo scene as an inline native message, and a
// process's CPU time from /proc.
#ifndef SGPLAN_TESTS_SUPPORT_SERVICE_CLIENT_H_
#define SGPLAN_TESTS_SUPPORT_SERVICE_CLIENT_H_

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "sgplan/v1/scene_planner.grpc.pb.h"

namespace sgplan::testing {

// A stub on a fresh channel to `address`, allowed to receive up to 256 MiB (rendered images, long paths).
std::unique_ptr<sgplan::v1::ScenePlanner::Stub> NewPlannerStub(const std::string& address);
// As NewPlannerStub, once its channel is connected (up to `timeout`; after that the stub is returned as it is). For
// tests that open many connections at once: in a burst, one connection's first attempt can fail (seen under a
// loaded CI run: "failed to connect to all addresses ... No such file or directory"), and a call made before the
// channel's retry would fail at once with UNAVAILABLE.
std::unique_ptr<sgplan::v1::ScenePlanner::Stub> NewConnectedPlannerStub(
    const std::string& address, std::chrono::milliseconds timeout = std::chrono::seconds(30));

// A client context whose deadline is `timeout` from now.
std::unique_ptr<grpc::ClientContext> ContextWithTimeout(std::chrono::milliseconds timeout);

struct PlanRun {
  std::vector<sgplan::v1::PlanUpdate> updates;
  grpc::Status status;
  std::chrono::milliseconds duration{0};  // from the call's start to its final status
  std::chrono::milliseconds first_update{-1};
};

// Runs one Plan call to its end. `on_update` (may be empty) sees each update as it arrives with the call's
// context, e.g. to cancel it. `timeout` is the client deadline.
PlanRun RunPlan(sgplan::v1::ScenePlanner::Stub& stub, const sgplan::v1::PlanRequest& request,
                std::chrono::milliseconds timeout = std::chrono::seconds(120),
                const std::function<void(const sgplan::v1::PlanUpdate&, grpc::ClientContext&)>& on_update = {});

// Polls GetStats every few milliseconds until `done` holds or `timeout` passes; returns whether it held.
// `last` (may be null) gets the last answer seen.
bool WaitForStats(sgplan::v1::ScenePlanner::Stub& stub, const std::function<bool(const sgplan::v1::ServerStats&)>& done,
                  std::chrono::milliseconds timeout, sgplan::v1::ServerStats* last = nullptr);

// WaitForStats until no plan runs or waits for a slot.
bool WaitUntilNoPlans(sgplan::v1::ScenePlanner::Stub& stub,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10));

// The bundled demo scene (core/scene DemoScene) as a native message; empty message on failure.
sgplan::v1::SceneGraph DemoSceneMessage();

// LoadScene of the demo scene under `scene_id` (60 s deadline).
grpc::Status LoadDemoScene(sgplan::v1::ScenePlanner::Stub& stub, const std::string& scene_id);
// CompileMission of an infix `formula` as `mission_id` on `scene_id` (`deadline`: 30 s unless given);
// `mission` may be null.
grpc::Status CompileFormula(sgplan::v1::ScenePlanner::Stub& stub, const std::string& scene_id,
                            const std::string& mission_id, const std::string& formula,
                            sgplan::v1::Mission* mission = nullptr,
                            std::chrono::seconds deadline = std::chrono::seconds(30));

// utime + stime of `pid` in clock ticks (from /proc/<pid>/stat); -1 when unreadable.
long ProcessCpuTicks(pid_t pid);

// A fresh empty directory under the system temp dir, removed by the returned object's destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_SUPPORT_SERVICE_CLIENT_H_
