// The real sgplan-server process: serves health and reflection, refuses bad starts with one clear
// line, and exits 0 promptly on SIGTERM/SIGINT.
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "grpc/health/v1/health.grpc.pb.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"
#include "tests/support/server_process.h"

namespace sgplan {
namespace {

using ::sgplan::testing::RunCommand;
using ::sgplan::testing::ServerProcess;

const std::string kServer = std::string(SGPLAN_BIN_DIR) + "/sgplan-server";
const std::string kCli = std::string(SGPLAN_BIN_DIR) + "/sgplan";
const std::string kReflect = std::string(SGPLAN_SOURCE_DIR) + "/tests/tools/grpc_reflect.py";

grpc::health::v1::HealthCheckResponse::ServingStatus CheckHealth(const std::string& address) {
  auto stub = grpc::health::v1::Health::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return response.status();
}

TEST(ServerProcessTest, ServesHealthAndExitsCleanlyOnSigterm) {
  ServerProcess server(kServer, {});
  ASSERT_TRUE(server.Start()) << server.output();
  EXPECT_EQ(CheckHealth(server.address()), grpc::health::v1::HealthCheckResponse::SERVING);
  const auto exit = server.Stop(SIGTERM, std::chrono::seconds(3));
  EXPECT_TRUE(exit.exited) << server.output();
  EXPECT_EQ(exit.exit_code, 0);
  EXPECT_LT(exit.waited, std::chrono::seconds(2));
  EXPECT_NE(server.output().find("msg=stopped"), std::string::npos) << server.output();
}

// A server that hangs before its serving line must not leave a bare "false": the failure says whether the child
// got as far as exec and where it waits (this once told a stalled ASan start from a slow one).
TEST(ServerProcessTest, AStartThatNeverServesSaysWhatTheProcessIsDoing) {
  ServerProcess silent("/bin/sh", {"-c", "sleep 30", "--listen=unused"});  // sh runs sleep; the last is its $0
  ASSERT_FALSE(silent.Start(std::chrono::milliseconds(300)));
  const std::string output = silent.output();
  EXPECT_NE(output.find("no serving line within 300 ms"), std::string::npos) << output;
  EXPECT_NE(output.find(" runs /"), std::string::npos) << output;
  EXPECT_NE(output.find("waiting in "), std::string::npos) << output;
  silent.Stop(SIGKILL, std::chrono::seconds(2));
}

TEST(ServerProcessTest, ExitsCleanlyOnSigint) {
  ServerProcess server(kServer, {});
  ASSERT_TRUE(server.Start()) << server.output();
  const auto exit = server.Stop(SIGINT, std::chrono::seconds(3));
  EXPECT_TRUE(exit.exited);
  EXPECT_EQ(exit.exit_code, 0);
}

TEST(ServerProcessTest, ReflectionListsAndDescribesEveryService) {
  ServerProcess server(kServer, {});
  ASSERT_TRUE(server.Start()) << server.output();
  std::string listing;
  ASSERT_EQ(RunCommand({"/usr/bin/python3", kReflect, "list", server.address()}, &listing), 0) << listing;
  EXPECT_NE(listing.find("sgplan.v1.ScenePlanner"), std::string::npos) << listing;
  EXPECT_NE(listing.find("grpc.health.v1.Health"), std::string::npos) << listing;
  EXPECT_NE(listing.find("grpc.reflection.v1alpha.ServerReflection"), std::string::npos) << listing;

  std::string planner;
  ASSERT_EQ(
      RunCommand({"/usr/bin/python3", kReflect, "describe", server.address(), "sgplan.v1.ScenePlanner"}, &planner), 0)
      << planner;
  for (const char* rpc : {"LoadScene", "ListScenes", "GetScene", "DeleteScene", "TranslateMission", "CompileMission",
                          "GenerateGuidance", "Plan", "ValidatePath", "RenderPlan"}) {
    EXPECT_NE(planner.find(std::string("rpc ") + rpc + "("), std::string::npos) << rpc << "\n" << planner;
  }
  EXPECT_NE(planner.find("returns (stream sgplan.v1.PlanUpdate)"), std::string::npos) << planner;

  std::string health;
  ASSERT_EQ(RunCommand({"/usr/bin/python3", kReflect, "describe", server.address(), "grpc.health.v1.Health"}, &health),
            0)
      << health;
  EXPECT_NE(health.find("rpc Check(grpc.health.v1.HealthCheckRequest)"), std::string::npos) << health;
}

TEST(ServerProcessTest, CliHealthCommandReportsServing) {
  ServerProcess server(kServer, {});
  ASSERT_TRUE(server.Start()) << server.output();
  std::string out;
  EXPECT_EQ(RunCommand({kCli, "--server", server.address(), "health"}, &out), 0) << out;
  EXPECT_NE(out.find("SERVING"), std::string::npos);
}

TEST(ServerProcessTest, CliReportsUnreachableServerWithExitCode3) {
  std::string out;
  EXPECT_EQ(RunCommand({kCli, "--server", "127.0.0.1:1", "health"}, &out), 3) << out;
}

TEST(ServerProcessTest, BusyPortIsOneClearLineAndNonZeroExit) {
  ServerProcess first(kServer, {});
  ASSERT_TRUE(first.Start()) << first.output();
  std::string out;
  const int code = RunCommand({kServer, "--listen", first.address()}, &out, std::chrono::seconds(10));
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("cannot listen on " + first.address()), std::string::npos) << out;
}

TEST(ServerProcessTest, MissingDataRootAndBadFlagsAreRefused) {
  std::string out;
  EXPECT_EQ(RunCommand({kServer, "--data-root", "/no/such/root"}, &out), 2);
  EXPECT_NE(out.find("data root '/no/such/root' does not exist"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(RunCommand({kServer, "--frobnicate"}, &out), 2);
  EXPECT_NE(out.find("unknown flag '--frobnicate'"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(RunCommand({kServer, "--help"}, &out), 0);
  EXPECT_NE(out.find("--data-root"), std::string::npos);
}

TEST(ServerProcessTest, UnimplementedRpcsAnswerUnimplementedNotCrash) {
  ServerProcess server(kServer, {});
  ASSERT_TRUE(server.Start()) << server.output();
  std::string out;
  const int code = RunCommand(
      {"/usr/bin/python3", kReflect, "call", server.address(), "sgplan.v1.ScenePlanner/ListScenes", "{}"}, &out);
  // Either implemented (exit 0 with JSON) or an explicit UNIMPLEMENTED status; never a dead server.
  if (code != 0) {
    EXPECT_NE(out.find("UNIMPLEMENTED"), std::string::npos) << out;
  }
  EXPECT_EQ(CheckHealth(server.address()), grpc::health::v1::HealthCheckResponse::SERVING);
}

// Nobody reads the server's stdout/stderr (a full pipe, as with a runtime that stopped draining it): every call
// still completes, because log lines are queued, then dropped and counted, never waited for. Once the pipe is
// drained, a later line reports how many were dropped, and GetStats counts them.
TEST(ServerProcessTest, AnUndrainedLogPipeBlocksNoCall) {
  ServerProcess server(kServer, {"--log-level", "debug", "--log-queue-lines", "64"});
  ASSERT_TRUE(server.Start()) << server.output();
  auto stub =
      sgplan::v1::ScenePlanner::NewStub(grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  // Each GetStats logs one debug line of about 130 bytes: 3000 of them are several pipe buffers (64 KiB).
  constexpr int kCalls = 3000;
  int completed = 0;
  sgplan::v1::ServerStats stats;
  for (int i = 0; i < kCalls; ++i) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    const grpc::Status status = stub->GetStats(&context, {}, &stats);
    if (!status.ok()) {
      ADD_FAILURE() << "call " << i << ": " << status.error_code() << " " << status.error_message();
      break;
    }
    completed++;
  }
  EXPECT_EQ(completed, kCalls);
  EXPECT_GT(stats.log_lines_dropped(), 0u);

  // Drained: the queued lines come out, then the report of the drops.
  std::string output;
  for (int i = 0; i < 500 && output.find("msg=\"log lines dropped\"") == std::string::npos; ++i) {
    output = server.output();
  }
  const size_t report = output.find("msg=\"log lines dropped\"");
  ASSERT_NE(report, std::string::npos) << output.substr(0, 2000);
  const size_t total = output.find("dropped_total=", report);
  ASSERT_NE(total, std::string::npos) << output.substr(report, 300);
  EXPECT_GE(std::stoull(output.substr(total + 14)), 1u);
  EXPECT_EQ(CheckHealth(server.address()), grpc::health::v1::HealthCheckResponse::SERVING);
  const auto exit = server.Stop(SIGTERM, std::chrono::seconds(5));
  EXPECT_TRUE(exit.exited) << output.substr(output.size() > 2000 ? output.size() - 2000 : 0);
  EXPECT_EQ(exit.exit_code, 0);
}

}  // namespace
}  // namespace sgplan
