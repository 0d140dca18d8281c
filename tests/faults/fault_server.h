// tests/faults: a real sgplan-server process under fault, with the calls every fault test makes on it — load the
// demo scene, compile or translate a mission, ask for guidance — and the checks that follow every fault: the
// server still reports SERVING, plans the demo mission to OPTIMAL, and has no plan left running or queued.
#ifndef SGPLAN_TESTS_FAULTS_FAULT_SERVER_H_
#define SGPLAN_TESTS_FAULTS_FAULT_SERVER_H_

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/server_process.h"

namespace sgplan::faults {

inline const std::string kServerBinary = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";

// The demo building (core/scene generator): room_20 is the kitchen, object_32 the laptop upstairs.
inline constexpr char kDemoText[] =
    "Go to the kitchen on the ground floor, then reach the laptop in the office upstairs.";
inline constexpr char kDemoGrounded[] =
    "Go to room_20 on the ground floor, then reach object_32 in the office upstairs.";
inline constexpr char kDemoFormula[] = "['EVENTUALLY', 'AND', 'enter(room_20)', 'EVENTUALLY', 'reach(object_32)']";
inline constexpr char kDemoInfix[] = "F (enter(room_20) & F reach(object_32))";
// Words of every guidance prompt (and of no translation prompt).
inline constexpr char kGuidancePrompt[] = "The robot can only use these functions";

class FaultServer {
 public:
  explicit FaultServer(std::vector<std::string> args);
  ~FaultServer();  // SIGTERM, then SIGKILL if it lingers

  // Starts (or restarts after Kill) the process with the same arguments.
  bool Start();
  // SIGKILL: no shutdown code runs.
  void Kill();
  // SIGTERM, waiting up to `timeout` for the exit: the server's own shutdown runs.
  sgplan::testing::ProcessExit Terminate(std::chrono::milliseconds timeout);
  const std::string& output() { return process_->output(); }
  pid_t pid() const { return process_->pid(); }
  const std::string& address() const { return address_; }
  sgplan::v1::ScenePlanner::Stub& stub() { return *stub_; }

  grpc::Status LoadDemo(const std::string& scene_id = "demo");
  grpc::Status Compile(const std::string& formula, const std::string& mission_id, sgplan::v1::Mission* mission);
  grpc::Status Translate(const std::string& text, const std::string& mission_id, sgplan::v1::Mission* mission,
                         std::chrono::milliseconds timeout = std::chrono::seconds(60));
  grpc::Status Guidance(const std::string& mission_id, sgplan::v1::Guidance* guidance,
                        std::chrono::milliseconds timeout = std::chrono::seconds(60));
  grpc::Status Stats(sgplan::v1::ServerStats* stats);

  // The health service's answer ("SERVING", "NOT_SERVING", or the call's error).
  std::string Health();
  // Compiles kDemoInfix as `mission_id` (once) and plans it with NO_LLM; the final update's status, or the
  // call's error as text.
  std::string PlanDemo(const std::string& mission_id = "after-fault");

 private:
  std::vector<std::string> args_;
  std::unique_ptr<sgplan::testing::ServerProcess> process_;
  std::string address_;
  std::unique_ptr<sgplan::v1::ScenePlanner::Stub> stub_;
};

// Milliseconds since `start`.
inline long MillisSince(std::chrono::steady_clock::time_point start) {
  return static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace sgplan::faults

#endif  // SGPLAN_TESTS_FAULTS_FAULT_SERVER_H_
