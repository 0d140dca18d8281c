// `sgplan health`: asks the server's grpc.health.v1.Health service whether it is serving.
#include <chrono>
#include <cstdio>

#include <grpcpp/grpcpp.h>

#include "cli/cli_command.h"
#include "cli/rpc_client.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace sgplan::cli {
namespace {

int RunHealth(const GlobalOptions& options, const std::vector<std::string>& args) {
  if (!args.empty()) {
    std::fprintf(stderr, "sgplan health: unexpected argument '%s'\n", args.front().c_str());
    return kExitUsage;
  }
  auto channel = ServerChannel(options);
  auto stub = grpc::health::v1::Health::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = stub->Check(&context, request, &response);
  if (!status.ok()) {
    std::fprintf(stderr, "sgplan health: %s: %s\n", options.server.c_str(), status.error_message().c_str());
    return kExitUnavailable;
  }
  std::printf("%s\n", grpc::health::v1::HealthCheckResponse::ServingStatus_Name(response.status()).c_str());
  return response.status() == grpc::health::v1::HealthCheckResponse::SERVING ? kExitOk : kExitFailure;
}

}  // namespace

std::vector<CliCommand> HealthCommands() { return {{{"health"}, "", "check that the server is SERVING", RunHealth}}; }

}  // namespace sgplan::cli
